// The Assimp half of load_assimp (load_assimp.h), built as the module
// libkinema_assimp.so: only the importer's child process loads Assimp, so a
// command that reads no FBX, Collada, BVH, OBJ or PLY never does.
#include "kinema/offline/assimp_import.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/DefaultIOSystem.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <vector>

#include "kinema/offline/encode_png.h"
#include "kinema/offline/export_gltf_parts.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/offline/unkept_parts.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Assimp's file access, kept inside the folder of the file being read.
class FolderIOSystem : public Assimp::DefaultIOSystem {
 public:
  explicit FolderIOSystem(const std::string& file) : file_(file), folder_(fs::weakly_canonical(fs::absolute(file)).parent_path()) {}

  bool Exists(const char* path) const override { return inside(path) && DefaultIOSystem::Exists(path); }
  Assimp::IOStream* Open(const char* path, const char* mode) override {
    if (std::strchr(mode, 'w') || std::strchr(mode, 'a') || !inside(path)) return nullptr;
    return DefaultIOSystem::Open(path, mode);
  }

 private:
  bool inside(const char* path) const {
    std::error_code ec;
    const fs::path resolved = fs::weakly_canonical(fs::absolute(path), ec);
    if (ec) return false;
    const std::string folder = folder_.string() + "/", target = resolved.string();
    return target.compare(0, folder.size(), folder) == 0;
  }

  std::string file_;
  fs::path folder_;
};

json matrix_json(const aiMatrix4x4& m) {
  json out = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out.push_back(m[r][c]);  // glTF is column-major, Assimp row-major
  return out;
}

Eigen::Matrix4d eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  return out;
}

std::string uri_encoded(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (c == ' ' || c == '%' || c == '#' || c == '?') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out.push_back(c);
    }
  }
  return out;
}

// What Assimp says it skips (a Collada morph controller, say: "Unable to
// find geometry for ID ... Skipping."), which would otherwise be lost
// without a word. Assimp logs through one global logger, which is this
// child process's alone.
class SkippedParts : public Assimp::LogStream {
 public:
  explicit SkippedParts(std::vector<std::string>& out) : out_(out) {}
  void write(const char* message) override {
    std::string text = message;
    if (text.find("Skipping") == std::string::npos && text.find("skipping") == std::string::npos) return;
    const std::size_t start = text.find(": ");  // after "Warn,  T0"
    text = start == std::string::npos ? text : text.substr(start + 2);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (out_.size() < 20) out_.push_back(text);
  }

 private:
  std::vector<std::string>& out_;
};

void append_bytes(std::vector<char>& to, const void* from, std::size_t size) {
  const char* bytes = static_cast<const char*>(from);
  to.insert(to.end(), bytes, bytes + size);
}

// Bone influences per vertex, end to end: vertex v's (bone index in the
// mesh, weight) pairs are entries[start[v], start[v + 1]). One list for a
// whole mesh, where a list per vertex allocated at every face corner.
struct VertexInfluences {
  std::vector<std::size_t> start{0};
  std::vector<std::pair<int, float>> entries;

  std::size_t vertices() const { return start.size() - 1; }
  std::size_t count(std::size_t v) const { return start[v + 1] - start[v]; }
  const std::pair<int, float>& at(std::size_t v, std::size_t k) const { return entries[start[v] + k]; }
  // Appends vertex v of `from` as the next vertex.
  void append(const VertexInfluences& from, std::size_t v) {
    entries.insert(entries.end(), from.entries.begin() + from.start[v], from.entries.begin() + from.start[v + 1]);
    start.push_back(entries.size());
  }
};

// The face corners of a mesh joined by their bytes (position, normal, UV,
// influences, blend shape deltas): each distinct key gets the next vertex
// number. Keys live end to end in one buffer and an open-addressing table of
// vertex numbers finds them, where a map of strings allocated every key.
class CornerKeys {
 public:
  explicit CornerKeys(std::size_t corners) {
    std::size_t size = 16;
    while (size < 2 * corners) size *= 2;
    slots_.assign(size, kEmpty);
    starts_.reserve(corners + 1);
    starts_.push_back(0);
  }

  // The key of the next corner, to be filled before find_or_add.
  std::vector<char>& key() { return key_; }

  // The vertex number of key(); added says it is new.
  std::uint32_t find_or_add(bool& added) {
    const std::string_view wanted(key_.data(), key_.size());
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = std::hash<std::string_view>()(wanted) & mask;; slot = (slot + 1) & mask) {
      const std::uint32_t vertex = slots_[slot];
      if (vertex == kEmpty) {
        slots_[slot] = static_cast<std::uint32_t>(starts_.size() - 1);
        keys_.insert(keys_.end(), key_.begin(), key_.end());
        starts_.push_back(keys_.size());
        added = true;
        return slots_[slot];
      }
      if (std::string_view(keys_.data() + starts_[vertex], starts_[vertex + 1] - starts_[vertex]) == wanted) {
        added = false;
        return vertex;
      }
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  std::vector<std::uint32_t> slots_;
  std::vector<char> keys_, key_;
  std::vector<std::size_t> starts_;  // vertex v's key: keys_[starts_[v], starts_[v + 1])
};

// Assimp's scene as a glTF document with one buffer.
class SceneToGltf {
 public:
  // `unit`: metres per unit of the file, applied on a node above the
  // scene's root (so the rig is in metres, as glTF's), or 1.
  SceneToGltf(const std::string& file, const aiScene& scene, double unit) : file_(file), scene_(scene) {
    units_ = aiMatrix4x4(aiVector3D(static_cast<float>(unit)), aiQuaternion(), aiVector3D());
  }

  std::string run() {
    doc_["asset"] = {{"version", "2.0"}, {"generator", "Kinema load_assimp"}};
    doc_["bufferViews"] = json::array();
    doc_["accessors"] = json::array();
    doc_["nodes"] = json::array({{{"name", "units"}}});
    if (!units_.IsIdentity()) doc_["nodes"][0]["scale"] = {units_.a1, units_.b2, units_.c3};
    nodes_.push_back(nullptr);
    doc_["nodes"][0]["children"] = {add_node(*scene_.mRootNode)};
    doc_["scenes"] = json::array({{{"nodes", {0}}}});
    doc_["scene"] = 0;
    materials();
    // An incomplete scene's one mesh is Assimp's drawing of its nodes (SkeletonMeshBuilder), not the file's.
    const bool any_mesh = scene_.mNumMeshes > 0 && !(scene_.mFlags & AI_SCENE_FLAGS_INCOMPLETE);
    if (any_mesh) {
      for (std::size_t n = 1; n < nodes_.size(); ++n)
        for (unsigned k = 0; k < nodes_[n]->mNumMeshes; ++k) add_mesh_instance(static_cast<int>(n), nodes_[n]->mMeshes[k]);
    } else {
      drawn_skeleton();
    }
    animations();
    if (scene_.mNumCameras) unkept_.add("cameras", std::to_string(scene_.mNumCameras));
    if (scene_.mNumLights) unkept_.add("lights", std::to_string(scene_.mNumLights));
    for (const char* key : {"meshes", "skins", "materials", "textures", "images", "animations"})
      if (doc_.contains(key) && doc_[key].empty()) doc_.erase(key);
    doc_["buffers"] = json::array({{{"byteLength", bin_.size()}}});
    return gltf_export::glb(doc_.dump(), bin_);
  }

  std::vector<std::string> unkept() const { return unkept_.lines(); }
  void skipped(const std::vector<std::string>& messages) {
    skipped_ = messages;
    for (const std::string& message : messages) unkept_.add("parts Assimp skipped", message);
  }
  const std::vector<std::string>& read_notes() const { return read_notes_; }

 private:
  int add_view(const void* data, std::size_t bytes, int target) {
    while (bin_.size() % 4) bin_.push_back('\0');
    json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target) view["target"] = target;
    bin_.append(static_cast<const char*>(data), bytes);
    doc_["bufferViews"].push_back(view);
    return static_cast<int>(doc_["bufferViews"].size()) - 1;
  }

  template <typename T>
  int add_accessor(const std::vector<T>& values, int component, const char* type, std::size_t width, int target = 0) {
    const int view = add_view(values.data(), values.size() * sizeof(T), target);
    doc_["accessors"].push_back({{"bufferView", view}, {"componentType", component}, {"count", values.size() / width}, {"type", type}});
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }

  int add_node(const aiNode& node) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back(&node);
    const std::string name = node.mName.C_Str();
    if (!node_by_name_.count(name)) node_by_name_[name] = index;
    json out = {{"name", name}};
    if (!node.mTransformation.IsIdentity()) local_transform(node.mTransformation, out);
    doc_["nodes"].push_back(out);
    json children = json::array();
    for (unsigned c = 0; c < node.mNumChildren; ++c) children.push_back(add_node(*node.mChildren[c]));
    if (!children.empty()) doc_["nodes"][index]["children"] = children;
    return index;
  }

  // A node's local matrix as translation, rotation and scale, which glTF
  // requires of a node an animation moves; as a matrix when it is sheared
  // (no TRS equals it).
  static void local_transform(const aiMatrix4x4& m, json& node) {
    aiVector3D scale, translation;
    aiQuaternion rotation;
    m.Decompose(scale, rotation, translation);
    const aiMatrix4x4 back(scale, rotation, translation);
    double worst = 0.0, size = 0.0;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(back[r][c] - m[r][c]))), size = std::max(size, double(std::abs(m[r][c])));
    if (worst > 1e-6 * std::max(1.0, size)) {
      node["matrix"] = matrix_json(m);
      return;
    }
    rotation.Normalize();
    if (translation != aiVector3D(0, 0, 0)) node["translation"] = {translation.x, translation.y, translation.z};
    if (rotation.w != 1.0f) node["rotation"] = {rotation.x, rotation.y, rotation.z, rotation.w};
    if (scale != aiVector3D(1, 1, 1)) node["scale"] = {scale.x, scale.y, scale.z};
  }

  // A node's rest transform in the document's space (units applied).
  aiMatrix4x4 global(int node) const {
    aiMatrix4x4 m = nodes_[node]->mTransformation;
    for (const aiNode* p = nodes_[node]->mParent; p; p = p->mParent) m = p->mTransformation * m;
    return units_ * m;
  }

  void child_node(int parent, json node) {
    doc_["nodes"].push_back(node);
    json& children = doc_["nodes"][parent]["children"];
    if (!children.is_array()) children = json::array();
    children.push_back(doc_["nodes"].size() - 1);
  }

  // Each vertex's bone influences (bone index in the mesh, weight), in bone
  // order, zero weights left out.
  VertexInfluences influences_of(const aiMesh& mesh, const std::string& place) const {
    VertexInfluences influences;
    std::vector<std::size_t> counts(mesh.mNumVertices + 1, 0);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& weight = bone.mWeights[w];
        if (weight.mVertexId >= mesh.mNumVertices)
          throw Error(file_, place, std::string("bone ") + bone.mName.C_Str() + " weights vertex " +
                                        std::to_string(weight.mVertexId) + ", past the mesh's " + std::to_string(mesh.mNumVertices));
        if (weight.mWeight != 0.0f) ++counts[weight.mVertexId + 1];
      }
    }
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) counts[v + 1] += counts[v];
    influences.start = counts;
    influences.entries.resize(counts.back());
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& weight = bone.mWeights[w];
        if (weight.mWeight != 0.0f) influences.entries[counts[weight.mVertexId]++] = {static_cast<int>(b), weight.mWeight};
      }
    }
    return influences;
  }

  // A mesh's blend shapes as Assimp 5.2 gives an FBX's: one aiAnimMesh per
  // shape, with the shape's positions (and normals, when it has them) in
  // full. A channel with in-between shapes gives several in a row under the
  // channel's name, without their full weights, so only its full shape (the
  // last) can be kept; the channels are then the targets, in order, which is
  // how the file's blend shape keys count them. Assimp also gives no
  // channel's own weight (DeformPercent) but where it has in-betweens (and
  // 1 elsewhere, whatever the file says), so other targets start at 0.
  struct BlendShapes {
    std::vector<const aiAnimMesh*> shapes;  // a target's shape
    std::vector<std::string> names;
    std::vector<float> weights;  // a target's default weight
  };

  BlendShapes blend_shapes_of(const aiMesh& mesh, const std::string& place) {
    BlendShapes out;
    unsigned dropped = 0;
    for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
      const aiAnimMesh& shape = *mesh.mAnimMeshes[a];
      if (!shape.mVertices || shape.mNumVertices != mesh.mNumVertices)
        throw Error(file_, place, "blend shape " + std::to_string(a) + " (" + shape.mName.C_Str() + ") has " +
                                      std::to_string(shape.mVertices ? shape.mNumVertices : 0) + " positions for the mesh's " +
                                      std::to_string(mesh.mNumVertices) + " vertices");
      const std::string name = shape.mName.C_Str();
      const auto named = [&](unsigned other) { return other < mesh.mNumAnimMeshes && name == mesh.mAnimMeshes[other]->mName.C_Str(); };
      if (named(a + 1)) {  // an in-between
        ++dropped;
        continue;
      }
      out.shapes.push_back(&shape);
      out.names.push_back(name.empty() ? "target" + std::to_string(out.names.size()) : name);
      out.weights.push_back(a > 0 && named(a - 1) ? shape.mWeight : 0.0f);
    }
    if (dropped)
      unkept_.add("in-between blend shapes (Assimp 5.2 gives no weights for them; each channel's full shape is kept)",
                  place + ": " + std::to_string(dropped));
    return out;
  }

  // A mesh of the scene on a new child of `node`: skinned when it has bones.
  // Assimp gives FBX meshes one vertex per face corner; corners equal in
  // every attribute and influence are joined here, exactly and in one pass
  // (Assimp's own JoinIdenticalVertices took 9 s on a 125k-vertex FBX).
  void add_mesh_instance(int node, unsigned mesh_index) {
    const aiMesh& mesh = *scene_.mMeshes[mesh_index];
    const std::string place = "mesh " + std::to_string(mesh_index) + " (" + mesh.mName.C_Str() + ")";
    // A skinned mesh's vertices are given where its node holds them at rest
    // (in the document's space), as glTF skinning ignores the mesh's node and
    // a rig's rest mesh must be its bind pose; the offset matrices follow.
    const aiMatrix4x4 to_rest = mesh.HasBones() ? global(node) : aiMatrix4x4();
    aiMatrix3x3 to_rest_normal = aiMatrix3x3(to_rest);
    to_rest_normal.Inverse().Transpose();
    const VertexInfluences corner_influences = influences_of(mesh, place);
    const BlendShapes blend = blend_shapes_of(mesh, place);
    const bool shape_normals = mesh.mNormals && std::all_of(blend.shapes.begin(), blend.shapes.end(),
                                                            [](const aiAnimMesh* shape) { return shape->mNormals != nullptr; });
    std::vector<float> positions, normals, uv;
    std::vector<std::vector<float>> position_deltas(blend.shapes.size()), normal_deltas(shape_normals ? blend.shapes.size() : 0);
    VertexInfluences influences;
    std::vector<std::uint32_t> vertex_of(mesh.mNumVertices);
    CornerKeys joined(mesh.mNumVertices);
    std::vector<float> deltas;
    std::vector<char>& key = joined.key();
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = to_rest * mesh.mVertices[v];
      aiVector3D n(0, 0, 0);
      if (mesh.mNormals) {
        n = to_rest_normal * mesh.mNormals[v];
        n.NormalizeSafe();
      }
      const aiVector3D t = mesh.mTextureCoords[0] ? mesh.mTextureCoords[0][v] : aiVector3D(0, 0, 0);
      const float attributes[8] = {p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y};
      key.clear();
      append_bytes(key, attributes, sizeof attributes);
      for (std::size_t k = 0; k < corner_influences.count(v); ++k) {
        const auto& [bone, weight] = corner_influences.at(v, k);
        append_bytes(key, &bone, sizeof bone);
        append_bytes(key, &weight, sizeof weight);
      }
      // Corners that a blend shape moves apart stay apart.
      deltas.clear();
      for (std::size_t s = 0; s < blend.shapes.size(); ++s) {
        const aiVector3D d = to_rest * blend.shapes[s]->mVertices[v] - p;
        deltas.insert(deltas.end(), {d.x, d.y, d.z});
        if (shape_normals) {
          aiVector3D shape_normal = to_rest_normal * blend.shapes[s]->mNormals[v];
          shape_normal.NormalizeSafe();
          const aiVector3D dn = shape_normal - n;
          deltas.insert(deltas.end(), {dn.x, dn.y, dn.z});
        }
      }
      append_bytes(key, deltas.data(), deltas.size() * sizeof(float));
      bool added = false;
      vertex_of[v] = joined.find_or_add(added);
      if (!added) continue;
      const std::size_t stride = shape_normals ? 6 : 3;
      for (std::size_t s = 0; s < blend.shapes.size(); ++s) {
        position_deltas[s].insert(position_deltas[s].end(), deltas.begin() + s * stride, deltas.begin() + s * stride + 3);
        if (shape_normals)
          normal_deltas[s].insert(normal_deltas[s].end(), deltas.begin() + s * stride + 3, deltas.begin() + s * stride + 6);
      }
      positions.insert(positions.end(), {p.x, p.y, p.z});
      if (mesh.mNormals) normals.insert(normals.end(), {n.x, n.y, n.z});
      if (mesh.mTextureCoords[0]) uv.insert(uv.end(), {t.x, t.y});
      influences.append(corner_influences, v);
    }
    std::vector<std::uint32_t> indices;
    unsigned other_faces = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++other_faces;
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) throw Error(file_, place, "a face names a vertex past the mesh's");
        indices.push_back(vertex_of[face.mIndices[k]]);
      }
    }
    if (other_faces) unkept_.add("points and lines", place + ": " + std::to_string(other_faces));
    if (indices.empty()) {
      unkept_.add("meshes without triangles", place);
      return;
    }
    if (mesh.mColors[0]) unkept_.add("vertex colours", place);
    if (mesh.mTextureCoords[1]) unkept_.add("UV sets past the first", place);

    json attributes = {{"POSITION", add_accessor(positions, 5126, "VEC3", 3, 34962)}};
    if (!normals.empty()) attributes["NORMAL"] = add_accessor(normals, 5126, "VEC3", 3, 34962);
    if (!uv.empty()) attributes["TEXCOORD_0"] = add_accessor(uv, 5126, "VEC2", 2, 34962);
    json out_node = {{"name", std::string(mesh.mName.C_Str()).empty() ? "mesh" + std::to_string(mesh_index) : mesh.mName.C_Str()}};
    if (mesh.HasBones()) out_node["skin"] = add_skin(mesh, place, influences, attributes, to_rest);
    json primitive = {{"attributes", attributes}, {"indices", add_accessor(indices, 5125, "SCALAR", 1, 34963)}, {"mode", 4}};
    if (mesh.mMaterialIndex < material_of_.size() && material_of_[mesh.mMaterialIndex] >= 0)
      primitive["material"] = material_of_[mesh.mMaterialIndex];
    json out_mesh = {{"name", mesh.mName.C_Str()}};
    if (!blend.shapes.empty()) {
      primitive["targets"] = json::array();
      for (std::size_t s = 0; s < blend.shapes.size(); ++s) {
        json target = {{"POSITION", add_accessor(position_deltas[s], 5126, "VEC3", 3, 34962)}};
        if (shape_normals) target["NORMAL"] = add_accessor(normal_deltas[s], 5126, "VEC3", 3, 34962);
        primitive["targets"].push_back(target);
      }
      out_mesh["weights"] = blend.weights;
      out_mesh["extras"] = {{"targetNames", blend.names}};
    }
    out_mesh["primitives"] = json::array({primitive});
    if (!doc_.contains("meshes")) doc_["meshes"] = json::array();
    doc_["meshes"].push_back(out_mesh);
    out_node["mesh"] = doc_["meshes"].size() - 1;
    child_node(node, out_node);
    if (!blend.shapes.empty())
      shaped_meshes_[nodes_[node]->mName.C_Str()].push_back({static_cast<int>(doc_["nodes"].size()) - 1, blend.weights});
  }

  // A skin with one joint per bone, and the JOINTS_n / WEIGHTS_n sets.
  int add_skin(const aiMesh& mesh, const std::string& place, const VertexInfluences& influences,
               json& attributes, const aiMatrix4x4& to_rest) {
    aiMatrix4x4 from_rest = to_rest;
    from_rest.Inverse();
    json joints = json::array();
    std::vector<float> ibm;
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      const auto node = node_by_name_.find(bone.mName.C_Str());
      if (node == node_by_name_.end())
        throw Error(file_, place, std::string("bone ") + bone.mName.C_Str() + " names no node of the scene");
      joints.push_back(node->second);
      const json m = matrix_json(bone.mOffsetMatrix * from_rest);
      for (const json& x : m) ibm.push_back(x.get<float>());
    }
    const std::size_t vertices = influences.vertices();
    std::size_t sets = 1;
    for (std::size_t v = 0; v < vertices; ++v) sets = std::max(sets, (influences.count(v) + 3) / 4);
    for (std::size_t s = 0; s < sets; ++s) {
      std::vector<std::uint16_t> joint_set;
      std::vector<float> weight_set;
      joint_set.reserve(4 * vertices);
      weight_set.reserve(4 * vertices);
      for (std::size_t v = 0; v < vertices; ++v)
        for (std::size_t k = 4 * s; k < 4 * s + 4; ++k) {
          const bool given = k < influences.count(v);
          joint_set.push_back(given ? static_cast<std::uint16_t>(influences.at(v, k).first) : 0);
          weight_set.push_back(given ? influences.at(v, k).second : 0.0f);
        }
      attributes["JOINTS_" + std::to_string(s)] = add_accessor(joint_set, 5123, "VEC4", 4, 34962);
      attributes["WEIGHTS_" + std::to_string(s)] = add_accessor(weight_set, 5126, "VEC4", 4, 34962);
    }
    if (!doc_.contains("skins")) doc_["skins"] = json::array();
    doc_["skins"].push_back({{"joints", joints}, {"inverseBindMatrices", add_accessor(ibm, 5126, "MAT4", 16)}});
    return static_cast<int>(doc_["skins"].size()) - 1;
  }

  // A skeleton without a mesh (BVH): each joint's bones to its children drawn
  // as octahedra in the rest pose, each weighted to its joint.
  void drawn_skeleton() {
    std::vector<float> positions;
    std::vector<std::uint16_t> joint_set;
    std::vector<float> weight_set, ibm;
    std::vector<std::uint32_t> indices;
    json joints = json::array();
    std::map<int, int> joint_of_node;
    for (std::size_t n = 2; n < nodes_.size(); ++n) {  // neither the units node nor the scene's root is a joint
      joint_of_node[static_cast<int>(n)] = static_cast<int>(joints.size());
      joints.push_back(n);
      const Eigen::Matrix4d inverse = eigen(global(static_cast<int>(n))).inverse();
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(inverse(r, c)));
    }
    if (joints.empty()) throw Error(file_, "", "the file holds neither a mesh nor a skeleton" + skipped_text());
    for (std::size_t n = 2; n < nodes_.size(); ++n) {
      const aiNode& node = *nodes_[n];
      const Eigen::Vector3d head = eigen(global(static_cast<int>(n))).block<3, 1>(0, 3);
      for (unsigned c = 0; c < node.mNumChildren; ++c) {
        const int child = std::find(nodes_.begin(), nodes_.end(), node.mChildren[c]) - nodes_.begin();
        const Eigen::Vector3d tail = eigen(global(child)).block<3, 1>(0, 3);
        const double length = (tail - head).norm();
        if (!(length > 0.0)) continue;
        const Eigen::Vector3d axis = (tail - head) / length;
        const Eigen::Vector3d side = axis.unitOrthogonal() * 0.1 * length, up = axis.cross(side);
        const Eigen::Vector3d ring = head + 0.2 * length * axis;
        const std::uint32_t first = static_cast<std::uint32_t>(positions.size() / 3);
        for (const Eigen::Vector3d& p : {head, tail, Eigen::Vector3d(ring + side), Eigen::Vector3d(ring + up),
                                         Eigen::Vector3d(ring - side), Eigen::Vector3d(ring - up)}) {
          positions.insert(positions.end(), {float(p.x()), float(p.y()), float(p.z())});
          joint_set.insert(joint_set.end(), {static_cast<std::uint16_t>(joint_of_node[static_cast<int>(n)]), 0, 0, 0});
          weight_set.insert(weight_set.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        }
        for (int k = 0; k < 4; ++k) {
          const std::uint32_t a = first + 2 + k, b = first + 2 + (k + 1) % 4;
          indices.insert(indices.end(), {first, b, a, first + 1, a, b});
        }
      }
    }
    if (indices.empty())
      throw Error(file_, "", "no mesh, and the skeleton's joints all lie at one point: there is nothing to draw" + skipped_text());
    json attributes = {{"POSITION", add_accessor(positions, 5126, "VEC3", 3, 34962)},
                       {"JOINTS_0", add_accessor(joint_set, 5123, "VEC4", 4, 34962)},
                       {"WEIGHTS_0", add_accessor(weight_set, 5126, "VEC4", 4, 34962)}};
    doc_["skins"] = json::array({{{"joints", joints}, {"inverseBindMatrices", add_accessor(ibm, 5126, "MAT4", 16)}}});
    doc_["meshes"] = json::array({{{"name", "bones"},
                                   {"primitives", json::array({{{"attributes", attributes},
                                                                {"indices", add_accessor(indices, 5125, "SCALAR", 1, 34963)},
                                                                {"mode", 4}}})}}});
    child_node(0, {{"name", "bones"}, {"mesh", 0}, {"skin", 0}});
    read_notes_.push_back("no mesh: each bone is drawn as an octahedron from its joint to its child, weighted to it");
  }

  void materials() {
    doc_["materials"] = json::array();
    material_of_.assign(scene_.mNumMaterials, -1);
    for (unsigned m = 0; m < scene_.mNumMaterials; ++m) {
      const aiMaterial& material = *scene_.mMaterials[m];
      aiColor4D colour(1, 1, 1, 1);
      // The diffuse colour, which every format writes; a PBR base colour where that is all there is.
      if (material.Get(AI_MATKEY_COLOR_DIFFUSE, colour) != AI_SUCCESS) material.Get(AI_MATKEY_BASE_COLOR, colour);
      json pbr = {{"baseColorFactor", {std::clamp(colour.r, 0.0f, 1.0f), std::clamp(colour.g, 0.0f, 1.0f),
                                       std::clamp(colour.b, 0.0f, 1.0f), std::clamp(colour.a, 0.0f, 1.0f)}},
                  {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
      aiString texture;
      if (material.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS ||
          material.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
        const int image = add_image(texture.C_Str(), "material " + std::to_string(m));
        if (image >= 0) {
          if (!doc_.contains("textures")) doc_["textures"] = json::array();
          doc_["textures"].push_back({{"source", image}});
          pbr["baseColorTexture"] = {{"index", doc_["textures"].size() - 1}};
        }
      }
      json out = {{"pbrMetallicRoughness", pbr}};
      if (material.GetName().length) out["name"] = material.GetName().C_Str();
      doc_["materials"].push_back(out);
      material_of_[m] = static_cast<int>(doc_["materials"].size()) - 1;
    }
  }

  // An image for a texture path: embedded in the file, or a file beside it
  // (where the path leads inside the folder, else by its name alone).
  int add_image(const std::string& path, const std::string& place) {
    json image;
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(path.c_str())) {
      if (embedded->mHeight == 0) {
        image["bufferView"] = add_view(embedded->pcData, embedded->mWidth, 0);
        const std::string hint = embedded->achFormatHint;
        image["mimeType"] = hint == "jpg" || hint == "jpeg" ? "image/jpeg" : "image/png";
      } else {
        std::vector<std::uint8_t> rgba;
        for (unsigned t = 0; t < embedded->mWidth * embedded->mHeight; ++t)
          rgba.insert(rgba.end(), {embedded->pcData[t].r, embedded->pcData[t].g, embedded->pcData[t].b, embedded->pcData[t].a});
        const std::string png = encode_png(static_cast<int>(embedded->mWidth), static_cast<int>(embedded->mHeight), rgba);
        image["bufferView"] = add_view(png.data(), png.size(), 0);
        image["mimeType"] = "image/png";
      }
    } else {
      std::string relative = path;
      std::replace(relative.begin(), relative.end(), '\\', '/');
      std::string found;
      for (const std::string& candidate : {relative, fs::path(relative).filename().string()}) {
        try {
          if (fs::is_regular_file(resolve_relative(file_, candidate))) {
            found = candidate;
            break;
          }
        } catch (const Error&) {
        }
      }
      if (found.empty()) {
        unkept_.add("textures not found beside the file", place + ": " + path);
        return -1;
      }
      image["uri"] = uri_encoded(found);
    }
    if (!doc_.contains("images")) doc_["images"] = json::array();
    doc_["images"].push_back(image);
    return static_cast<int>(doc_["images"].size()) - 1;
  }

  void animations() {
    doc_["animations"] = json::array();
    for (unsigned a = 0; a < scene_.mNumAnimations; ++a) {
      const aiAnimation& animation = *scene_.mAnimations[a];
      const double ticks = animation.mTicksPerSecond > 0 ? animation.mTicksPerSecond : 25.0;
      json channels = json::array(), samplers = json::array();
      const std::string place = "animation " + std::to_string(a) + " (" + animation.mName.C_Str() + ")";
      for (unsigned c = 0; c < animation.mNumChannels; ++c) {
        const aiNodeAnim& channel = *animation.mChannels[c];
        const auto node = node_by_name_.find(channel.mNodeName.C_Str());
        if (node == node_by_name_.end()) {
          unkept_.add("channels of nodes the scene does not have", place + ": " + channel.mNodeName.C_Str());
          continue;
        }
        auto add = [&](const char* path, unsigned count, auto time_of, auto values_of, int width) {
          std::vector<float> times, values;
          for (unsigned k = 0; k < count; ++k) {
            const double t = time_of(k) / ticks;
            if (!times.empty() && !(t > times.back())) continue;  // glTF wants times strictly increasing
            times.push_back(static_cast<float>(t));
            const std::vector<float> v = values_of(k);
            values.insert(values.end(), v.begin(), v.end());
          }
          if (times.empty()) return;
          samplers.push_back({{"input", add_accessor(times, 5126, "SCALAR", 1)},
                              {"output", add_accessor(values, 5126, width == 4 ? "VEC4" : "VEC3", width)},
                              {"interpolation", "LINEAR"}});
          doc_["accessors"][samplers.back()["input"].get<int>()]["min"] = {times.front()};
          doc_["accessors"][samplers.back()["input"].get<int>()]["max"] = {times.back()};
          channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node->second}, {"path", path}}}});
        };
        add("translation", channel.mNumPositionKeys, [&](unsigned k) { return channel.mPositionKeys[k].mTime; },
            [&](unsigned k) {
              const aiVector3D& v = channel.mPositionKeys[k].mValue;
              return std::vector<float>{v.x, v.y, v.z};
            }, 3);
        add("rotation", channel.mNumRotationKeys, [&](unsigned k) { return channel.mRotationKeys[k].mTime; },
            [&](unsigned k) {
              aiQuaternion q = channel.mRotationKeys[k].mValue;
              q.Normalize();
              return std::vector<float>{q.x, q.y, q.z, q.w};
            }, 4);
        add("scale", channel.mNumScalingKeys, [&](unsigned k) { return channel.mScalingKeys[k].mTime; },
            [&](unsigned k) {
              const aiVector3D& v = channel.mScalingKeys[k].mValue;
              return std::vector<float>{v.x, v.y, v.z};
            }, 3);
      }
      for (unsigned c = 0; c < animation.mNumMorphMeshChannels; ++c)
        blend_shape_channel(*animation.mMorphMeshChannels[c], ticks, animation.mDuration < 0, place, channels, samplers);
      if (animation.mNumMeshChannels) unkept_.add("mesh (vertex cache) animation", place);
      if (channels.empty()) continue;
      doc_["animations"].push_back({{"name", animation.mName.C_Str()}, {"channels", channels}, {"samplers", samplers}});
    }
  }

  // An FBX blend shape animation as a "weights" channel on each mesh it
  // drives. Assimp 5.2 names it "<node>*<geometry of the node>" and keys the
  // channels that have a key at each time with their weights; a target is
  // linear between its own keys (as the node channels are) and held beyond
  // them, and one no key names keeps its default weight. Its times are
  // offset by the stack's start, which is Assimp's sentinel 1e10 when the
  // stack moves no node (its duration then comes out negative).
  void blend_shape_channel(const aiMeshMorphAnim& channel, double ticks, bool sentinel_start, const std::string& place,
                           json& channels, json& samplers) {
    const std::string name = channel.mName.C_Str();
    const std::size_t star = name.rfind('*');
    const auto meshes = shaped_meshes_.find(name.substr(0, star));
    if (star == std::string::npos || meshes == shaped_meshes_.end() || name.substr(star + 1) != "0") {
      unkept_.add("blend shape animation of meshes without blend shapes", place + ": " + name);
      return;
    }
    const double offset = sentinel_start ? 1e10 : 0.0;
    std::vector<float> times;
    std::map<unsigned, std::vector<std::pair<double, double>>> keys;  // target -> (time, weight)
    for (unsigned k = 0; k < channel.mNumKeys; ++k) {
      const aiMeshMorphKey& key = channel.mKeys[k];
      const double t = (key.mTime + offset) / ticks;
      if (!std::isfinite(t) || (!times.empty() && !(t > times.back()))) continue;  // glTF wants times strictly increasing
      times.push_back(static_cast<float>(t));
      for (unsigned j = 0; j < key.mNumValuesAndWeights; ++j) keys[key.mValues[j]].push_back({t, key.mWeights[j]});
    }
    if (times.empty()) return;
    for (const ShapedMesh& mesh : meshes->second) {
      const unsigned targets = static_cast<unsigned>(mesh.weights.size());
      if (!keys.empty() && keys.rbegin()->first >= targets)
        unkept_.add("blend shape keys of channels the mesh does not have", place + ": " + name);
      std::vector<float> values;
      for (const float t : times)
        for (unsigned target = 0; target < targets; ++target) {
          const auto own = keys.find(target);
          values.push_back(own == keys.end() ? mesh.weights[target] : static_cast<float>(linear_at(own->second, t)));
        }
      samplers.push_back({{"input", add_accessor(times, 5126, "SCALAR", 1)},
                          {"output", add_accessor(values, 5126, "SCALAR", 1)},
                          {"interpolation", "LINEAR"}});
      doc_["accessors"][samplers.back()["input"].get<int>()]["min"] = {times.front()};
      doc_["accessors"][samplers.back()["input"].get<int>()]["max"] = {times.back()};
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", mesh.node}, {"path", "weights"}}}});
    }
  }

  // Piecewise linear through (time, value) keys in increasing time, held before and after them.
  static double linear_at(const std::vector<std::pair<double, double>>& keys, double t) {
    if (t <= keys.front().first) return keys.front().second;
    if (t >= keys.back().first) return keys.back().second;
    const auto after = std::upper_bound(keys.begin(), keys.end(), t, [](double x, const auto& key) { return x < key.first; });
    const auto before = after - 1;
    const double u = (t - before->first) / (after->first - before->first);
    return before->second + u * (after->second - before->second);
  }

  // A glTF node holding a mesh with blend shapes, and the targets' default weights.
  struct ShapedMesh {
    int node = -1;
    std::vector<float> weights;
  };

  // What Assimp skipped, for an error about a mesh that is not there.
  std::string skipped_text() const {
    std::string text;
    for (const std::string& message : skipped_) text += (text.empty() ? " (Assimp skipped: " : "; ") + message;
    return text.empty() ? text : text + ")";
  }

  const std::string& file_;
  const aiScene& scene_;
  std::vector<std::string> skipped_;
  std::map<std::string, std::vector<ShapedMesh>> shaped_meshes_;  // by the Assimp node that holds the meshes
  json doc_;
  std::string bin_;
  std::vector<const aiNode*> nodes_;  // by glTF node; the first is the units node
  aiMatrix4x4 units_;
  std::map<std::string, int> node_by_name_;
  std::vector<int> material_of_;
  UnkeptParts unkept_;
  std::vector<std::string> read_notes_;
};

// The file's units and axes, as its metadata states them; `metres` is set
// to metres per unit when the file states its unit (FBX's UnitScaleFactor,
// in centimetres), else left at 1.
std::vector<std::string> unit_notes(const aiScene& scene, double& metres) {
  std::vector<std::string> notes;
  if (!scene.mMetaData) return notes;
  float scale_float = 0.0f;
  double scale = 0.0;
  const bool has_scale = scene.mMetaData->Get("UnitScaleFactor", scale) ||
                         (scene.mMetaData->Get("UnitScaleFactor", scale_float) && ((scale = scale_float), true));
  if (has_scale && scale > 0.0 && std::isfinite(scale)) {
    metres = scale / 100.0;
    char text[96];
    std::snprintf(text, sizeof text, "unit: 1 unit = %g cm (UnitScaleFactor), scaled by %g to metres", scale, metres);
    notes.push_back(text);
  }
  int up = -1, sign = 1;
  if (scene.mMetaData->Get("UpAxis", up) && up >= 0 && up <= 2) {
    scene.mMetaData->Get("UpAxisSign", sign);
    notes.push_back(std::string("up axis: ") + (sign < 0 ? "-" : "+") + "XYZ"[up] + ", kept as the file has it");
  }
  return notes;
}

// What the child hands back: a GLB and the notes.
struct Imported {
  std::string glb;
  std::vector<std::string> read_notes, unkept;
};

Imported import_here(const std::string& path) {
  std::vector<std::string> skipped;
  struct Logging {  // the stream writes into `skipped`, so it goes before it does
    explicit Logging(std::vector<std::string>& into) {
      Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
      Assimp::DefaultLogger::get()->attachStream(new SkippedParts(into), Assimp::Logger::Warn | Assimp::Logger::Err);
    }
    ~Logging() { Assimp::DefaultLogger::kill(); }
  } logging(skipped);
  Assimp::Importer importer;
  importer.SetIOHandler(new FolderIOSystem(path));
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, 0);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_FlipUVs | aiProcess_ValidateDataStructure);
  if (!scene) throw Error(path, "", std::string("Assimp cannot read it: ") + importer.GetErrorString());
  if (!scene->mRootNode) throw Error(path, "", "Assimp read no scene from it");
  double metres = 1.0;
  const std::vector<std::string> units = unit_notes(*scene, metres);
  SceneToGltf converter(path, *scene, metres);
  converter.skipped(skipped);
  Imported out;
  out.glb = converter.run();
  out.read_notes = {"imported by Assimp " + std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) +
                    "." + std::to_string(aiGetVersionPatch())};
  for (const std::string& note : units) out.read_notes.push_back(note);
  for (const std::string& note : converter.read_notes()) out.read_notes.push_back(note);
  out.unkept = converter.unkept();
  return out;
}

// The child's message: 'G' and the JSON of notes, a newline, the GLB; or 'E',
// place, newline, problem.
std::string message_of(const Imported& imported) {
  return "G" + json({{"read", imported.read_notes}, {"unkept", imported.unkept}}).dump() + "\n" + imported.glb;
}

}  // namespace

}  // namespace kinema

extern "C" std::string kinema_assimp_import(const std::string& path) {
  try {
    return kinema::message_of(kinema::import_here(path));
  } catch (const kinema::Error& e) {
    return "E" + e.place() + "\n" + e.problem();
  } catch (const std::exception& e) {
    return std::string("E\nAssimp failed reading it: ") + e.what();
  }
}
