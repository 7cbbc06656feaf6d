// Kinema's default IK against Orocos KDL's ChainIkSolverPos_LMA and
// ChainIkSolverPos_NR_JL on the same chains and the same goals, in one program.
//
// Chain: the bones from the rig's root to its IK effector; each bone becomes
// RotX · RotZ · RotX joints (θ3, θ2, θ1: SPEC §1's R = Rx(θ3) Rz(θ2) Rx(θ1)) in
// its rest frame. An angle whose limits are equal is no joint at all but a
// fixed rotation (KDL's LMA knows no limits and would otherwise move it); the
// others are joints, limited for NR_JL. Rigs: robot-arm and ikea-lamp (the
// course) and a synthetic 7-joint arm (shoulder 3, elbow 1, wrist 3).
//
// Goals: 1000 per rig, the tip frame (position, and for 6-DoF the rotation of
// T_b · rest_T_b) of random admissible angles, fixed seed; every solve starts
// from the rest pose. Solved: tip within 1e-4·L of the goal (L the sum of the
// chain's bone lengths), frame within 0.01° for 6-DoF, every angle within its
// limits, all checked on Kinema's forward kinematics. Time: thread CPU time of
// the solve call alone (the machine is shared). Settings: Kinema's IkJob
// defaults (lm, 100 iterations, E ≤ 1e-12·L²); LMA's defaults (500 iterations)
// with task weights (1/L, 1/L, 1/L, 1, 1, 1), rotation weights 0 for position
// goals, eps 1e-5; NR_JL's defaults (100 iterations) with eps 1e-5·L, on
// ChainIkSolverVel_pinv for 6-DoF and on ChainIkSolverVel_wdls with rotation
// weights 0 for position goals (only on chains of 6 joints or more: on fewer,
// KDL 1.5.1's wdls fails an Eigen assertion). NR_JL's stop test always
// compares the whole frame, so on position goals it runs all its iterations.
// Full body (Kinema alone: KDL's solvers above take one chain): head, hands
// and feet of an 18-bone humanoid (the default figure with feet), and of the
// figure alone with the ankles as effectors, each a position and a rotation
// (tests/engine/ik_full_body.h), 1000 goals, from rest, at 100 and 1000
// iterations.
// Results: docs/benchmarks.md (inverse kinematics against KDL).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <map>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <memory>
#include <random>
#include <stdexcept>
#include <time.h>

#include "../tests/engine/ik_full_body.h"
#include "../tests/engine/ik_test_rigs.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"

namespace {

using kinema::Skeleton;

double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

KDL::Frame to_kdl(const Eigen::Affine3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

// A rig's chain from its root to the effector, as Kinema bones and as KDL
// joints, with the map between Kinema's stacked angles and KDL's joint array.
struct Rig {
  std::string name;
  Skeleton skeleton;
  int effector = 0;
  double size = 0;          // L, the sum of the chain's bone lengths
  KDL::Chain chain;
  std::vector<int> angle_of_joint;  // KDL joint -> index into Kinema's stacked angles
  KDL::JntArray q_min, q_max;
};

Rig make_rig(const std::string& name, const Skeleton& skeleton, const int effector) {
  Rig rig;
  rig.name = name;
  rig.skeleton = skeleton;
  rig.effector = effector;
  std::vector<int> path;
  for (int b = effector; b >= 0; b = skeleton[b].parent) path.push_back(b);
  std::reverse(path.begin(), path.end());
  // Fixed transforms between joints gather in `pending`; each joint's segment
  // carries the fixed transform that follows it.
  Eigen::Affine3d pending = Eigen::Affine3d::Identity();
  int last_joint = -1;  // -1: none yet; 0: RotX, 1: RotZ
  auto emit = [&](int joint) {
    if (last_joint < 0)
      rig.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(pending)));
    else
      rig.chain.addSegment(KDL::Segment(KDL::Joint(last_joint == 0 ? KDL::Joint::RotX : KDL::Joint::RotZ),
                                        to_kdl(pending)));
    pending.setIdentity();
    last_joint = joint;
  };
  std::vector<double> lo, hi;
  for (size_t k = 0; k < path.size(); ++k) {
    const kinema::Bone& bone = skeleton[path[k]];
    rig.size += bone.length;
    // Frame of the bone F_i = F_parent · rest_T_parent⁻¹ · rest_T_i · R_i.
    pending = pending * (k == 0 ? bone.rest_T
                                : skeleton[path[k - 1]].rest_T.inverse(Eigen::Isometry) * bone.rest_T);
    for (const int d : {2, 1, 0}) {  // θ3 (x), θ2 (z), θ1 (x)
      const Eigen::Vector3d axis = d == 1 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
      if (bone.xzx_min(d) == bone.xzx_max(d)) {
        pending = pending * Eigen::AngleAxisd(bone.xzx_min(d) * M_PI / 180.0, axis);
        continue;
      }
      emit(d == 1 ? 1 : 0);
      rig.angle_of_joint.push_back(3 * path[k] + d);
      lo.push_back(bone.xzx_min(d) * M_PI / 180.0);
      hi.push_back(bone.xzx_max(d) * M_PI / 180.0);
    }
  }
  pending = pending * Eigen::Translation3d(skeleton[effector].length, 0, 0);
  emit(-1);
  rig.q_min.resize(lo.size());
  rig.q_max.resize(hi.size());
  for (size_t j = 0; j < lo.size(); ++j) {
    rig.q_min(j) = lo[j];
    rig.q_max(j) = hi[j];
  }
  return rig;
}

// Kinema's angles (degrees, every bone) for a KDL joint array, other angles at rest.
Eigen::VectorXd kinema_angles(const Rig& rig, const KDL::JntArray& q) {
  Eigen::VectorXd A = kinema::skeleton_angles(rig.skeleton);
  for (size_t j = 0; j < rig.angle_of_joint.size(); ++j) A(rig.angle_of_joint[j]) = q(j) * 180.0 / M_PI;
  return A;
}

// Tip frame of the effector (rotation of T_b · rest_T_b, tip position).
Eigen::Affine3d tip_frame(const Rig& rig, const Eigen::VectorXd& A) {
  const Skeleton posed = kinema::copy_skeleton_at(rig.skeleton, A);
  kinema::Transforms T;
  kinema::forward_kinematics(posed, T);
  return T[rig.effector] * posed[rig.effector].rest_T * Eigen::Translation3d(posed[rig.effector].length, 0, 0);
}

bool solved(const Rig& rig, const Eigen::VectorXd& A, const Eigen::Affine3d& goal, const bool six_dof) {
  for (size_t i = 0; i < rig.skeleton.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (A(3 * i + d) < rig.skeleton[i].xzx_min(d) || A(3 * i + d) > rig.skeleton[i].xzx_max(d)) return false;
  const Eigen::Affine3d frame = tip_frame(rig, A);
  if ((frame.translation() - goal.translation()).norm() > 1e-4 * rig.size) return false;
  return !six_dof || Eigen::AngleAxisd(frame.linear() * goal.linear().transpose()).angle() * 180.0 / M_PI <= 0.01;
}

Rig course_rig(const std::string& name) {
  const std::string path = std::string(KINEMA_SHARED_ASSETS) + "/course/" + name + ".json";
  if (!std::filesystem::exists(path)) throw std::runtime_error("missing " + path);
  const kinema::Model model = kinema::load_course_rig(path);
  return make_rig(name, model.skeleton, model.ik_effectors.at(0));
}

// Upper arm and forearm of 0.4, hand of 0.1: shoulder θ1 θ2 θ3, elbow bend,
// wrist θ1 θ2 θ3 (twists ±170°, bends ±120°), the elbow's twists locked at 0.
Rig seven_joint_arm() {
  Skeleton arm(3);
  const double lengths[3] = {0.4, 0.4, 0.1};
  for (int i = 0; i < 3; ++i) {
    arm[i].name = "arm" + std::to_string(i);
    arm[i].parent = i - 1;
    arm[i].length = lengths[i];
    arm[i].rest_T.translation() = Eigen::Vector3d(i == 0 ? 0 : i == 1 ? 0.4 : 0.8, 0, 0);
    arm[i].xzx_min = Eigen::Vector3d(-170, -120, -170);
    arm[i].xzx_max = Eigen::Vector3d(170, 120, 170);
  }
  arm[1].xzx_min = Eigen::Vector3d(0, -120, 0);
  arm[1].xzx_max = Eigen::Vector3d(0, 120, 0);
  return make_rig("seven-joint-arm", arm, 2);
}

struct Goals {
  Rig rig;
  std::vector<Eigen::Affine3d> frames;
};

const Goals& goals_for(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Goals>> cache;
  auto& entry = cache[name];
  if (!entry) {
    entry = std::make_unique<Goals>();
    entry->rig = name == "seven-joint-arm" ? seven_joint_arm() : course_rig(name);
    // The KDL chain must be the same chain: compare its forward kinematics.
    KDL::ChainFkSolverPos_recursive fk(entry->rig.chain);
    std::mt19937 rng(7);
    for (int g = 0; g < 1000; ++g) {
      const Eigen::VectorXd A = kinema_test::random_admissible_angles(entry->rig.skeleton, rng);
      entry->frames.push_back(tip_frame(entry->rig, A));
      KDL::JntArray q(entry->rig.angle_of_joint.size());
      for (size_t j = 0; j < entry->rig.angle_of_joint.size(); ++j) q(j) = A(entry->rig.angle_of_joint[j]) * M_PI / 180.0;
      KDL::Frame f;
      fk.JntToCart(q, f);
      const KDL::Frame expected = to_kdl(entry->frames.back());
      if (!KDL::Equal(f, expected, 1e-9)) throw std::runtime_error(name + ": KDL chain differs from the rig");
    }
  }
  return *entry;
}

// The goals of a rig, or null after marking the benchmark skipped (a course
// rig missing from ../shared/assets, or a chain that does not match the rig).
const Goals* goals_or_skip(benchmark::State& state, const std::string& name) {
  try {
    return &goals_for(name);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void report(benchmark::State& state, std::vector<double>& seconds, const size_t solved_count, const size_t solves) {
  std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
  state.counters["solved"] = static_cast<double>(solved_count) / solves;
  state.counters["median_cpu_us"] = 1e6 * seconds[seconds.size() / 2];
}

void BM_Kinema(benchmark::State& state, const std::string& name, const bool six_dof) {
  const Goals* found = goals_or_skip(state, name);
  if (!found) return;
  const Goals& goals = *found;
  const Rig& rig = goals.rig;
  std::vector<double> seconds;
  size_t next = 0, solved_count = 0, solves = 0;
  for (auto _ : state) {
    const Eigen::Affine3d& goal = goals.frames[next];
    next = (next + 1) % goals.frames.size();
    kinema::IkJob job;
    job.skeleton = &rig.skeleton;
    job.effectors = Eigen::VectorXi::Constant(1, rig.effector);
    job.targets = goal.translation();
    if (six_dof) {
      const Eigen::Quaterniond q(goal.linear());
      job.oriented = Eigen::VectorXi::Zero(1);
      job.orientations = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    }
    const double start = thread_seconds();
    job.Run();
    seconds.push_back(thread_seconds() - start);
    state.PauseTiming();
    solved_count += solved(rig, job.angles, goal, six_dof);
    ++solves;
    state.ResumeTiming();
  }
  report(state, seconds, solved_count, solves);
}

template <typename Solver>
void run_kdl(benchmark::State& state, const Goals& goals, const bool six_dof, Solver& solver) {
  const Rig& rig = goals.rig;
  const unsigned joints = static_cast<unsigned>(rig.angle_of_joint.size());
  KDL::JntArray rest(joints), q(joints);
  const Eigen::VectorXd A0 = kinema::skeleton_angles(rig.skeleton);
  for (unsigned j = 0; j < joints; ++j) rest(j) = A0(rig.angle_of_joint[j]) * M_PI / 180.0;
  std::vector<double> seconds;
  size_t next = 0, solved_count = 0, solves = 0;
  for (auto _ : state) {
    const Eigen::Affine3d& goal = goals.frames[next];
    next = (next + 1) % goals.frames.size();
    const KDL::Frame target = to_kdl(goal);
    const double start = thread_seconds();
    solver.CartToJnt(rest, target, q);
    seconds.push_back(thread_seconds() - start);
    state.PauseTiming();
    solved_count += solved(rig, kinema_angles(rig, q), goal, six_dof);
    ++solves;
    state.ResumeTiming();
  }
  report(state, seconds, solved_count, solves);
}

void BM_KdlLma(benchmark::State& state, const std::string& name, const bool six_dof) {
  const Goals* found = goals_or_skip(state, name);
  if (!found) return;
  const Goals& goals = *found;
  Eigen::Matrix<double, 6, 1> L;
  const double r = six_dof ? 1.0 : 0.0;
  L << 1 / goals.rig.size, 1 / goals.rig.size, 1 / goals.rig.size, r, r, r;
  KDL::ChainIkSolverPos_LMA solver(goals.rig.chain, L, 1e-5);
  run_kdl(state, goals, six_dof, solver);
}

void BM_KdlNrJl(benchmark::State& state, const std::string& name, const bool six_dof) {
  const Goals* found = goals_or_skip(state, name);
  if (!found) return;
  const Goals& goals = *found;
  const KDL::Chain& chain = goals.rig.chain;
  if (!six_dof && chain.getNrOfJoints() < 6) {
    state.SkipWithError("KDL 1.5.1's ChainIkSolverVel_wdls fails an Eigen assertion on chains of fewer than 6 joints");
    return;
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv pinv(chain);
  KDL::ChainIkSolverVel_wdls wdls(chain);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Identity(6, 6);
  weights(3, 3) = weights(4, 4) = weights(5, 5) = 0.0;
  wdls.setWeightTS(weights);
  KDL::ChainIkSolverVel& velocity = six_dof ? static_cast<KDL::ChainIkSolverVel&>(pinv) : wdls;
  KDL::ChainIkSolverPos_NR_JL solver(chain, goals.rig.q_min, goals.rig.q_max, fk, velocity, 100,
                                     1e-5 * goals.rig.size);
  run_kdl(state, goals, six_dof, solver);
}

void BM_KinemaFullBody(benchmark::State& state, const bool feet) {
  static const kinema_test::FullBodyGoals with_feet = kinema_test::full_body_goals(1000, 7, true);
  static const kinema_test::FullBodyGoals with_ankles = kinema_test::full_body_goals(1000, 7, false);
  const kinema_test::FullBodyGoals& goals = feet ? with_feet : with_ankles;
  std::vector<double> seconds;
  size_t next = 0, solved_count = 0, solves = 0;
  for (auto _ : state) {
    kinema::IkJob job = kinema_test::full_body_job(goals, next);
    job.max_iterations = static_cast<int>(state.range(0));
    const double start = thread_seconds();
    job.Run();
    seconds.push_back(thread_seconds() - start);
    state.PauseTiming();
    solved_count += kinema_test::full_body_solved(goals, next, job.angles);
    ++solves;
    next = (next + 1) % goals.frames.size();
    state.ResumeTiming();
  }
  report(state, seconds, solved_count, solves);
}

#define KINEMA_KDL_ROWS(rig, label)                                                                        \
  BENCHMARK_CAPTURE(BM_Kinema, label##_position, std::string(rig), false)->Iterations(1000)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(BM_KdlLma, label##_position, std::string(rig), false)->Iterations(1000)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(BM_KdlNrJl, label##_position, std::string(rig), false)->Iterations(1000)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(BM_Kinema, label##_6dof, std::string(rig), true)->Iterations(1000)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(BM_KdlLma, label##_6dof, std::string(rig), true)->Iterations(1000)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(BM_KdlNrJl, label##_6dof, std::string(rig), true)->Iterations(1000)->Unit(benchmark::kMicrosecond)

KINEMA_KDL_ROWS("robot-arm", robot_arm);
KINEMA_KDL_ROWS("ikea-lamp", ikea_lamp);
KINEMA_KDL_ROWS("seven-joint-arm", seven_joint_arm);
BENCHMARK_CAPTURE(BM_KinemaFullBody, humanoid_18_bones, true)->ArgName("max_iterations")->Arg(100)->Arg(1000)->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_KinemaFullBody, figure_ankles, false)->ArgName("max_iterations")->Arg(100)->Arg(1000)->Iterations(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
