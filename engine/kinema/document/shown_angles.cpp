#include "kinema/document/shown_angles.h"

#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/xzx_angles_near.h"

namespace kinema {

ShownAngles::ShownAngles(const Document& doc, int clip, int bone)
    : doc_(doc),
      clip_(engine_clip(doc, clip)),
      bone_(bone),
      has_source_(doc.state.clips.at(clip).source >= 0),
      rest_rotation_(doc.state.skeleton.at(bone).rest_T.rotation()),
      posed_(doc.state.skeleton) {}

void ShownAngles::sample(double t, Eigen::Matrix3d& source, Eigen::Vector3d& keys) const {
  // What apply_clip may change, back to the document's before each sample.
  for (std::size_t i = 0; i < posed_.size(); ++i) {
    posed_[i].xzx = doc_.state.skeleton[i].xzx;
    posed_[i].motion = doc_.state.skeleton[i].motion;
  }
  apply_clip(clip_, t, posed_);
  const Bone& bone = posed_[bone_];
  source = rest_rotation_.transpose() * bone.motion.rotation() * rest_rotation_;
  keys = bone.xzx;
}

std::vector<Eigen::Vector3d> ShownAngles::curve(const std::vector<double>& times) const {
  std::vector<Eigen::Vector3d> shown;
  shown.reserve(times.size());
  for (const double t : times) {
    Eigen::Matrix3d source;
    Eigen::Vector3d keys;
    sample(t, source, keys);
    const Eigen::Vector3d& near = shown.empty() ? keys : shown.back();
    shown.push_back(has_source_ ? xzx_angles_near(source * euler_angles_to_transform(keys).linear(), near) : keys);
  }
  return shown;
}

Eigen::Vector3d ShownAngles::key_angles(double t, const Eigen::Vector3d& shown, const Eigen::Vector3d& near) const {
  if (!has_source_) return shown;
  Eigen::Matrix3d source;
  Eigen::Vector3d keys;
  sample(t, source, keys);
  return xzx_angles_near(source.transpose() * euler_angles_to_transform(shown).linear(), near);
}

}  // namespace kinema
