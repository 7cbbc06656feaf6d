#pragma once
// A clip of one skeleton played on another: each mapped target bone turns in
// the world as its source bone turns, and the root moves as the source's root
// moves, scaled by the ratio of the legs.
//
// Rest poses are aligned first, so that a T-pose source drives an A-pose
// target: per mapped bone b, A_b is the rotation that carries the target's
// rest directions onto the source's, measured from the bone's joint to the
// joints of its nearest mapped descendants (with two or more, not all in one
// line, the rotation that fits them best, Wahba's problem, so that the hips
// turn the same way on both rigs; with one, the shortest arc; with none, the
// bone's own axis). Then at each time, with D_s the source bone's rotation
// from rest to pose (the rotation of its pose transform),
//   R_b = D_s · A_b
// is the target bone's rotation from rest to pose, and its angles are
//   R(xzx_b) = rest_Rᵀ · R_parentᵀ · R_b · rest_R
// made continuous from sample to sample (xzx_angles_near). A map root (a
// mapped bone with no mapped ancestor) also takes a translation track: its
// joint goes to
//   p_b = p_b,rest + root_scale · (p_s − p_s,rest)
// with p_s the source bone's joint. Unmapped target bones keep their angles;
// unmapped source bones are left out (the target bones below them follow
// their world rotation all the same). Scale in the source's pose transforms
// is not carried: D_s is the rotation nearest to each (polar decomposition).
//
// On the same skeleton with other names the clip is the same motion at every
// sample (A_b = I); with longer legs, root_scale = leg ratio keeps a planted
// foot planted (tests/engine/retarget_test.cpp measures both).
//
// Inputs:
//   source       the source's rest skeleton (rest_T, parents)
//   source_pose  the source's pose transforms (rest -> pose, #source bones) at a time
//   target       the target's rest skeleton; its angles are kept for unmapped bones
//   map          #target bones: the source bone driving each, or -1 (bone_map.h)
//   times        sample times, seconds, finite, ≥ 0, strictly increasing
//   root_scale   > 0: how far a map root moves per unit its source moves
//   interpolation  of the tracks made
// Outputs:
//   tracks              one per mapped bone, a key at every time, sorted by bone
//   translation_tracks  one per map root, likewise
//
// Validate() rejects: a skeleton missing, a map whose size is not the
// target's bone count, a map entry outside [-1, #source bones), a source bone
// mapped twice, a map with no bone mapped, no times, times not finite,
// negative or not strictly increasing, more than kMaxRetargetSamples of
// them, and a root scale not finite and positive. Run() also throws when
// source_pose returns a transform count other than the source's bone count,
// or a transform that is not finite.
#include <functional>
#include <vector>

#include "kinema/runtime/bone.h"
#include "kinema/runtime/keyframes.h"

namespace kinema {

constexpr std::size_t kMaxRetargetSamples = 1'000'000;

struct RetargetJob {
  // Inputs
  const Skeleton* source = nullptr;
  std::function<void(double t, Transforms& T)> source_pose;
  const Skeleton* target = nullptr;
  std::vector<int> map;
  std::vector<double> times;
  double root_scale = 1.0;
  Interpolation interpolation = Interpolation::Linear;
  // Outputs
  std::vector<Track> tracks;
  std::vector<Track> translation_tracks;

  void Validate() const;
  void Run();
};

}  // namespace kinema
