#pragma once
// What several subcommands share: choosing a clip, time and angles from the
// arguments, posing the model, reading A.json, writing numbers and OBJ files.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "arguments.h"
#include "kinema/runtime/model.h"

namespace kinema::cli {

// Options that every posing command accepts (pose, tips, render, ...).
extern const std::set<std::string> kPoseOptions;  // --time --clip --angles

// Options of the commands that draw or write the mesh (pose, render).
extern const std::set<std::string> kMeshPoseOptions;  // kPoseOptions and --morph

// The pose the arguments ask for: --angles A.json, or the clip at --time
// (default 0), or a document's saved pose. --angles excludes --time and --clip.
struct Pose {
  Skeleton skeleton;  // with the pose's angles (and a glTF clip's motion)
  Transforms T;       // rest -> pose space per bone
  MorphWeights morphs;  // per morph set, per target: the clip's (or default) weights, then --morph
  int clip = -1;
  double time = 0.0;
};

// What a command works on: a rig file (course .json, .gltf, .glb) as loaded,
// or a Kinema document (.kinema) seen as a model (document_model: the rig
// with the document's bones, clips and IK targets) with the pose its editor
// showed when it was saved.
struct Input {
  Model model;
  std::string rig;            // a document's rig file; empty for a rig
  int current_clip = -1;      // a document's clip being edited; -1 for a rig
  std::optional<Pose> saved;  // a document's shown pose
};
Input load_input(const std::string& path);

// The clip chosen by --clip K (an index or a name): by default a document's
// current clip, else clip 0 (none when the file has no animation: the bind
// pose). Returns -1 for no clip.
int chosen_clip(const Input& input, const Arguments& arguments);

// Pose angles from an A.json file: {"angles": [[θ1,θ2,θ3], ...]}, one entry
// per bone in file order, degrees. Throws kinema::Error naming the file.
Skeleton read_angles(const std::string& path, const Skeleton& skeleton);

// A document with neither --time, --clip nor --angles gives its saved pose.
// Each --morph MESH:TARGET=W (MESH a morph set's name or index, TARGET a
// target's name or index, W a finite weight) then sets one target's weight.
Pose pose_from_arguments(const Input& input, const Arguments& arguments);

// The mesh of a pose in rest space: the model's V and N morphed by the pose's
// weights (V and N themselves when the model has no morph targets).
void morphed_rest_mesh(const Model& model, const Pose& pose, Eigen::MatrixXd& V, Eigen::MatrixXd& N);

// The output path given by --out, or a UsageError.
std::string required_output(const Arguments& arguments);

// Exactly one positional FILE argument, or a UsageError.
std::string single_input(const Arguments& arguments);

// The --size WxH option: false when absent; a UsageError unless it is two
// decimal integers joined by 'x', each side within [min_side, max_side].
bool image_size(const Arguments& arguments, int min_side, int max_side, int& width, int& height);

// A JSON array of a vector's elements.
nlohmann::json json_vector(const Eigen::Vector3d& v);

// Serialises JSON with every double written to round-trip precision.
std::string dump_json(const nlohmann::json& value);

// A mesh as OBJ text: "v x y z" lines with 17 significant digits, then
// 1-based "f a b c" lines.
std::string obj_text(const Eigen::MatrixXd& U, const Eigen::MatrixXi& F);

}  // namespace kinema::cli
