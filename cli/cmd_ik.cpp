// kinema ik FILE --target BONE=x,y,z ... [--orient|--pole|--chain|--weight BONE=...] [--solver NAME]
//           [--max-iters N] [--angles A.json] --out R.json
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "command.h"
#include "common.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/transformed_tips.h"

namespace kinema::cli {
namespace {

int bone_by_index_or_name(const Model& model, const std::string& text, const std::string& option,
                          const std::string& given) {
  for (size_t i = 0; i < model.skeleton.size(); ++i)
    if (model.skeleton[i].name == text) return static_cast<int>(i);
  char* end = nullptr;
  const long index = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || index < 0 || index >= static_cast<long>(model.skeleton.size()))
    throw UsageError(option + " " + given + ": no bone named or numbered \"" + text + "\" (the rig has " +
                     std::to_string(model.skeleton.size()) + " bones)");
  return static_cast<int>(index);
}

// "BONE=v1,v2,..." with between `fewest` and `most` finite numbers -> bone index and values.
std::pair<int, std::vector<double>> parse_bone_values(const Model& model, const std::string& option,
                                                      const std::string& given, const std::string& form,
                                                      const size_t fewest, const size_t most) {
  const std::string expected = option + " expects " + form;
  const size_t equals = given.rfind('=');
  if (equals == std::string::npos) throw UsageError(expected + ", got \"" + given + "\"");
  const int bone = bone_by_index_or_name(model, given.substr(0, equals), option, given);
  std::vector<double> values;
  std::stringstream numbers(given.substr(equals + 1));
  std::string part;
  while (std::getline(numbers, part, ',')) {
    char* end = nullptr;
    const double value = std::strtod(part.c_str(), &end);
    if (values.size() >= most || part.empty() || *end != '\0' || !std::isfinite(value))
      throw UsageError(expected + " with finite numbers, got \"" + given + "\"");
    values.push_back(value);
  }
  if (values.size() < fewest) throw UsageError(expected + ", got \"" + given + "\"");
  return {bone, values};
}

// The position of `bone` among the --target bones: the effector an option refers to.
Eigen::Index effector_of(const IkJob& job, const int bone, const std::string& option, const std::string& given,
                         std::vector<bool>& taken) {
  Eigen::Index found = -1;
  for (Eigen::Index e = 0; e < job.effectors.size(); ++e)
    if (job.effectors(e) == bone) {
      if (found >= 0) throw UsageError(option + " " + given + ": the bone has more than one --target");
      found = e;
    }
  if (found < 0) throw UsageError(option + " " + given + ": the bone has no --target");
  if (taken[found]) throw UsageError(option + " " + given + ": given twice for the same bone");
  taken[found] = true;
  return found;
}

int run_ik(const std::vector<std::string>& args) {
  const Arguments arguments = parse_arguments(
      args, {"--target", "--orient", "--pole", "--chain", "--weight", "--solver", "--max-iters", "--angles", "--out"},
      {});
  const std::string input = single_input(arguments);
  const std::string output = required_output(arguments);
  if (arguments.all("--target").empty()) throw UsageError("at least one --target BONE=x,y,z is required");
  const OpenedFile loaded = open_rig_or_document(input);
  const Model& model = loaded.model;

  const Skeleton start =
      arguments.has("--angles") ? read_angles(*arguments.value("--angles"), model.skeleton)
      : loaded.saved            ? loaded.saved->skeleton  // a document starts from its pose, with its limits
                                : model.skeleton;
  const auto& targets = arguments.all("--target");
  const Eigen::Index k = static_cast<Eigen::Index>(targets.size());
  IkJob job;
  job.skeleton = &start;
  job.effectors.resize(k);
  job.targets.resize(3 * k);
  for (Eigen::Index e = 0; e < k; ++e) {
    const auto [bone, goal] = parse_bone_values(model, "--target", targets[e], "BONE=x,y,z", 3, 3);
    job.effectors(e) = bone;
    job.targets.segment<3>(3 * e) = Eigen::Vector3d(goal[0], goal[1], goal[2]);
  }
  std::vector<bool> oriented(k, false), poled(k, false), chained(k, false), weighted(k, false);
  for (const std::string& given : arguments.all("--orient")) {
    const auto [bone, q] = parse_bone_values(model, "--orient", given, "BONE=w,x,y,z", 4, 4);
    const Eigen::Index e = effector_of(job, bone, "--orient", given, oriented);
    job.oriented.conservativeResize(job.oriented.size() + 1);
    job.oriented(job.oriented.size() - 1) = static_cast<int>(e);
    job.orientations.conservativeResize(job.orientations.size() + 4);
    job.orientations.tail<4>() = Eigen::Vector4d(q[0], q[1], q[2], q[3]);
  }
  for (const std::string& given : arguments.all("--pole")) {
    const auto [bone, point] = parse_bone_values(model, "--pole", given, "BONE=x,y,z", 3, 3);
    const Eigen::Index e = effector_of(job, bone, "--pole", given, poled);
    job.poled.conservativeResize(job.poled.size() + 1);
    job.poled(job.poled.size() - 1) = static_cast<int>(e);
    job.poles.conservativeResize(job.poles.size() + 3);
    job.poles.tail<3>() = Eigen::Vector3d(point[0], point[1], point[2]);
  }
  for (const std::string& given : arguments.all("--chain")) {
    const auto [bone, n] = parse_bone_values(model, "--chain", given, "BONE=N", 1, 1);
    if (n[0] != std::floor(n[0]) || n[0] < 0 || n[0] > 1e6)
      throw UsageError("--chain expects BONE=N with a whole number N >= 0, got \"" + given + "\"");
    const Eigen::Index e = effector_of(job, bone, "--chain", given, chained);
    if (job.chain_lengths.size() == 0) job.chain_lengths = Eigen::VectorXi::Zero(k);
    job.chain_lengths(e) = static_cast<int>(n[0]);
  }
  for (const std::string& given : arguments.all("--weight")) {
    const auto [bone, w] = parse_bone_values(model, "--weight", given, "BONE=P[,R]", 1, 2);
    const Eigen::Index e = effector_of(job, bone, "--weight", given, weighted);
    if (job.weights.size() == 0) job.weights = Eigen::VectorXd::Ones(2 * k);
    job.weights(2 * e) = w[0];
    if (w.size() == 2) job.weights(2 * e + 1) = w[1];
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
  for (Eigen::Index e = 0; e < k; ++e) result["tips"].push_back(json_vector(tips.segment<3>(3 * e)));
  result["effectors"] = nlohmann::json::array();
  for (Eigen::Index e = 0; e < k; ++e) {
    nlohmann::json effector;
    effector["bone"] = job.effectors(e);
    effector["position_error"] = job.position_errors(e);
    // null where the bone has no --orient
    effector["orientation_error_deg"] =
        std::isnan(job.orientation_errors_deg(e)) ? nlohmann::json() : nlohmann::json(job.orientation_errors_deg(e));
    result["effectors"].push_back(effector);
  }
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
    "usage: kinema ik FILE --target BONE=x,y,z [--target ...] [--orient BONE=w,x,y,z]\n"
    "                 [--pole BONE=x,y,z] [--chain BONE=N] [--weight BONE=P[,R]]\n"
    "                 [--solver NAME] [--max-iters N] [--angles A.json] --out R.json\n\n"
    "Moves the tips of the given bones (index or name) to the goals, within the\n"
    "joint limits, starting from the rest angles or A.json. R.json holds angles\n"
    "(per bone, degrees), tips (in --target order), effectors (per --target: bone,\n"
    "position_error in model units, orientation_error_deg or null), objective,\n"
    "iterations, converged, seconds and solver.\n"
    "  --orient BONE=w,x,y,z  also turn the bone's frame to this unit quaternion\n"
    "  --pole BONE=x,y,z      bend the bone's chain towards this point (secondary)\n"
    "  --chain BONE=N         move only the bone and its N-1 nearest ancestors\n"
    "                         (0: every ancestor, the default)\n"
    "  --weight BONE=P[,R]    position and rotation weights (default 1, 1)\n"
    "  (each names a --target bone; they need the lm solver)\n"
    "  --solver NAME   lm (default): Levenberg-Marquardt on the analytic Jacobian\n"
    "                  pgd: the course's projected gradient descent (finite differences)\n"
    "                  pgd-analytic: the same descent on the analytic Jacobian\n"
    "  --max-iters N   iteration limit (default 100)\n";

}  // namespace

KINEMA_COMMAND("ik", "solve inverse kinematics for bone tips", kIkHelp, run_ik);

}  // namespace kinema::cli
