#pragma once
// The angles a bone's curves show, and the key angles that show chosen ones.
//
// A clip read from a file (glTF, FBX, BVH, ...) plays the file's motion of
// each bone with the keys' angles on top, T = T_parent · motion · rest_T ·
// R(xzx) · rest_T⁻¹ (bone.h), so that it plays exactly as the file has it
// until a key is edited. Its curves show the two together: the bone's
// rotation relative to its rest bone,
//   S(t) = Qᵀ · rot(motion(t)) · Q · R(xzx(t)),   Q = rot(rest_T),
// as twist-bend-twist angles made continuous over time (xzx_angles_near).
// Without a source, S = R(xzx) and the curves are the keys' own angles.
// A key at time t edited to show S' takes the angles of
//   (Qᵀ · rot(motion(t)) · Q)ᵀ · S',
// so the file's motion stays and only the keys' interpolation around it
// changes the pose.
#include <Eigen/Geometry>
#include <vector>

#include "kinema/document/document.h"
#include "kinema/runtime/clip.h"

namespace kinema {

class ShownAngles {
 public:
  // Inputs:
  //   doc   a document
  //   clip  index of one of its clips
  //   bone  index of one of its bones
  ShownAngles(const Document& doc, int clip, int bone);

  // True when the clip has a file's motion beneath its keys.
  bool has_source() const { return has_source_; }

  // Inputs:
  //   times  seconds, ascending
  // Outputs:
  //   returns  the shown angles (degrees) at each time: each triple the one
  //            nearest the triple before, the first nearest the keys' angles there
  std::vector<Eigen::Vector3d> curve(const std::vector<double>& times) const;

  // Inputs:
  //   t      seconds, the time of a key
  //   shown  the angles the key is to show there
  //   near   the key's angles now
  // Outputs:
  //   returns  the key's angles that show `shown` at t, the triple nearest `near`
  Eigen::Vector3d key_angles(double t, const Eigen::Vector3d& shown, const Eigen::Vector3d& near) const;

 private:
  // Qᵀ · rot(motion(t)) · Q, and the keys' angles at t.
  void sample(double t, Eigen::Matrix3d& source, Eigen::Vector3d& keys) const;

  const Document& doc_;
  Clip clip_;
  int bone_;
  bool has_source_;
  Eigen::Matrix3d rest_rotation_;
  // apply_clip's output, reused from sample to sample (a curve takes hundreds
  // of samples a frame): so an object serves one thread at a time.
  mutable Skeleton posed_;
};

}  // namespace kinema
