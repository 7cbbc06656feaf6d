#include "common.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kinema/document/morph_names.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/parse_json.h"
#include "kinema/runtime/error.h"

namespace kinema::cli {

const std::set<std::string> kPoseOptions = {"--time", "--clip", "--angles"};
const std::set<std::string> kMeshPoseOptions = {"--time", "--clip", "--angles", "--morph"};

int chosen_clip(const OpenedFile& input, const Arguments& arguments) {
  const Model& model = input.model;
  const auto requested = arguments.value("--clip");
  if (!requested) return input.current_clip >= 0 ? input.current_clip : model.clips.empty() ? -1 : 0;
  for (size_t k = 0; k < model.clips.size(); ++k)
    if (model.clips[k].name == *requested) return static_cast<int>(k);
  const int index = arguments.integer("--clip", -1);
  if (index < 0 || index >= static_cast<int>(model.clips.size()))
    throw Error(model.path, "--clip " + *requested,
                "no such clip (the file has " + std::to_string(model.clips.size()) + ")");
  return index;
}

Skeleton read_angles(const std::string& path, const Skeleton& skeleton) {
  const nlohmann::json document = parse_json(path, read_file(path, 64u << 20));
  if (!document.is_object() || !document.contains("angles") || !document["angles"].is_array())
    throw Error(path, "", "expected an object with an \"angles\" array");
  const auto& angles = document["angles"];
  if (angles.size() != skeleton.size())
    throw Error(path, "angles", "has " + std::to_string(angles.size()) + " entries, the rig has " +
                                    std::to_string(skeleton.size()) + " bones");
  Skeleton posed = skeleton;
  for (size_t i = 0; i < angles.size(); ++i) {
    const auto& entry = angles[i];
    const std::string place = "angles[" + std::to_string(i) + "]";
    if (!entry.is_array() || entry.size() != 3) throw Error(path, place, "expected [θ1, θ2, θ3]");
    for (int d = 0; d < 3; ++d) {
      if (!entry[d].is_number() || !std::isfinite(entry[d].get<double>()))
        throw Error(path, place, "angle " + std::to_string(d) + " is not a finite number");
      posed[i].xzx(d) = entry[d].get<double>();
    }
  }
  return posed;
}

namespace {

// --morph MESH:TARGET=W, on top of the clip's weights.
void apply_morph_options(const Model& model, const Arguments& arguments, MorphWeights& weights) {
  if (!arguments.has("--morph")) return;
  for (const std::string& option : arguments.all("--morph")) {
    const std::size_t colon = option.rfind(':', option.find('='));
    const std::size_t equals = option.rfind('=');
    if (colon == std::string::npos || equals == std::string::npos || equals < colon)
      throw UsageError("--morph expects MESH:TARGET=W, got \"" + option + "\"");
    const std::string mesh = option.substr(0, colon), target = option.substr(colon + 1, equals - colon - 1);
    const std::string value = option.substr(equals + 1);
    char* end = nullptr;
    const double w = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(w))
      throw UsageError("--morph " + option + ": the weight \"" + value + "\" is not a finite number");
    const int s = morph_set_index(model.morphs, mesh);
    if (s < 0)
      throw Error(model.path, "--morph " + option,
                  "no mesh with morph targets is named or numbered \"" + mesh + "\" (the file has " +
                      std::to_string(model.morphs.size()) + ")");
    const int t = morph_target_index(model.morphs[s], target);
    if (t < 0)
      throw Error(model.path, "--morph " + option,
                  "mesh " + model.morphs[s].name + " has no target named or numbered \"" + target + "\" (it has " +
                      std::to_string(model.morphs[s].targets.size()) + ")");
    weights[s][t] = w;
  }
}

}  // namespace

ModelPose pose_from_arguments(const OpenedFile& input, const Arguments& arguments) {
  const Model& model = input.model;
  ModelPose pose;
  if (const auto angles = arguments.value("--angles")) {
    if (arguments.has("--time") || arguments.has("--clip"))
      throw UsageError("--angles gives the whole pose; it cannot be combined with --time or --clip");
    pose = model_pose_of(model, read_angles(*angles, model.skeleton));
  } else if (input.saved && !arguments.has("--time") && !arguments.has("--clip")) {
    pose = *input.saved;
  } else {
    pose = model_pose_at(model, chosen_clip(input, arguments), arguments.number("--time", 0.0));
  }
  apply_morph_options(model, arguments, pose.morphs);
  return pose;
}

std::string required_output(const Arguments& arguments) {
  const auto out = arguments.value("--out");
  if (!out || out->empty()) throw UsageError("--out is required");
  return *out;
}

std::string single_input(const Arguments& arguments) {
  if (arguments.positional.size() != 1)
    throw UsageError(arguments.positional.empty() ? "a FILE argument is required"
                                                  : "expected one FILE, got " +
                                                        std::to_string(arguments.positional.size()));
  return arguments.positional.front();
}

bool image_size(const Arguments& arguments, int min_side, int max_side, int& width, int& height) {
  const auto size = arguments.value("--size");
  if (!size) return false;
  const std::string range = std::to_string(min_side) + ".." + std::to_string(max_side);
  const size_t x = size->find('x');
  const auto side = [&](const std::string& digits) {
    if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError("--size expects WxH, e.g. 1280x800, got \"" + *size + "\"");
    const int value = std::stoi(digits);
    if (value < min_side || value > max_side)
      throw UsageError("--size: each side must be " + range + " pixels, got \"" + *size + "\"");
    return value;
  };
  if (x == std::string::npos) throw UsageError("--size expects WxH, e.g. 1280x800, got \"" + *size + "\"");
  width = side(size->substr(0, x));
  height = side(size->substr(x + 1));
  return true;
}

nlohmann::json json_vector(const Eigen::Vector3d& v) { return nlohmann::json::array({v(0), v(1), v(2)}); }

std::string dump_json(const nlohmann::json& value) { return value.dump(2) + "\n"; }

std::string obj_text(const Eigen::MatrixXd& U, const Eigen::MatrixXi& F) {
  std::string text;
  text.reserve(static_cast<size_t>(U.rows()) * 64 + static_cast<size_t>(F.rows()) * 32);
  char line[128];
  for (Eigen::Index v = 0; v < U.rows(); ++v) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", U(v, 0), U(v, 1), U(v, 2));
    text += line;
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", F(f, 0) + 1, F(f, 1) + 1, F(f, 2) + 1);
    text += line;
  }
  return text;
}

}  // namespace kinema::cli
