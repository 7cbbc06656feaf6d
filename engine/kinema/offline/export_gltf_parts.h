#pragma once
// The parts both glTF exports share (export_gltf.h): the one that rebuilds a
// file from the model and the one that writes Kinema's changes into the glTF
// source it came from. A binary buffer built up with its views and accessors,
// the .glb container, clip sampling (key times, a uniform grid, adaptive
// refinement), joint limits in extras, and morph weights channels.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "kinema/offline/export_gltf.h"
#include "kinema/runtime/model.h"

namespace kinema::gltf_export {

using json = nlohmann::json;

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Below these a sampled component counts as equal to the node's static value,
// so no channel is written for it (relative to the model size for translations).
constexpr double kSameTranslation = 1e-9, kSameRotation = 1e-9, kSameScale = 1e-9;

// Adaptive sampling: an interval between samples is halved while playback at
// its midpoint strays more than this (relative to the model size), at most
// kMaxRefinements times (1024 times the base rate).
constexpr double kRefineTolerance = 2e-5;
constexpr int kMaxRefinements = 10;

// The binary buffer with its views and accessors, built up together. Values
// are stored in the host's byte order, which glTF's little-endian matches on
// every platform Kinema builds for.
struct Buffer {
  std::string bin;
  json views = json::array();
  json accessors = json::array();
  // Where these land in the file: the buffer's index, and the indices of its
  // first view and accessor (past those a source file already has).
  int index = 0, first_view = 0, first_accessor = 0;
};

// A buffer view of `size` bytes appended at a 4-byte boundary; returns its index.
int add_view(Buffer& buffer, const char* data, std::size_t size, int target);

template <typename T>
int add_accessor(Buffer& buffer, const std::vector<T>& values, int component_type, const char* type,
                 std::size_t count, int target, const json& min = nullptr, const json& max = nullptr) {
  const int view = add_view(buffer, reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T), target);
  json accessor = {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
  if (!min.is_null()) {
    accessor["min"] = min;
    accessor["max"] = max;
  }
  buffer.accessors.push_back(accessor);
  return buffer.first_accessor + static_cast<int>(buffer.accessors.size()) - 1;
}

// Per-component bounds of `width`-wide float elements, exactly as stored.
std::pair<json, json> bounds(const std::vector<float>& values, int width);

std::string base64(const std::string& bytes);

// The .glb container: a JSON chunk and a BIN chunk, each padded to 4 bytes.
std::string glb(std::string json_text, std::string bin);

// The exported file's bytes: the document with `bin` as its one buffer (the
// BIN chunk of a .glb, a data URI in a .gltf; none when empty), its views
// compressed with EXT_meshopt_compression first when asked
// (gltf_meshopt_encode.h).
std::string file_bytes(json document, std::string bin, bool binary, GltfCompression compression);

// A node's local transform, decomposed as glTF stores it.
struct LocalTRS {
  Eigen::Vector3d translation;
  Eigen::Quaterniond rotation;
  Eigen::Vector3d scale;
};

// An affine local transform as translation, rotation and scale (its polar
// decomposition; a shear is lost, which glTF's TRS cannot hold).
LocalTRS local_trs(const Eigen::Affine3d& local);
Eigen::Affine3d affine(const LocalTRS& L);

double quaternion_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Key times of a clip and whether each belongs to a stepped track or channel.
std::vector<std::pair<double, bool>> clip_key_times(const Clip& clip);

// Steps of a uniform grid of `fps` per second over the clip.
double grid_steps(const Clip& clip, double fps);

// Every key time, a uniform grid of at least fps per second, and the float just
// before each stepped key; as floats (what the file stores), sorted, unique.
std::vector<float> sample_times(const Clip& clip, double fps);

// What glTF LINEAR playback gives a fraction s of the way from sample a to b.
std::vector<LocalTRS> interpolate(const std::vector<LocalTRS>& a, const std::vector<LocalTRS>& b, double s);

// One sample of a clip: the locals of the nodes it animates at time t.
struct Sample {
  float t;
  std::vector<LocalTRS> locals;
};

// Samples at `times`, then each interval halved (up to kMaxRefinements times,
// and while fewer than kMaxExportSamples are taken) while `stray` (what
// LINEAR playback at the midpoint misses of the exact sample, relative to the
// model size) exceeds kRefineTolerance.
std::vector<Sample> refined_samples(const std::vector<float>& times, const std::function<Sample(float)>& sample_at,
                                    const std::function<double(const std::vector<LocalTRS>& played,
                                                               const Sample& exact)>& stray);

// Channels of one animated node, each written when it moves away from `rest`:
// translation and scale as VEC3, rotation as VEC4 kept sign-continuous (each
// sample on the same side as the previous one, so slerp never takes the long
// way round). `always_rotation` writes the rotation even when it stays.
void add_node_channels(const std::vector<Sample>& samples, std::size_t k, int node, const LocalTRS& rest,
                       double size, bool always_rotation, int input, Buffer& buffer, json& samplers, json& channels);

double model_size(const Eigen::MatrixXd& V);

json vector_json(const Eigen::Vector3d& v);
json quaternion_json(const Eigen::Quaterniond& q);

// A bone's finite limits, one entry per limited angle; a free side is left
// out (JSON has no infinity, and glTF readers may drop nulls from arrays).
json limits_json(const Bone& bone);

// An exported mesh with morph targets: the model's sets on it, one after
// another, and the node that carries it (a "weights" channel's target).
struct MorphedMesh {
  int node = -1;
  std::vector<int> sets;  // indices into Model::morphs, in target order
  std::size_t targets = 0;
};

// A clip's morph channels and morph tracks as one "weights" channel per
// exported mesh that they animate. A mesh holding one set that only a channel
// animates gets that channel exactly as it came (sampler, times, values); a
// mesh holding several sets, or whose targets have morph tracks (the editor's
// keys), is sampled at the union of the channels' and tracks' key times and
// the bone samples, LINEAR; a Catmull-Rom track adds a sample every 1/fps s
// between its keys, and a step track one just before each key, so that the
// LINEAR samples follow its curve.
void add_weights_channels(const Model& model, const Clip& clip, const std::vector<MorphedMesh>& meshes,
                          const std::vector<float>& bone_times, double fps, Buffer& buffer, json& samplers,
                          json& channels);

}  // namespace kinema::gltf_export

namespace kinema {

struct GltfExportJob;

// GltfExportJob::Run for a job with a source (export_gltf_source.cpp).
void run_source_export(GltfExportJob& job);

}  // namespace kinema
