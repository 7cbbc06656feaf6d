#pragma once
// Full-body IK goals on a humanoid: the default scene's figure
// (assets/default, 16 bones) with a foot bone added below each shin (18
// bones, ankle twists ±20° and bend ±40°), five effectors (head, both hands,
// both feet), each with the position and the frame rotation (T_b · rest_T_b)
// of a random admissible pose, solved from rest. Without the feet the
// effectors are the shins, whose tips are the ankles: a hip and a knee (4
// angles) then meet 6 numbers per leg, and the two legs over-determine the
// pelvis (the Jacobian has rank 28 of 30 rows), the harder problem. Shared by
// the IK tests and bench/ik_kdl_bench.cpp.
//
// Solved: every tip within 1e-4·L of its goal (L the sum of the bone
// lengths), every frame within 0.01°, every angle within its limits, all
// measured with forward kinematics on the answer.
#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "ik_test_rigs.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/bone_named.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"

namespace kinema_test {

struct FullBodyGoals {
  kinema::Skeleton skeleton;
  Eigen::VectorXi effectors;                   // head, hand_l, hand_r, foot_l, foot_r (or the shins)
  std::vector<std::vector<Eigen::Affine3d>> frames;  // per goal, per effector: tip frame
  double size = 0;                             // L, the sum of the bone lengths
};

// Each effector's tip frame at angles A: the rotation of T_b · rest_T_b, at
// the bone's tip.
inline std::vector<Eigen::Affine3d> tip_frames(const kinema::Skeleton& skeleton,
                                               const Eigen::VectorXi& effectors,
                                               const Eigen::VectorXd& A) {
  const kinema::Skeleton posed = kinema::copy_skeleton_at(skeleton, A);
  kinema::Transforms T;
  kinema::forward_kinematics(posed, T);
  std::vector<Eigen::Affine3d> frames;
  for (Eigen::Index e = 0; e < effectors.size(); ++e) {
    const kinema::Bone& bone = posed[effectors(e)];
    frames.push_back(T[effectors(e)] * bone.rest_T * Eigen::Translation3d(bone.length, 0, 0));
  }
  return frames;
}

// The figure, with a foot below each shin when asked: from the ankle (the
// shin's tip) 0.15 forward along +z, bending about the figure's left-right
// axis.
inline kinema::Skeleton full_body_skeleton(const bool feet) {
  kinema::Skeleton skeleton =
      kinema::load_course_rig(std::string(KINEMA_SOURCE_DIR) + "/assets/default/figure.json").skeleton;
  if (!feet) return skeleton;
  for (const char* side : {"l", "r"}) {
    const int shin = kinema::bone_named(skeleton, std::string("shin_") + side);
    kinema::Bone foot;
    foot.name = std::string("foot_") + side;
    foot.parent = shin;
    foot.length = 0.15;
    foot.rest_T.linear() << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    foot.rest_T.translation() = kinema::rest_tip(skeleton[shin]);
    foot.xzx_min = Eigen::Vector3d(-20, -40, -20);
    foot.xzx_max = Eigen::Vector3d(20, 40, 20);
    skeleton.push_back(foot);
  }
  return skeleton;
}

// `count` goals from a generator seeded with `seed`, on the figure with feet
// or (feet false) with the ankles as effectors.
inline FullBodyGoals full_body_goals(const int count, const unsigned seed, const bool feet) {
  FullBodyGoals goals;
  goals.skeleton = full_body_skeleton(feet);
  const char* names[] = {"head", "hand_l", "hand_r", feet ? "foot_l" : "shin_l", feet ? "foot_r" : "shin_r"};
  goals.effectors.resize(5);
  for (int e = 0; e < 5; ++e) goals.effectors(e) = kinema::bone_named(goals.skeleton, names[e]);
  goals.size = total_length(goals.skeleton);
  std::mt19937 rng(seed);
  for (int g = 0; g < count; ++g)
    goals.frames.push_back(tip_frames(goals.skeleton, goals.effectors, random_admissible_angles(goals.skeleton, rng)));
  return goals;
}

// The job for goal g: every effector at its tip position and frame rotation.
inline kinema::IkJob full_body_job(const FullBodyGoals& goals, const size_t g) {
  kinema::IkJob job;
  job.skeleton = &goals.skeleton;
  job.effectors = goals.effectors;
  const Eigen::Index k = goals.effectors.size();
  job.targets.resize(3 * k);
  job.oriented.resize(k);
  job.orientations.resize(4 * k);
  for (Eigen::Index e = 0; e < k; ++e) {
    const Eigen::Affine3d& frame = goals.frames[g][e];
    job.targets.segment<3>(3 * e) = frame.translation();
    job.oriented(e) = static_cast<int>(e);
    const Eigen::Quaterniond q(frame.linear());
    job.orientations.segment<4>(4 * e) = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  }
  return job;
}

inline bool full_body_solved(const FullBodyGoals& goals, const size_t g, const Eigen::VectorXd& A) {
  for (size_t i = 0; i < goals.skeleton.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (A(3 * i + d) < goals.skeleton[i].xzx_min(d) || A(3 * i + d) > goals.skeleton[i].xzx_max(d)) return false;
  const std::vector<Eigen::Affine3d> frames = tip_frames(goals.skeleton, goals.effectors, A);
  for (size_t e = 0; e < frames.size(); ++e) {
    const Eigen::Affine3d& goal = goals.frames[g][e];
    if ((frames[e].translation() - goal.translation()).norm() > 1e-4 * goals.size) return false;
    if (Eigen::AngleAxisd(frames[e].linear() * goal.linear().transpose()).angle() * 180.0 / M_PI > 0.01)
      return false;
  }
  return true;
}

}  // namespace kinema_test
