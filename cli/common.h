#pragma once
// What several subcommands share: choosing a clip, time and angles from the
// arguments, posing the model, reading A.json, writing numbers and OBJ files.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "arguments.h"
#include "kinema/document/opened_file.h"

namespace kinema::cli {

// Options that every posing command accepts (pose, tips, render, ...).
extern const std::set<std::string> kPoseOptions;  // --time --clip --angles

// Options of the commands that draw or write the mesh (pose, render).
extern const std::set<std::string> kMeshPoseOptions;  // kPoseOptions and --morph

// The clip chosen by --clip K (an index or a name): by default a document's
// current clip, else clip 0 (none when the file has no animation: the bind
// pose). Returns -1 for no clip.
int chosen_clip(const OpenedFile& input, const Arguments& arguments);

// Pose angles from an A.json file: {"angles": [[θ1,θ2,θ3], ...]}, one entry
// per bone in file order, degrees. Throws kinema::Error naming the file.
Skeleton read_angles(const std::string& path, const Skeleton& skeleton);

// The pose the arguments ask for: --angles A.json, or the clip at --time
// (default 0), or a document's saved pose. --angles excludes --time and --clip.
// A document with neither --time, --clip nor --angles gives its saved pose.
// Each --morph MESH:TARGET=W (MESH a morph set's name or index, TARGET a
// target's name or index, W a finite weight) then sets one target's weight.
ModelPose pose_from_arguments(const OpenedFile& input, const Arguments& arguments);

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
