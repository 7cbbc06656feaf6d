// kinema ik FILE --target BONE=x,y,z ... [--solver NAME] [--max-iters N] [--angles A.json] --out R.json
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "command.h"
#include "common.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/transformed_tips.h"

namespace kinema::cli {
namespace {

int bone_by_index_or_name(const Model& model, const std::string& text, const std::string& target) {
  for (size_t i = 0; i < model.skeleton.size(); ++i)
    if (model.skeleton[i].name == text) return static_cast<int>(i);
  char* end = nullptr;
  const long index = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || index < 0 || index >= static_cast<long>(model.skeleton.size()))
    throw UsageError("--target " + target + ": no bone named or numbered \"" + text + "\" (the rig has " +
                     std::to_string(model.skeleton.size()) + " bones)");
  return static_cast<int>(index);
}

// "BONE=x,y,z" -> bone index and goal.
std::pair<int, Eigen::Vector3d> parse_target(const Model& model, const std::string& target) {
  const size_t equals = target.rfind('=');
  if (equals == std::string::npos) throw UsageError("--target expects BONE=x,y,z, got \"" + target + "\"");
  const int bone = bone_by_index_or_name(model, target.substr(0, equals), target);
  Eigen::Vector3d goal;
  std::stringstream coordinates(target.substr(equals + 1));
  std::string part;
  int d = 0;
  while (std::getline(coordinates, part, ',')) {
    char* end = nullptr;
    const double value = std::strtod(part.c_str(), &end);
    if (d >= 3 || part.empty() || *end != '\0' || !std::isfinite(value))
      throw UsageError("--target expects BONE=x,y,z with three finite numbers, got \"" + target + "\"");
    goal(d++) = value;
  }
  if (d != 3) throw UsageError("--target expects BONE=x,y,z with three numbers, got \"" + target + "\"");
  return {bone, goal};
}

int run_ik(const std::vector<std::string>& args) {
  const Arguments arguments =
      parse_arguments(args, {"--target", "--solver", "--max-iters", "--angles", "--out"}, {});
  const std::string input = single_input(arguments);
  const std::string output = required_output(arguments);
  if (arguments.all("--target").empty()) throw UsageError("at least one --target BONE=x,y,z is required");
  const Input loaded = load_input(input);
  const Model& model = loaded.model;

  const Skeleton start =
      arguments.has("--angles") ? read_angles(*arguments.value("--angles"), model.skeleton)
      : loaded.saved            ? loaded.saved->skeleton  // a document starts from its pose, with its limits
                                : model.skeleton;
  const auto& targets = arguments.all("--target");
  IkJob job;
  job.skeleton = &start;
  job.effectors.resize(static_cast<Eigen::Index>(targets.size()));
  job.targets.resize(3 * static_cast<Eigen::Index>(targets.size()));
  for (size_t k = 0; k < targets.size(); ++k) {
    const auto [bone, goal] = parse_target(model, targets[k]);
    job.effectors(k) = bone;
    job.targets.segment<3>(3 * k) = goal;
  }
  if (const auto solver = arguments.value("--solver")) job.solver = *solver;
  job.max_iterations = arguments.integer("--max-iters", job.max_iterations);
  try {
    job.Validate();
  } catch (const Error& e) {
    throw UsageError(e.problem());
  }

  const auto begin = std::chrono::steady_clock::now();
  job.Run();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();

  const Skeleton solved = copy_skeleton_at(start, job.angles);
  const Eigen::VectorXd tips = transformed_tips(solved, job.effectors);
  nlohmann::json result;
  result["angles"] = nlohmann::json::array();
  for (const Bone& bone : solved) result["angles"].push_back(json_vector(bone.xzx));
  result["tips"] = nlohmann::json::array();
  for (Eigen::Index k = 0; k < job.effectors.size(); ++k)
    result["tips"].push_back(json_vector(tips.segment<3>(3 * k)));
  result["objective"] = job.objective;
  result["iterations"] = job.iterations;
  result["converged"] = job.converged;
  result["seconds"] = seconds;
  result["solver"] = job.solver;
  write_file_atomically(output, dump_json(result));
  std::cerr << "wrote " << output << " (" << job.solver << ", " << job.iterations << " iterations, objective "
            << job.objective << (job.converged ? ", converged" : ", not converged") << ")\n";
  return 0;
}

// The solver names are spelled out because registration runs during static
// initialisation, before kIkSolverNames may exist; cli_test checks they agree.
const char* const kIkHelp =
    "usage: kinema ik FILE --target BONE=x,y,z [--target ...] [--solver NAME]\n"
    "                 [--max-iters N] [--angles A.json] --out R.json\n\n"
    "Moves the tips of the given bones (index or name) to the goals, within the\n"
    "joint limits, starting from the rest angles or A.json. R.json holds angles\n"
    "(per bone, degrees), tips (in --target order), objective (sum of squared\n"
    "distances), iterations, converged, seconds and solver.\n"
    "  --solver NAME   lm (default): Levenberg-Marquardt on the analytic Jacobian\n"
    "                  pgd: the course's projected gradient descent (finite differences)\n"
    "                  pgd-analytic: the same descent on the analytic Jacobian\n"
    "  --max-iters N   iteration limit (default 100)\n";

}  // namespace

KINEMA_COMMAND("ik", "solve inverse kinematics for bone tips", kIkHelp, run_ik);

}  // namespace kinema::cli
