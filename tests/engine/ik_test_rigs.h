#pragma once
// Synthetic skeletons for the IK tests and benchmarks: chains and branching
// trees with random rest frames, lengths and joint limits from a seeded
// generator, and random admissible poses on them.
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "kinema/runtime/bone.h"
#include "kinema/runtime/transformed_tips.h"

namespace kinema_test {

// Two free unit bones along +x from the origin: bone 1's tail at (1, 0, 0).
inline kinema::Skeleton two_unit_bones() {
  kinema::Skeleton skeleton(2);
  skeleton[0].length = 1.0;
  skeleton[1].parent = 0;
  skeleton[1].length = 1.0;
  skeleton[1].rest_T.translation() = Eigen::Vector3d(1, 0, 0);
  return skeleton;
}

// A rest rotation about a random unit axis by up to max_degrees.
inline Eigen::Matrix3d random_rotation(std::mt19937& rng, double max_degrees) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  std::uniform_real_distribution<double> angle(-max_degrees, max_degrees);
  return Eigen::AngleAxisd(angle(rng) * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

// Bone i hangs from the tip of parents[i] (−1: from the origin), with a rest
// frame turned by up to 40° from its parent's and a length in [0.5, 1.5].
// limited: twists in [−120, 120], bends in [−100, 100]; otherwise free.
inline kinema::Skeleton random_skeleton(const std::vector<int>& parents, std::mt19937& rng,
                                        bool limited) {
  std::uniform_real_distribution<double> length(0.5, 1.5);
  kinema::Skeleton skeleton(parents.size());
  for (size_t i = 0; i < parents.size(); ++i) {
    kinema::Bone& bone = skeleton[i];
    bone.name = "bone" + std::to_string(i);
    bone.parent = parents[i];
    bone.length = length(rng);
    Eigen::Matrix3d parent_rotation = Eigen::Matrix3d::Identity();
    if (bone.parent >= 0) parent_rotation = skeleton[bone.parent].rest_T.linear();
    bone.rest_T.linear() = parent_rotation * random_rotation(rng, 40.0);
    bone.rest_T.translation() =
        bone.parent < 0 ? Eigen::Vector3d::Zero() : kinema::rest_tip(skeleton[bone.parent]);
    if (limited) {
      bone.xzx_min = Eigen::Vector3d(-120, -100, -120);
      bone.xzx_max = Eigen::Vector3d(120, 100, 120);
    }
  }
  return skeleton;
}

inline kinema::Skeleton random_chain(int bones, std::mt19937& rng, bool limited) {
  std::vector<int> parents(bones);
  for (int i = 0; i < bones; ++i) parents[i] = i - 1;
  return random_skeleton(parents, rng, limited);
}

// A tree of `bones` bones with `branches` leaves: `branches` chains of about
// equal length hanging from the tip of a common trunk of `bones / 4` bones.
inline kinema::Skeleton random_tree(int bones, int branches, std::mt19937& rng, bool limited) {
  std::vector<int> parents(bones);
  const int trunk = std::max(1, bones / 4);
  for (int i = 0; i < trunk; ++i) parents[i] = i - 1;
  const int per_branch = (bones - trunk) / branches;
  int i = trunk;
  for (int branch = 0; branch < branches; ++branch) {
    const int count = branch == branches - 1 ? bones - i : per_branch;
    for (int c = 0; c < count; ++c, ++i) parents[i] = c == 0 ? trunk - 1 : i - 1;
  }
  return random_skeleton(parents, rng, limited);
}

// Leaves of a skeleton (bones that are nobody's parent), in index order.
inline Eigen::VectorXi leaves(const kinema::Skeleton& skeleton) {
  std::vector<bool> has_child(skeleton.size(), false);
  for (const kinema::Bone& bone : skeleton)
    if (bone.parent >= 0) has_child[bone.parent] = true;
  std::vector<int> list;
  for (size_t i = 0; i < skeleton.size(); ++i)
    if (!has_child[i]) list.push_back(static_cast<int>(i));
  return Eigen::Map<Eigen::VectorXi>(list.data(), static_cast<Eigen::Index>(list.size()));
}

// Stacked angles drawn uniformly within each angle's limits (free angles in
// [−max_free, max_free]).
inline Eigen::VectorXd random_admissible_angles(const kinema::Skeleton& skeleton,
                                                std::mt19937& rng, double max_free = 180.0) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd A(3 * skeleton.size());
  for (size_t i = 0; i < skeleton.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      const double lo = std::max(skeleton[i].xzx_min(d), -max_free);
      const double hi = std::min(skeleton[i].xzx_max(d), max_free);
      A(3 * i + d) = lo + (hi - lo) * unit(rng);
    }
  return A;
}

inline double total_length(const kinema::Skeleton& skeleton) {
  double sum = 0.0;
  for (const kinema::Bone& bone : skeleton) sum += bone.length;
  return sum;
}

}  // namespace kinema_test
