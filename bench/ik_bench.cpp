// Inverse kinematics: forward kinematics, the finite-difference (seed) and
// analytic Jacobians, and the solvers on synthetic chains and trees and on the
// course rigs. Goals are always reachable: tips at random admissible angles
// from a fixed-seed generator. Results: docs/benchmarks.md (inverse kinematics).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <time.h>

#include "../tests/engine/ik_test_rigs.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/kinematics_jacobian.h"
#include "kinema/runtime/transformed_tips.h"

namespace {

using kinema::Skeleton;

// A chain for one effector, else a tree with that many branches.
Skeleton synthetic(int bones, int effectors, std::mt19937& rng) {
  return effectors == 1 ? kinema_test::random_chain(bones, rng, true)
                        : kinema_test::random_tree(bones, effectors, rng, true);
}

void BM_ForwardKinematics(benchmark::State& state) {
  std::mt19937 rng(1);
  Skeleton skeleton = kinema_test::random_chain(static_cast<int>(state.range(0)), rng, true);
  skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
  kinema::Transforms T;
  for (auto _ : state) {
    kinema::forward_kinematics(skeleton, T);
    benchmark::DoNotOptimize(T.data());
  }
}
BENCHMARK(BM_ForwardKinematics)->Arg(10)->Arg(60)->Arg(200);

template <bool analytic>
void BM_Jacobian(benchmark::State& state) {
  std::mt19937 rng(2);
  const int bones = static_cast<int>(state.range(0));
  Skeleton skeleton = synthetic(bones, static_cast<int>(state.range(1)), rng);
  skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
  const Eigen::VectorXi b = kinema_test::leaves(skeleton);
  Eigen::MatrixXd J;
  for (auto _ : state) {
    if (analytic)
      kinema::analytic_kinematics_jacobian(skeleton, b, J);
    else
      kinema::kinematics_jacobian(skeleton, b, J);
    benchmark::DoNotOptimize(J.data());
  }
}
void BM_JacobianFiniteDifferences(benchmark::State& state) { BM_Jacobian<false>(state); }
void BM_JacobianAnalytic(benchmark::State& state) { BM_Jacobian<true>(state); }
BENCHMARK(BM_JacobianFiniteDifferences)->ArgsProduct({{10, 60, 200}, {1, 5}});
BENCHMARK(BM_JacobianAnalytic)->ArgsProduct({{10, 60, 200}, {1, 5}});

// The analytic Jacobian as a solver calls it: workspace built once.
void BM_TipsAndJacobianReusedWorkspace(benchmark::State& state) {
  std::mt19937 rng(2);
  Skeleton skeleton = synthetic(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), rng);
  const Eigen::VectorXd A = kinema_test::random_admissible_angles(skeleton, rng);
  const Eigen::VectorXi b = kinema_test::leaves(skeleton);
  kinema::KinematicsWorkspace work(skeleton);
  Eigen::VectorXd x;
  Eigen::MatrixXd J;
  for (auto _ : state) {
    kinema::tips_and_jacobian(skeleton, A, b, work, x, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_TipsAndJacobianReusedWorkspace)->ArgsProduct({{10, 60, 200}, {1, 5}});

struct Problem {
  Skeleton skeleton;
  Eigen::VectorXi effectors;
  Eigen::VectorXd targets;
  double size = 1.0;
};

// This thread's CPU time: the machine is shared, and wall time there counts
// other processes' turns.
double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Solves the problems in turn, one per benchmark iteration, and reports the
// share reached (tips within 1e-5 of the model size), the mean iterations and
// the median CPU time of one solve.
void solve_problems(benchmark::State& state, const std::vector<Problem>& problems,
                    const std::string& solver, int max_iterations) {
  std::vector<double> seconds;
  size_t next = 0, reached = 0, solves = 0;
  double iterations = 0;
  for (auto _ : state) {
    const Problem& p = problems[next];
    next = (next + 1) % problems.size();
    kinema::IkJob job;
    job.skeleton = &p.skeleton;
    job.effectors = p.effectors;
    job.targets = p.targets;
    job.solver = solver;
    job.max_iterations = max_iterations;
    const double start = thread_seconds();
    job.Run();
    seconds.push_back(thread_seconds() - start);
    state.PauseTiming();
    const Eigen::VectorXd tips = kinema::transformed_tips(
        kinema::copy_skeleton_at(p.skeleton, job.angles), p.effectors);
    if ((tips - p.targets).norm() <= 1e-5 * p.size) ++reached;
    ++solves;
    iterations += job.iterations;
    state.ResumeTiming();
  }
  std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
  state.counters["reached"] = static_cast<double>(reached) / solves;
  state.counters["iters"] = iterations / solves;
  state.counters["median_cpu_us"] = 1e6 * seconds[seconds.size() / 2];
}

std::vector<Problem> synthetic_problems(int bones, int effectors, int count) {
  std::mt19937 rng(3);
  std::vector<Problem> problems(count);
  for (Problem& p : problems) {
    p.skeleton = synthetic(bones, effectors, rng);
    p.effectors = kinema_test::leaves(p.skeleton);
    p.targets = kinema::transformed_tips(
        kinema::copy_skeleton_at(p.skeleton, kinema_test::random_admissible_angles(p.skeleton, rng)),
        p.effectors);
    p.size = kinema_test::total_length(p.skeleton);
  }
  return problems;
}

void BM_IkSynthetic(benchmark::State& state, const std::string& solver, int max_iterations) {
  const auto problems =
      synthetic_problems(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 64);
  solve_problems(state, problems, solver, max_iterations);
}
BENCHMARK_CAPTURE(BM_IkSynthetic, lm, std::string("lm"), 100)
    ->ArgsProduct({{10, 60, 200}, {1, 3, 5}})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_IkSynthetic, pgd_analytic, std::string("pgd-analytic"), 1000)
    ->ArgsProduct({{10, 60, 200}, {1, 5}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IkSynthetic, pgd, std::string("pgd"), 1000)
    ->Args({10, 1})->Args({10, 5})->Args({60, 1})->Unit(benchmark::kMillisecond)->Iterations(16);

void BM_IkCourseRig(benchmark::State& state, const std::string& rig, const std::string& solver,
                    int max_iterations) {
  const std::string path = std::string(KINEMA_SHARED_ASSETS) + "/course/" + rig + ".json";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path).c_str());
    return;
  }
  const kinema::Model model = kinema::load_course_rig(path);
  std::mt19937 rng(4);
  std::vector<Problem> problems(1000);
  for (Problem& p : problems) {
    p.skeleton = model.skeleton;
    p.effectors = Eigen::Map<const Eigen::VectorXi>(model.ik_effectors.data(),
                                                    static_cast<Eigen::Index>(model.ik_effectors.size()));
    p.targets = kinema::transformed_tips(
        kinema::copy_skeleton_at(p.skeleton, kinema_test::random_admissible_angles(p.skeleton, rng)),
        p.effectors);
    p.size = kinema_test::total_length(p.skeleton);
  }
  solve_problems(state, problems, solver, max_iterations);
}
BENCHMARK_CAPTURE(BM_IkCourseRig, robot_arm_lm, std::string("robot-arm"), std::string("lm"), 100)
    ->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK_CAPTURE(BM_IkCourseRig, ikea_lamp_lm, std::string("ikea-lamp"), std::string("lm"), 100)
    ->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK_CAPTURE(BM_IkCourseRig, robot_arm_pgd, std::string("robot-arm"), std::string("pgd"), 1000)
    ->Unit(benchmark::kMillisecond)->Iterations(100);
BENCHMARK_CAPTURE(BM_IkCourseRig, ikea_lamp_pgd, std::string("ikea-lamp"), std::string("pgd"), 1000)
    ->Unit(benchmark::kMillisecond)->Iterations(100);

}  // namespace
