#include "kinema/offline/load_gltf.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <tiny_gltf.h>
#include <unordered_map>
#include <utility>

#include "kinema/offline/decode_image.h"
#include "kinema/offline/gltf_accessor.h"
#include "kinema/offline/gltf_document.h"
#include "kinema/offline/gltf_rig_nodes.h"
#include "kinema/offline/gltf_unkept.h"
#include "kinema/runtime/bounding_box_diagonal.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "kinema/runtime/transform_animation.h"

namespace kinema {

namespace {

using Numbers = AccessorNumbers;

// KHR_mesh_quantization: positions, normals, texture coordinates and morph
// deltas may be stored as integers, positions and texture coordinates even
// unnormalized (the node's transform or the texture transform scales them).
bool uses_quantization(const tinygltf::Model& gltf) {
  return std::find(gltf.extensionsUsed.begin(), gltf.extensionsUsed.end(), "KHR_mesh_quantization") !=
         gltf.extensionsUsed.end();
}

constexpr std::initializer_list<int> kQuantizedComponents = {
    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
    TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};

std::string at(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

// A quaternion that glTF requires to be unit, normalised; real files store it
// in single precision, so only a length far from 1 is an error.
Eigen::Quaterniond unit_quaternion(const std::string& file, const std::string& place, const double* xyzw) {
  const Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
  if (!(std::abs(q.norm() - 1.0) <= 1e-2))
    throw Error(file, place, "rotation quaternion has length " + std::to_string(q.norm()) + ", not 1");
  return q.normalized();
}

// The node tree, with each node's rest transform, as playback needs it.
struct Hierarchy {
  std::vector<int> parent;    // #nodes, -1 for a root
  std::vector<int> preorder;  // #nodes, position in a depth-first walk (children in file order)
  std::vector<NodeTRS> rest;
  std::vector<Eigen::Affine3d> matrix;
  std::vector<char> has_matrix;
};

void read_node_transform(const std::string& file, const tinygltf::Node& node, const std::string& place,
                         Hierarchy& h, std::size_t i) {
  auto check = [&](const std::vector<double>& v, std::size_t size, const char* name) {
    if (!v.empty() && v.size() != size)
      throw Error(file, place + "." + name, std::to_string(v.size()) + " numbers, expected " + std::to_string(size));
    for (const double x : v)
      if (!std::isfinite(x)) throw Error(file, place + "." + name, "is not finite");
    return !v.empty();
  };
  if (check(node.matrix, 16, "matrix")) {
    const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix4d>(node.matrix.data());  // column-major, as glTF
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
      throw Error(file, place + ".matrix", "is not affine (last row is not 0 0 0 1)");
    h.matrix[i].matrix() = m;
    h.matrix[i].makeAffine();
    h.has_matrix[i] = 1;
  }
  if (check(node.translation, 3, "translation"))
    h.rest[i].translation = Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
  if (check(node.rotation, 4, "rotation")) h.rest[i].rotation = unit_quaternion(file, place + ".rotation", node.rotation.data());
  if (check(node.scale, 3, "scale")) h.rest[i].scale = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
}

Hierarchy read_hierarchy(const std::string& file, const tinygltf::Model& gltf) {
  const std::size_t n = gltf.nodes.size();
  Hierarchy h;
  h.parent.assign(n, -1);
  h.preorder.assign(n, -1);
  h.rest.assign(n, NodeTRS());
  h.matrix.assign(n, Eigen::Affine3d::Identity());
  h.has_matrix.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const tinygltf::Node& node = gltf.nodes[i];
    const std::string place = at("nodes", i);
    for (const int child : node.children) {
      if (child < 0 || child >= static_cast<int>(n))
        throw Error(file, place, "child " + std::to_string(child) + " does not exist");
      if (h.parent[child] >= 0 || child == static_cast<int>(i))
        throw Error(file, at("nodes", child), "has more than one parent (glTF nodes form a tree)");
      h.parent[child] = static_cast<int>(i);
    }
    if (node.mesh < -1 || node.mesh >= static_cast<int>(gltf.meshes.size()))
      throw Error(file, place, "mesh " + std::to_string(node.mesh) + " does not exist");
    if (node.skin < -1 || node.skin >= static_cast<int>(gltf.skins.size()))
      throw Error(file, place, "skin " + std::to_string(node.skin) + " does not exist");
    read_node_transform(file, node, place, h, i);
  }
  // Depth-first from the roots, without recursion (files may nest deeply).
  // With one parent per node, a node the walk never reaches is on a cycle.
  int next = 0;
  std::vector<int> stack;
  for (std::size_t root = 0; root < n; ++root) {
    if (h.parent[root] >= 0) continue;
    stack.push_back(static_cast<int>(root));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      h.preorder[i] = next++;
      const std::vector<int>& children = gltf.nodes[i].children;
      for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back(*c);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (h.preorder[i] < 0) throw Error(file, at("nodes", i), "is its own ancestor (parent cycle)");
  return h;
}

// The bones of all skins, then of the rigid parts. One bone per (skin, joint):
// two skins that share a joint node each get their own bone, because each has
// its own inverse bind matrix (and so its own rest pose).
struct Bones {
  std::vector<int> skin_base;  // #skins, index of each skin's first bone
  std::vector<int> node;       // #bones
  std::vector<int> skin;       // #bones, -1 for a rigid part's bone
  std::vector<char> rigid;     // #bones, 1 for a rigid part's bone (mark_rigid_parts)
  std::vector<int> node_bone;  // #nodes, the first bone on each node, or -1
  std::vector<Eigen::Affine3d> inverse_bind, bind;
  Skeleton skeleton;           // names and parents; rest frames come later
};

Bones read_bones(const std::string& file, const tinygltf::Model& gltf, const Hierarchy& h) {
  Bones bones;
  std::size_t total = 0;
  for (const tinygltf::Skin& skin : gltf.skins) total += skin.joints.size();
  // Compact influences index bones with 16 bits, and #bones itself is the rest slot.
  if (total >= 65535) throw Error(file, "skins", std::to_string(total) + " joints in all, more than Kinema's 65534");
  for (std::size_t s = 0; s < gltf.skins.size(); ++s) {
    const tinygltf::Skin& skin = gltf.skins[s];
    const std::string place = at("skins", s);
    const int base = static_cast<int>(bones.node.size());
    bones.skin_base.push_back(base);
    if (skin.joints.empty()) throw Error(file, place, "has no joints");
    std::unordered_map<int, int> joint_of_node;
    for (std::size_t k = 0; k < skin.joints.size(); ++k) {
      const int node = skin.joints[k];
      if (node < 0 || node >= static_cast<int>(gltf.nodes.size()))
        throw Error(file, at(place + ".joints", k), "node " + std::to_string(node) + " does not exist");
      if (!joint_of_node.emplace(node, static_cast<int>(k)).second)
        throw Error(file, at(place + ".joints", k), "node " + std::to_string(node) + " is listed twice");
    }
    AccessorValues ibm;
    if (skin.inverseBindMatrices >= 0) {
      ibm = read_accessor(file, gltf, skin.inverseBindMatrices, place + ".inverseBindMatrices",
                          {TINYGLTF_TYPE_MAT4}, {TINYGLTF_COMPONENT_TYPE_FLOAT}, Numbers::Reals);
      if (ibm.count < skin.joints.size())
        throw Error(file, place + ".inverseBindMatrices",
                    std::to_string(ibm.count) + " matrices for " + std::to_string(skin.joints.size()) + " joints");
    }
    for (std::size_t k = 0; k < skin.joints.size(); ++k) {
      const int node = skin.joints[k];
      Eigen::Affine3d inverse_bind = Eigen::Affine3d::Identity();
      if (ibm.count) {
        const std::string where = at(place + ".inverseBindMatrices", k);
        const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix4d>(ibm[k]);
        if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
          throw Error(file, where, "is not affine (last row is not 0 0 0 1)");
        if (!(std::abs(m.topLeftCorner<3, 3>().determinant()) > 0.0)) throw Error(file, where, "is singular");
        inverse_bind.matrix() = m;
        inverse_bind.makeAffine();
      }
      Bone bone;
      const std::string& name = gltf.nodes[node].name;
      bone.name = name.empty() ? "node" + std::to_string(node) : name;
      int p = h.parent[node];
      while (p >= 0 && !joint_of_node.count(p)) p = h.parent[p];
      bone.parent = p >= 0 ? base + joint_of_node[p] : -1;
      bones.skeleton.push_back(bone);
      bones.node.push_back(node);
      bones.skin.push_back(static_cast<int>(s));
      bones.inverse_bind.push_back(inverse_bind);
      bones.bind.push_back(inverse_bind.inverse());
    }
  }
  return bones;
}

// Nodes in depth-first order, so every parent comes before its children.
std::vector<int> nodes_parents_first(const Hierarchy& h) {
  std::vector<int> order(h.preorder.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[h.preorder[i]] = static_cast<int>(i);
  return order;
}

// Every node's global transform in the file's rest (not animated) state.
std::vector<Eigen::Affine3d> rest_globals(const Hierarchy& h, const std::vector<int>& order) {
  std::vector<Eigen::Affine3d> G(order.size());
  for (const int i : order) {
    Eigen::Affine3d local = h.matrix[i];
    if (!h.has_matrix[i]) {
      local.linear() = h.rest[i].rotation.toRotationMatrix() * h.rest[i].scale.asDiagonal();
      local.translation() = h.rest[i].translation;
    }
    G[i] = h.parent[i] < 0 ? local : G[h.parent[i]] * local;
  }
  return G;
}

// A bone for each mesh node without a skin (a rigid part) that is not a joint
// already, in depth-first order. Its parent is the bone of its nearest ancestor
// node that has one. Its bind pose keeps the node's rest placement relative to
// that ancestor, put on the ancestor bone's bind pose: so a prop on a hand sits
// in the character's bind pose as it sits in the node tree. A mesh node that is
// a joint follows that joint's (first) bone.
void add_rigid_bones(const std::string& file, const tinygltf::Model& gltf, const Hierarchy& h, Bones& bones) {
  const std::size_t n = gltf.nodes.size();
  bones.node_bone.assign(n, -1);
  for (std::size_t b = 0; b < bones.node.size(); ++b)
    if (bones.node_bone[bones.node[b]] < 0) bones.node_bone[bones.node[b]] = static_cast<int>(b);
  const std::vector<int> order = nodes_parents_first(h);
  const std::vector<Eigen::Affine3d> G = rest_globals(h, order);
  for (const int i : order) {
    const tinygltf::Node& node = gltf.nodes[i];
    if (node.mesh < 0 || node.skin >= 0 || bones.node_bone[i] >= 0) continue;
    if (bones.node.size() >= 65534)
      throw Error(file, at("nodes", i), "joints and rigid parts add up to more than Kinema's 65534 bones");
    int p = h.parent[i];
    while (p >= 0 && bones.node_bone[p] < 0) p = h.parent[p];
    Bone bone;
    bone.name = node.name.empty() ? "node" + std::to_string(i) : node.name;
    bone.parent = p >= 0 ? bones.node_bone[p] : -1;
    Eigen::Affine3d bind = G[i];
    if (p >= 0) {
      if (!(std::abs(G[p].linear().determinant()) > 0.0))
        throw Error(file, at("nodes", p), "has a singular rest transform, so the rigid mesh of node " +
                                              std::to_string(i) + " below it has no bind pose");
      bind = bones.bind[bone.parent] * G[p].inverse() * G[i];
    }
    if (!bind.matrix().allFinite() || !(std::abs(bind.linear().determinant()) > 0.0))
      throw Error(file, at("nodes", i), "has a mesh but a singular or non-finite rest transform (a zero scale?)");
    bones.node_bone[i] = static_cast<int>(bones.node.size());
    bones.skeleton.push_back(bone);
    bones.node.push_back(i);
    bones.skin.push_back(-1);
    bones.inverse_bind.push_back(bind.inverse());
    bones.bind.push_back(bind);
  }
}

// The mesh, unwelded, with each vertex's (bone, weight) lists.
struct Mesh {
  std::vector<double> positions, normals;  // #V·3; normals 0 where the file has none
  std::vector<char> has_normal;            // #V
  std::vector<int> faces;                  // #F·3
  std::vector<std::vector<int>> vertex_bones;
  std::vector<std::vector<double>> vertex_weights;
  std::vector<RigidPart> parts;
  std::vector<double> uv;          // #V·2, 0 where the primitive has no TEXCOORD_0
  bool any_uv = false;
  std::vector<int> face_material;  // #F, -1 for none
  std::vector<MorphSet> morphs;    // one per mesh node whose mesh has targets
  std::vector<int> node_morphs;    // #nodes, index into morphs or -1
  std::size_t target_reads = 0;    // Σ targets × vertices of the primitives read so far
  std::size_t stored_deltas = 0;   // rows of deltas kept over all targets
};

// Triangles of a primitive's index list, per the glTF 2.0 specification,
// section 3.7.2.1 (strips alternate their winding; fans share the first vertex).
void triangulate(const std::string& file, const std::string& place, int mode, const std::vector<int>& index,
                 int base, std::vector<int>& faces) {
  const std::size_t n = index.size();
  auto add = [&](std::size_t a, std::size_t b, std::size_t c) {
    faces.push_back(base + index[a]), faces.push_back(base + index[b]), faces.push_back(base + index[c]);
  };
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (n % 3 != 0) throw Error(file, place, std::to_string(n) + " triangle vertices, not a multiple of 3");
    for (std::size_t i = 0; i < n; i += 3) add(i, i + 1, i + 2);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < n; ++i) add(i, i + 1 + i % 2, i + 2 - i % 2);
  } else {
    for (std::size_t i = 0; i + 2 < n; ++i) add(i + 1, i + 2, 0);
  }
}

bool attribute(const tinygltf::Primitive& primitive, const std::string& name, int& accessor) {
  const auto it = primitive.attributes.find(name);
  if (it == primitive.attributes.end()) return false;
  accessor = it->second;
  return true;
}

// How many JOINTS_n / WEIGHTS_n pairs a primitive has; any set outside the
// consecutive pairs from 0 is an error, so no influence is silently dropped.
std::size_t influence_sets(const std::string& file, const std::string& place, const tinygltf::Primitive& primitive) {
  std::size_t sets = 0;
  int unused;
  while (attribute(primitive, "JOINTS_" + std::to_string(sets), unused) &&
         attribute(primitive, "WEIGHTS_" + std::to_string(sets), unused))
    ++sets;
  for (const auto& [name, accessor] : primitive.attributes) {
    for (const std::string prefix : {"JOINTS_", "WEIGHTS_"}) {
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string number = name.substr(prefix.size());
      if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos ||
          number.size() > 9 || std::stoul(number) >= sets)
        throw Error(file, place + ".attributes." + name,
                    "has no matching " + std::string(prefix == "JOINTS_" ? "WEIGHTS_" : "JOINTS_") +
                        " set, or follows a missing set");
    }
  }
  if (sets == 0) throw Error(file, place, "is skinned but has no JOINTS_0 and WEIGHTS_0");
  return sets;
}

// A primitive's TEXCOORD_0 (for its base colour texture) and material.
void read_appearance(const std::string& file, const tinygltf::Model& gltf, const tinygltf::Primitive& primitive,
                     const std::string& place, std::size_t vertices, std::size_t faces, Mesh& mesh) {
  const int material = primitive.material;
  if (material < -1 || material >= static_cast<int>(gltf.materials.size()))
    throw Error(file, place + ".material", "material " + std::to_string(material) + " does not exist");
  mesh.face_material.insert(mesh.face_material.end(), faces, material);
  int accessor;
  if (attribute(primitive, "TEXCOORD_0", accessor)) {
    const AccessorValues uv =
        uses_quantization(gltf)
            ? read_accessor(file, gltf, accessor, place + ".attributes.TEXCOORD_0", {TINYGLTF_TYPE_VEC2},
                            kQuantizedComponents, Numbers::Quantized)
            : read_accessor(file, gltf, accessor, place + ".attributes.TEXCOORD_0", {TINYGLTF_TYPE_VEC2},
                            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                            Numbers::Reals);
    if (uv.count != vertices)
      throw Error(file, place + ".attributes.TEXCOORD_0", std::to_string(uv.count) + " elements for " +
                                                             std::to_string(vertices) + " vertices");
    mesh.uv.insert(mesh.uv.end(), uv.values.begin(), uv.values.end());
    mesh.any_uv = true;
  } else {
    if (material >= 0 && gltf.materials[material].pbrMetallicRoughness.baseColorTexture.index >= 0)
      throw Error(file, place, "its material has a base colour texture, but it has no TEXCOORD_0");
    mesh.uv.insert(mesh.uv.end(), 2 * vertices, 0.0);
  }
}

void read_primitive(const std::string& file, const tinygltf::Model& gltf, const tinygltf::Primitive& primitive,
                    const std::string& place, int skin, int skin_base, Mesh& mesh) {
  const int mode = primitive.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
    throw Error(file, place, "mode " + std::to_string(mode) +
                                 " (points or lines) is not supported; Kinema skins triangle meshes only");
  int accessor;
  if (!attribute(primitive, "POSITION", accessor)) throw Error(file, place, "has no POSITION attribute");
  const bool quantized = uses_quantization(gltf);
  const AccessorValues positions =
      quantized ? read_accessor(file, gltf, accessor, place + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3},
                                kQuantizedComponents, Numbers::Quantized)
                : read_accessor(file, gltf, accessor, place + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3},
                                {TINYGLTF_COMPONENT_TYPE_FLOAT}, Numbers::Reals);
  const std::size_t n = positions.count;
  const int base = static_cast<int>(mesh.has_normal.size());
  const std::size_t first_face = mesh.faces.size() / 3;

  std::vector<int> index;
  if (primitive.indices >= 0) {
    const AccessorValues indices =
        read_accessor(file, gltf, primitive.indices, place + ".indices", {TINYGLTF_TYPE_SCALAR},
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                      Numbers::Integers);
    index.reserve(indices.count);
    for (std::size_t k = 0; k < indices.count; ++k) {
      if (indices.values[k] >= static_cast<double>(n))
        throw Error(file, place + ".indices", "index " + std::to_string(k) + " is " +
                                                  std::to_string(static_cast<long long>(indices.values[k])) +
                                                  ", past the " + std::to_string(n) + " vertices");
      index.push_back(static_cast<int>(indices.values[k]));
    }
  } else {
    index.resize(n);
    for (std::size_t k = 0; k < n; ++k) index[k] = static_cast<int>(k);
  }
  triangulate(file, place, mode, index, base, mesh.faces);

  mesh.positions.insert(mesh.positions.end(), positions.values.begin(), positions.values.end());
  if (attribute(primitive, "NORMAL", accessor)) {
    const AccessorValues normals =
        quantized ? read_accessor(file, gltf, accessor, place + ".attributes.NORMAL", {TINYGLTF_TYPE_VEC3},
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT},
                                  Numbers::Reals)
                  : read_accessor(file, gltf, accessor, place + ".attributes.NORMAL", {TINYGLTF_TYPE_VEC3},
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT}, Numbers::Reals);
    if (normals.count != n)
      throw Error(file, place + ".attributes.NORMAL", std::to_string(normals.count) + " normals for " +
                                                          std::to_string(n) + " vertices");
    mesh.normals.insert(mesh.normals.end(), normals.values.begin(), normals.values.end());
    mesh.has_normal.insert(mesh.has_normal.end(), n, 1);
  } else {
    mesh.normals.insert(mesh.normals.end(), 3 * n, 0.0);
    mesh.has_normal.insert(mesh.has_normal.end(), n, 0);
  }
  read_appearance(file, gltf, primitive, place, n, mesh.faces.size() / 3 - first_face, mesh);

  if (skin < 0) return;  // a rigid part: its influences are its node's bone (place_rigid_part)
  const std::size_t sets = influence_sets(file, place, primitive);
  const std::size_t joints = gltf.skins[skin].joints.size();
  mesh.vertex_bones.resize(base + n);
  mesh.vertex_weights.resize(base + n);
  for (std::size_t set = 0; set < sets; ++set) {
    const std::string joints_name = place + ".attributes.JOINTS_" + std::to_string(set);
    const std::string weights_name = place + ".attributes.WEIGHTS_" + std::to_string(set);
    attribute(primitive, "JOINTS_" + std::to_string(set), accessor);
    const AccessorValues joint =
        read_accessor(file, gltf, accessor, joints_name, {TINYGLTF_TYPE_VEC4},
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}, Numbers::Integers);
    attribute(primitive, "WEIGHTS_" + std::to_string(set), accessor);
    const AccessorValues weight = read_accessor(
        file, gltf, accessor, weights_name, {TINYGLTF_TYPE_VEC4},
        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
        Numbers::Reals);
    if (joint.count != n) throw Error(file, joints_name, std::to_string(joint.count) + " elements for " + std::to_string(n) + " vertices");
    if (weight.count != n) throw Error(file, weights_name, std::to_string(weight.count) + " elements for " + std::to_string(n) + " vertices");
    for (std::size_t v = 0; v < n; ++v) {
      for (int c = 0; c < 4; ++c) {
        const double j = joint[v][c], w = weight[v][c];
        if (j >= static_cast<double>(joints))
          throw Error(file, joints_name, "vertex " + std::to_string(v) + " names joint " +
                                             std::to_string(static_cast<long long>(j)) + ", but skins[" +
                                             std::to_string(skin) + "] has " + std::to_string(joints) + " joints");
        if (w < 0.0) throw Error(file, weights_name, "vertex " + std::to_string(v) + " has a negative weight");
        mesh.vertex_bones[base + v].push_back(skin_base + static_cast<int>(j));
        mesh.vertex_weights[base + v].push_back(w);
      }
    }
  }
}

// A mesh's morph targets as one set for the node that instances it: names
// from mesh.extras.targetNames, default weights from node.weights, else
// mesh.weights, else 0. Targets get their vertices primitive by primitive
// (read_primitive_targets).
MorphSet begin_morph_set(const std::string& file, const tinygltf::Model& gltf, std::size_t node_index, int first_vertex) {
  const tinygltf::Node& node = gltf.nodes[node_index];
  const tinygltf::Mesh& m = gltf.meshes[node.mesh];
  const std::string place = at("meshes", node.mesh);
  const std::size_t targets = m.primitives.front().targets.size();
  for (std::size_t p = 0; p < m.primitives.size(); ++p)
    if (m.primitives[p].targets.size() != targets)
      throw Error(file, at(place + ".primitives", p), std::to_string(m.primitives[p].targets.size()) +
                                                         " morph targets, but primitive 0 has " + std::to_string(targets) +
                                                         " (glTF wants the same number in every primitive)");
  MorphSet set;
  set.name = !m.name.empty() ? m.name : !node.name.empty() ? node.name : "mesh" + std::to_string(node.mesh);
  set.node = static_cast<int>(node_index);
  set.first_vertex = first_vertex;
  set.targets.resize(targets);
  const tinygltf::Value* names = m.extras.IsObject() && m.extras.Has("targetNames") ? &m.extras.Get("targetNames") : nullptr;
  if (names && (!names->IsArray() || names->ArrayLen() != targets))
    throw Error(file, place + ".extras.targetNames", "must be a list of " + std::to_string(targets) + " names, one per target");
  for (std::size_t t = 0; t < targets; ++t) {
    if (names && !names->Get(static_cast<int>(t)).IsString())
      throw Error(file, at(place + ".extras.targetNames", t), "must be a string");
    set.targets[t].name = names ? names->Get(static_cast<int>(t)).Get<std::string>() : "target" + std::to_string(t);
    set.targets[t].position_deltas.resize(0, 3);
  }
  const bool from_node = !node.weights.empty();
  const std::vector<double>& weights = from_node ? node.weights : m.weights;
  const std::string weights_place = from_node ? at("nodes", node_index) + ".weights" : place + ".weights";
  if (!weights.empty() && weights.size() != targets)
    throw Error(file, weights_place, std::to_string(weights.size()) + " weights for " + std::to_string(targets) + " morph targets");
  for (const double w : weights)
    if (!std::isfinite(w)) throw Error(file, weights_place, "a weight is not finite");
  set.default_weights = weights.empty() ? std::vector<double>(targets, 0.0) : weights;
  return set;
}

// One primitive's targets added to its set: the POSITION and NORMAL deltas of
// the vertices each target moves (a zero delta is not stored). TANGENT deltas
// are read for their validity only: Kinema neither draws nor exports tangents.
void read_primitive_targets(const std::string& file, const tinygltf::Model& gltf, const tinygltf::Primitive& primitive,
                            const std::string& place, int first_vertex, std::size_t vertices, MorphSet& set) {
  for (std::size_t t = 0; t < primitive.targets.size(); ++t) {
    const std::string tplace = at(place + ".targets", t);
    std::vector<double> position(3 * vertices, 0.0), normal(3 * vertices, 0.0);
    bool has_normal = false;
    for (const auto& [name, accessor] : primitive.targets[t]) {
      const bool is_position = name == "POSITION", is_normal = name == "NORMAL";
      if (!is_position && !is_normal && name != "TANGENT")
        throw Error(file, tplace + "." + name, "is not a morph target attribute glTF defines (POSITION, NORMAL, TANGENT)");
      // KHR_mesh_quantization lets position deltas be integers read as they are.
      const AccessorValues deltas = read_accessor(
          file, gltf, accessor, tplace + "." + name, {TINYGLTF_TYPE_VEC3},
          {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT},
          uses_quantization(gltf) && !is_normal ? Numbers::Quantized : Numbers::Reals);
      if (deltas.count != vertices)
        throw Error(file, tplace + "." + name, std::to_string(deltas.count) + " deltas for " + std::to_string(vertices) + " vertices");
      if (is_position) position = deltas.values;
      if (is_normal) normal = deltas.values, has_normal = true;
    }
    MorphTarget& target = set.targets[t];
    std::vector<int> moved;
    for (std::size_t v = 0; v < vertices; ++v)
      for (int c = 0; c < 3; ++c)
        if (position[3 * v + c] != 0.0 || normal[3 * v + c] != 0.0) {
          moved.push_back(static_cast<int>(v));
          break;
        }
    const Eigen::Index old_rows = target.position_deltas.rows(), rows = old_rows + Eigen::Index(moved.size());
    const bool keep_normals = has_normal || target.normal_deltas.rows() > 0;
    target.position_deltas.conservativeResize(rows, 3);
    if (keep_normals) {
      const Eigen::Index old_normal_rows = target.normal_deltas.rows();
      target.normal_deltas.conservativeResize(rows, 3);
      // Earlier primitives of the set had no normal deltas: theirs are zero.
      target.normal_deltas.topRows(old_rows).bottomRows(old_rows - old_normal_rows).setZero();
    }
    for (std::size_t k = 0; k < moved.size(); ++k) {
      const std::size_t v = moved[k];
      target.vertices.push_back(first_vertex + static_cast<int>(v));
      target.position_deltas.row(old_rows + k) << position[3 * v], position[3 * v + 1], position[3 * v + 2];
      if (keep_normals) target.normal_deltas.row(old_rows + k) << normal[3 * v], normal[3 * v + 1], normal[3 * v + 2];
    }
  }
}

// A rigid part's vertices from its node's space into bind space (bind · p,
// normals by the inverse transpose), each with weight 1 on the part's bone. A
// mirroring bind turns the triangles inside out, so their winding is reversed,
// as glTF 2.0 (section 3.7.4) asks of nodes with a negative determinant.
void place_rigid_part(const Eigen::Affine3d& bind, int bone, int first_vertex, int first_face, Mesh& mesh) {
  const int end = static_cast<int>(mesh.has_normal.size());
  const Eigen::Matrix3d normal_map = bind.linear().inverse().transpose();
  mesh.vertex_bones.resize(end);
  mesh.vertex_weights.resize(end);
  for (int v = first_vertex; v < end; ++v) {
    Eigen::Map<Eigen::Vector3d> p(&mesh.positions[3 * v]), n(&mesh.normals[3 * v]);
    p = bind * Eigen::Vector3d(p);
    n = normal_map * Eigen::Vector3d(n);
    mesh.vertex_bones[v] = {bone};
    mesh.vertex_weights[v] = {1.0};
  }
  const int faces = static_cast<int>(mesh.faces.size() / 3);
  if (bind.linear().determinant() < 0.0)
    for (int f = first_face; f < faces; ++f) std::swap(mesh.faces[3 * f + 1], mesh.faces[3 * f + 2]);
  mesh.parts.push_back({bone, first_vertex, end - first_vertex, first_face, faces - first_face});
}

// Every primitive of every mesh node, by node index, then primitive index: a
// node with a skin is skinned by it, one without is a rigid part of its bone.
Mesh read_mesh(const std::string& file, const tinygltf::Model& gltf, const Bones& bones) {
  std::size_t buffer_bytes = 0;
  for (const tinygltf::Buffer& buffer : gltf.buffers) buffer_bytes += buffer.data.size();
  Mesh mesh;
  mesh.node_morphs.assign(gltf.nodes.size(), -1);
  for (std::size_t i = 0; i < gltf.nodes.size(); ++i) {
    const tinygltf::Node& node = gltf.nodes[i];
    if (node.mesh < 0) continue;
    const int first_vertex = static_cast<int>(mesh.has_normal.size());
    const int first_face = static_cast<int>(mesh.faces.size() / 3);
    const tinygltf::Mesh& m = gltf.meshes[node.mesh];
    const bool morphed = !m.primitives.empty() && !m.primitives.front().targets.empty();
    MorphSet set;
    if (morphed) set = begin_morph_set(file, gltf, i, first_vertex);
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const std::string place = at(at("meshes", node.mesh) + ".primitives", p);
      const int primitive_vertex = static_cast<int>(mesh.has_normal.size());
      read_primitive(file, gltf, m.primitives[p], place, node.skin, node.skin >= 0 ? bones.skin_base[node.skin] : 0,
                     mesh);
      if (morphed) {
        // Targets may share accessors too: reading and keeping their deltas
        // must stay within what the buffers could describe (a stored delta
        // takes at least 3 bytes), with room for sparse targets' zeros.
        const std::size_t vertices = mesh.has_normal.size() - primitive_vertex;
        mesh.target_reads += m.primitives[p].targets.size() * vertices;
        if (mesh.target_reads > 64 * buffer_bytes + (std::size_t(1) << 20))
          throw Error(file, place + ".targets", "morph targets read " + std::to_string(mesh.target_reads) +
                                                    " vertex deltas in all, far more than the file's buffers hold");
        auto rows = [&] {
          std::size_t n = 0;
          for (const MorphTarget& target : set.targets) n += target.vertices.size();
          return n;
        };
        const std::size_t before = rows();
        read_primitive_targets(file, gltf, m.primitives[p], place, primitive_vertex, vertices, set);
        mesh.stored_deltas += rows() - before;
        if (mesh.stored_deltas > buffer_bytes / 3)
          throw Error(file, place + ".targets", std::to_string(mesh.stored_deltas) +
                                                    " non-zero morph deltas in all, more than the file's buffers could describe");
      }
      // Primitives may share accessors, so a small file could name far more
      // vertices than it stores; a real one stores at least 4 bytes per vertex.
      if (mesh.has_normal.size() > buffer_bytes / 4)
        throw Error(file, at("nodes", i), "meshes add up to " + std::to_string(mesh.has_normal.size()) +
                                              " vertices, more than the file's buffers could describe");
    }
    if (node.skin < 0) {
      const int bone = bones.node_bone[i];
      place_rigid_part(bones.bind[bone], bone, first_vertex, first_face, mesh);
      // Morphing is linear, so the deltas move into bind space with the vertices.
      const Eigen::Matrix3d linear = bones.bind[bone].linear(), normal_map = linear.inverse().transpose();
      for (MorphTarget& target : set.targets) {
        target.position_deltas = target.position_deltas * linear.transpose();
        if (target.normal_deltas.rows()) target.normal_deltas = target.normal_deltas * normal_map.transpose();
      }
    }
    if (morphed) {
      set.vertex_count = static_cast<int>(mesh.has_normal.size()) - first_vertex;
      mesh.node_morphs[i] = static_cast<int>(mesh.morphs.size());
      mesh.morphs.push_back(std::move(set));
    }
  }
  if (mesh.has_normal.empty()) throw Error(file, "", "has no mesh (no node with a mesh)");
  return mesh;
}

// A bone is a rigid part when its node carries a mesh without a skin and no
// skinned vertex weights it: the bones add_rigid_bones made, and a joint that
// only holds a rigid mesh (as export_gltf writes a rigid part back).
void mark_rigid_parts(const Mesh& mesh, Bones& bones) {
  std::vector<char> in_part(mesh.vertex_bones.size(), 0), weighted(bones.node.size(), 0);
  for (const RigidPart& part : mesh.parts) std::fill_n(in_part.begin() + part.first_vertex, part.vertex_count, 1);
  for (std::size_t v = 0; v < in_part.size(); ++v)
    for (std::size_t k = 0; k < mesh.vertex_bones[v].size() && !in_part[v]; ++k)
      if (mesh.vertex_weights[v][k] > 0.0) weighted[mesh.vertex_bones[v][k]] = 1;
  bones.rigid.assign(bones.node.size(), 0);
  for (const RigidPart& part : mesh.parts) bones.rigid[part.bone] = !weighted[part.bone];
}

// Canonical frame whose +x is the unit vector x and whose other axes follow
// the bind matrix's orientation as closely as a rigid frame can.
Eigen::Matrix3d frame_along(const Eigen::Vector3d& x, const Eigen::Matrix3d& bind) {
  Eigen::Vector3d y = x.unitOrthogonal();
  for (const int c : {1, 2, 0}) {
    const Eigen::Vector3d candidate = bind.col(c) - bind.col(c).dot(x) * x;  // Gram-Schmidt
    if (candidate.norm() > 1e-6 * bind.col(c).norm()) {
      y = candidate.normalized();
      break;
    }
  }
  Eigen::Matrix3d R;
  R << x, y, x.cross(y);
  return R;
}

// Rest frames (SPEC §4), of joints and rigid parts alike: origin at the bone's
// bind position, +x towards the first child joint (in node order) that lies
// apart from it (for a rigid part, else its first such child rigid part),
// length the distance to it. A leaf keeps its parent's direction and length. A lone root
// joint (no child, no parent) takes its bind frame's +x and a tenth of the
// mesh's bounding-box diagonal.
void rest_frames(const Bones& bones, const Hierarchy& h, const Eigen::MatrixXd& V, Skeleton& skeleton) {
  const int count = static_cast<int>(skeleton.size());
  const double diagonal = bounding_box_diagonal(V);
  const double apart = 1e-9 * std::max(diagonal, 1.0);
  std::vector<int> order(count);
  for (int b = 0; b < count; ++b) order[b] = b;
  // Ancestors come first in a depth-first walk, so this puts parents first.
  std::sort(order.begin(), order.end(), [&](int a, int b) { return h.preorder[bones.node[a]] < h.preorder[bones.node[b]]; });
  // A joint never points at a rigid part, so a prop in a hand does not turn
  // the hand; a rigid part points at a child joint, else a child rigid part.
  std::vector<int> first_child(count, -1);
  for (const char rigid : {0, 1})
    for (const int b : order) {
      const int parent = skeleton[b].parent;
      if (bones.rigid[b] == rigid && parent >= 0 && (!rigid || bones.rigid[parent]) && first_child[parent] < 0 &&
          (bones.bind[b].translation() - bones.bind[parent].translation()).norm() > apart)
        first_child[parent] = b;
    }
  for (const int b : order) {
    const Eigen::Affine3d& bind = bones.bind[b];
    const Eigen::Vector3d origin = bind.translation();
    Eigen::Vector3d x;
    Bone& bone = skeleton[b];
    if (first_child[b] >= 0) {
      const Eigen::Vector3d d = bones.bind[first_child[b]].translation() - origin;
      bone.length = d.norm();
      x = d / bone.length;
    } else if (bone.parent >= 0) {
      x = skeleton[bone.parent].rest_T.linear().col(0);
      bone.length = skeleton[bone.parent].length;
    } else {
      const Eigen::Vector3d axis = bind.linear().col(0);
      x = axis.norm() > 0.0 ? axis.normalized() : Eigen::Vector3d::UnitX();
      bone.length = diagonal > 0.0 ? 0.1 * diagonal : 1.0;
    }
    bone.rest_T = Eigen::Affine3d::Identity();
    bone.rest_T.linear() = frame_along(x, bind.linear());
    bone.rest_T.translation() = origin;
  }
}

// A channel's sampler: its interpolation and its key times, strictly increasing.
struct SamplerKeys {
  const tinygltf::AnimationSampler* sampler = nullptr;
  std::string place;  // "animations[a].samplers[s]"
  TransformChannel::Sampler interpolation = TransformChannel::Sampler::Linear;
  AccessorValues input;
};

SamplerKeys read_sampler_keys(const std::string& file, const tinygltf::Model& gltf, const tinygltf::Animation& animation,
                              const tinygltf::AnimationChannel& channel, const std::string& place,
                              const std::string& samplers_place) {
  if (channel.sampler < 0 || channel.sampler >= static_cast<int>(animation.samplers.size()))
    throw Error(file, place, "sampler " + std::to_string(channel.sampler) + " does not exist");
  SamplerKeys keys;
  keys.sampler = &animation.samplers[channel.sampler];
  keys.place = at(samplers_place, channel.sampler);
  const std::string& interpolation = keys.sampler->interpolation;
  if (interpolation == "LINEAR")
    keys.interpolation = TransformChannel::Sampler::Linear;
  else if (interpolation == "STEP")
    keys.interpolation = TransformChannel::Sampler::Step;
  else if (interpolation == "CUBICSPLINE")
    keys.interpolation = TransformChannel::Sampler::CubicSpline;
  else
    throw Error(file, keys.place, "interpolation \"" + interpolation + "\" is not LINEAR, STEP or CUBICSPLINE");
  keys.input = read_accessor(file, gltf, keys.sampler->input, keys.place + ".input", {TINYGLTF_TYPE_SCALAR},
                             {TINYGLTF_COMPONENT_TYPE_FLOAT}, Numbers::Reals);
  const AccessorValues& input = keys.input;
  for (std::size_t k = 1; k < input.count; ++k)
    if (!(input.values[k] > input.values[k - 1]))
      throw Error(file, keys.place + ".input", "key times are not strictly increasing at key " + std::to_string(k));
  if (keys.interpolation == TransformChannel::Sampler::CubicSpline && input.count < 2)
    throw Error(file, keys.place, "CUBICSPLINE needs at least two keys");
  return keys;
}

// A "weights" channel: #keys × #targets weights (× 3 for CUBICSPLINE) of the
// morph set of the node it animates.
MorphChannel read_morph_channel(const std::string& file, const tinygltf::Model& gltf, const tinygltf::Animation& animation,
                                const tinygltf::AnimationChannel& channel, const std::string& place,
                                const std::string& samplers_place, const Mesh& mesh) {
  const int node = channel.target_node;
  if (mesh.node_morphs[node] < 0)
    throw Error(file, place, "animates the morph weights of node " + std::to_string(node) + ", whose mesh has no morph targets");
  const SamplerKeys keys = read_sampler_keys(file, gltf, animation, channel, place, samplers_place);
  MorphChannel out;
  out.set = mesh.node_morphs[node];
  out.targets = static_cast<int>(mesh.morphs[out.set].targets.size());
  out.sampler = keys.interpolation;
  const AccessorValues output = read_accessor(
      file, gltf, keys.sampler->output, keys.place + ".output", {TINYGLTF_TYPE_SCALAR},
      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
       TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
      Numbers::Reals);
  const bool cubic = out.sampler == TransformChannel::Sampler::CubicSpline;
  const std::size_t expected = keys.input.count * out.targets * (cubic ? 3 : 1);
  if (output.count != expected)
    throw Error(file, keys.place + ".output", std::to_string(output.count) + " weights for " +
                                                  std::to_string(keys.input.count) + " key times and " +
                                                  std::to_string(out.targets) + " morph targets" +
                                                  (cubic ? " (CUBICSPLINE needs 3 per key and target)" : ""));
  out.times = keys.input.values;
  out.values = output.values;
  return out;
}

TransformChannel read_channel(const std::string& file, const tinygltf::Model& gltf, const tinygltf::Animation& animation,
                              const tinygltf::AnimationChannel& channel, const std::string& place,
                              const std::string& samplers_place, TransformChannel::Path path) {
  const SamplerKeys keys = read_sampler_keys(file, gltf, animation, channel, place, samplers_place);
  const tinygltf::AnimationSampler& sampler = *keys.sampler;
  const std::string& sampler_place = keys.place;
  const AccessorValues& input = keys.input;
  TransformChannel out;
  out.node = channel.target_node;
  out.path = path;
  out.sampler = keys.interpolation;
  const bool rotation = path == TransformChannel::Path::Rotation;
  const AccessorValues output =
      rotation ? read_accessor(file, gltf, sampler.output, sampler_place + ".output", {TINYGLTF_TYPE_VEC4},
                               {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                               Numbers::Reals)
               : read_accessor(file, gltf, sampler.output, sampler_place + ".output", {TINYGLTF_TYPE_VEC3},
                               {TINYGLTF_COMPONENT_TYPE_FLOAT}, Numbers::Reals);
  const bool cubic = out.sampler == TransformChannel::Sampler::CubicSpline;
  if (output.count != input.count * (cubic ? 3 : 1))
    throw Error(file, sampler_place + ".output", std::to_string(output.count) + " values for " +
                                                     std::to_string(input.count) + " key times" +
                                                     (cubic ? " (CUBICSPLINE needs 3 per key)" : ""));
  out.times = input.values;
  out.values = output.values;
  if (rotation) {
    // Key values (not cubic tangents) must be unit quaternions.
    for (std::size_t k = 0; k < input.count; ++k) {
      double* v = out.values.data() + 4 * (cubic ? 3 * k + 1 : k);
      const Eigen::Quaterniond q = unit_quaternion(file, at(sampler_place + ".output", cubic ? 3 * k + 1 : k), v);
      v[0] = q.x(), v[1] = q.y(), v[2] = q.z(), v[3] = q.w();
    }
  }
  return out;
}

// The node tree and the bones' nodes as a transform animation without channels.
TransformAnimation still_nodes(const Hierarchy& h, const Bones& bones) {
  TransformAnimation nodes;
  nodes.node_parent = h.parent;
  nodes.node_rest = h.rest;
  nodes.node_matrix = h.matrix;
  nodes.node_has_matrix = h.has_matrix;
  nodes.bone_node = bones.node;
  nodes.inverse_bind = bones.inverse_bind;
  return nodes;
}

// One clip per animation: its translation, rotation and scale channels as a
// transform animation, its "weights" channels as morph channels. A channel
// with no target node is left out (only extensions define what it animates).
Clip read_clip(const std::string& file, const tinygltf::Model& gltf, std::size_t a, const Hierarchy& h,
               const Bones& bones, const Mesh& mesh) {
  const tinygltf::Animation& animation = gltf.animations[a];
  const std::string place = at("animations", a);
  auto transforms = std::make_shared<TransformAnimation>(still_nodes(h, bones));
  transforms->animation = static_cast<int>(a);
  Clip clip;
  std::set<std::pair<int, TransformChannel::Path>> animated;
  std::set<int> morphed_nodes;
  for (std::size_t c = 0; c < animation.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = animation.channels[c];
    const std::string channel_place = at(place + ".channels", c);
    TransformChannel::Path path;
    if (channel.target_path == "translation")
      path = TransformChannel::Path::Translation;
    else if (channel.target_path == "rotation")
      path = TransformChannel::Path::Rotation;
    else if (channel.target_path == "scale")
      path = TransformChannel::Path::Scale;
    else if (channel.target_path != "weights")
      throw Error(file, channel_place + ".target.path", "\"" + channel.target_path + "\" is not translation, rotation, scale or weights");
    if (channel.target_node < 0) continue;
    if (channel.target_node >= static_cast<int>(gltf.nodes.size()))
      throw Error(file, channel_place + ".target.node", "node " + std::to_string(channel.target_node) + " does not exist");
    if (channel.target_path == "weights") {
      if (!morphed_nodes.insert(channel.target_node).second)
        throw Error(file, channel_place, "animates the weights of node " + std::to_string(channel.target_node) + " a second time");
      clip.morph_channels.push_back(
          read_morph_channel(file, gltf, animation, channel, channel_place, place + ".samplers", mesh));
      continue;
    }
    if (h.has_matrix[channel.target_node])
      throw Error(file, channel_place, "animates node " + std::to_string(channel.target_node) +
                                           ", which has a matrix (glTF allows only TRS nodes to be animated)");
    if (!animated.emplace(channel.target_node, path).second)
      throw Error(file, channel_place, "animates the " + channel.target_path + " of node " +
                                           std::to_string(channel.target_node) + " a second time");
    transforms->channels.push_back(read_channel(file, gltf, animation, channel, channel_place, place + ".samplers", path));
  }
  // The range of all channels, morph channels too: an animation of weights
  // alone still spans its keys.
  bool first = true;
  auto span = [&](const std::vector<double>& times) {
    transforms->start = first ? times.front() : std::min(transforms->start, times.front());
    transforms->end = first ? times.back() : std::max(transforms->end, times.back());
    first = false;
  };
  for (const TransformChannel& channel : transforms->channels) span(channel.times);
  for (const MorphChannel& channel : clip.morph_channels) span(channel.times);
  prepare_transform_animation(file, *transforms);
  clip.name = animation.name.empty() ? "animation" + std::to_string(a) : animation.name;
  clip.transforms = std::move(transforms);
  return clip;
}

TextureWrap wrap_mode(const std::string& file, const std::string& place, int mode) {
  switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureWrap::Repeat;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::MirroredRepeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::ClampToEdge;
  }
  throw Error(file, place, std::to_string(mode) + " is not a glTF wrap mode (33071, 33648 or 10497)");
}

// The sampler's modes; where the file leaves a filter undefined, linear
// filtering with linear mipmaps (glTF lets the viewer choose).
void read_sampler(const std::string& file, const tinygltf::Model& gltf, int index, Texture& texture) {
  if (index < 0) return;
  if (index >= static_cast<int>(gltf.samplers.size()))
    throw Error(file, "samplers[" + std::to_string(index) + "]", "does not exist");
  const tinygltf::Sampler& sampler = gltf.samplers[index];
  const std::string place = at("samplers", index);
  texture.wrap_s = wrap_mode(file, place + ".wrapS", sampler.wrapS);
  texture.wrap_t = wrap_mode(file, place + ".wrapT", sampler.wrapT);
  if (sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST)
    texture.mag_filter = TextureFilter::Nearest;
  else if (sampler.magFilter != -1 && sampler.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR)
    throw Error(file, place + ".magFilter", std::to_string(sampler.magFilter) + " is not NEAREST or LINEAR");
  using F = TextureFilter;
  switch (sampler.minFilter) {
    case -1: break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST: texture.min_filter = F::Nearest, texture.mipmaps = false; break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR: texture.min_filter = F::Linear, texture.mipmaps = false; break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: texture.min_filter = F::Nearest, texture.mipmap_filter = F::Nearest; break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: texture.min_filter = F::Linear, texture.mipmap_filter = F::Nearest; break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: texture.min_filter = F::Nearest, texture.mipmap_filter = F::Linear; break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: texture.min_filter = F::Linear, texture.mipmap_filter = F::Linear; break;
    default: throw Error(file, place + ".minFilter", std::to_string(sampler.minFilter) + " is not a glTF filter");
  }
}

// Every material's base colour (pbrMetallicRoughness), and one texture per
// glTF texture a base colour names, its image decoded. A texture whose image
// comes only through an extension (KHR_texture_basisu, EXT_texture_webp) has
// no source Kinema can decode: its material keeps the factor alone.
void read_materials(const std::string& file, const tinygltf::Model& gltf, Model& model) {
  std::map<int, int> texture_of;  // glTF texture -> index in model.textures
  std::size_t pixels_left = std::size_t(kMaxImageSide) * kMaxImageSide;
  for (std::size_t m = 0; m < gltf.materials.size(); ++m) {
    const tinygltf::PbrMetallicRoughness& pbr = gltf.materials[m].pbrMetallicRoughness;
    const std::string place = at("materials", m) + ".pbrMetallicRoughness";
    Material material;
    material.name = gltf.materials[m].name;
    if (pbr.baseColorFactor.size() != 4)
      throw Error(file, place + ".baseColorFactor", std::to_string(pbr.baseColorFactor.size()) + " numbers, expected 4");
    for (int c = 0; c < 4; ++c) {
      const double v = pbr.baseColorFactor[c];
      if (!(v >= 0.0 && v <= 1.0)) throw Error(file, place + ".baseColorFactor", "a component is outside [0, 1]");
      material.base_colour(c) = v;
    }
    for (const auto& [name, factor, out] : {std::tuple{"metallicFactor", pbr.metallicFactor, &material.metallic},
                                            std::tuple{"roughnessFactor", pbr.roughnessFactor, &material.roughness}}) {
      if (!(factor >= 0.0 && factor <= 1.0))
        throw Error(file, place + "." + name, std::to_string(factor) + " is outside [0, 1]");
      *out = factor;
    }
    const int t = pbr.baseColorTexture.index;
    if (t >= static_cast<int>(gltf.textures.size()))
      throw Error(file, place + ".baseColorTexture", "texture " + std::to_string(t) + " does not exist");
    if (t >= 0 && pbr.baseColorTexture.texCoord != 0)
      throw Error(file, place + ".baseColorTexture.texCoord",
                  "is " + std::to_string(pbr.baseColorTexture.texCoord) + "; Kinema reads TEXCOORD_0 only");
    const int source = t >= 0 ? gltf.textures[t].source : -1;
    if (source >= static_cast<int>(gltf.images.size()))
      throw Error(file, at("textures", t) + ".source", "image " + std::to_string(source) + " does not exist");
    if (source >= 0) {
      if (!texture_of.count(t)) {
        Texture texture;
        read_sampler(file, gltf, gltf.textures[t].sampler, texture);
        const std::string place = at("images", source);
        read_image_header(file, place, gltf.images[source].image, pixels_left, texture.width, texture.height);
        auto bytes = std::make_shared<const std::vector<unsigned char>>(gltf.images[source].image);
        const std::size_t pixels = std::size_t(texture.width) * texture.height;
        texture.set_decoder([file, place, bytes, pixels] {
          int width = 0, height = 0;
          std::vector<std::uint8_t> rgba;
          decode_image(file, place, *bytes, pixels, width, height, rgba);
          return rgba;
        });
        pixels_left -= pixels;
        texture_of[t] = static_cast<int>(model.textures.size());
        model.textures.push_back(std::move(texture));
      }
      material.base_colour_texture = texture_of[t];
    }
    model.materials.push_back(material);
  }
}

// Required extensions that change only appearance are harmless to a rig, and
// quantized accessors decode like any other; any other would change what the
// accessors mean, so the file is refused rather than misread. (Draco and
// meshopt compression never get here: gltf_document.h decodes them.)
void check_required_extensions(const std::string& file, const tinygltf::Model& gltf) {
  static const std::set<std::string> appearance = {"KHR_texture_transform", "KHR_texture_basisu", "EXT_texture_webp",
                                                   "EXT_texture_avif", "KHR_lights_punctual", "KHR_mesh_quantization"};
  for (std::size_t i = 0; i < gltf.extensionsRequired.size(); ++i) {
    const std::string& name = gltf.extensionsRequired[i];
    if (name.compare(0, 14, "KHR_materials_") != 0 && !appearance.count(name))
      throw Error(file, at("extensionsRequired", i), "requires extension " + name + ", which Kinema does not support");
  }
}

// What Kinema keeps in glTF's extras when it exports a document, read back:
// joint limits on the joint nodes, IK targets on the scene, clip lengths on
// the animations (export_gltf.h). Other applications' extras are ignored.
const tinygltf::Value* kinema_extras(const tinygltf::Value& extras) {
  return extras.IsObject() && extras.Has("kinema") ? &extras.Get("kinema") : nullptr;
}

Eigen::Vector3d extras_vector(const std::string& file, const tinygltf::Value& v, const std::string& place) {
  if (!v.IsArray() || v.ArrayLen() != 3) throw Error(file, place, "must be a list of 3 numbers");
  Eigen::Vector3d out;
  for (int c = 0; c < 3; ++c) {
    const tinygltf::Value& x = v.Get(c);
    if (!x.IsNumber() || !std::isfinite(x.GetNumberAsDouble())) throw Error(file, at(place, c), "must be a finite number");
    out[c] = x.GetNumberAsDouble();
  }
  return out;
}

double extras_number(const std::string& file, const tinygltf::Value& v, const std::string& place) {
  if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble())) throw Error(file, place, "must be a finite number");
  return v.GetNumberAsDouble();
}

void read_kinema_extras(const std::string& file, const tinygltf::Model& gltf, const Bones& bones, Model& model) {
  for (std::size_t b = 0; b < model.skeleton.size(); ++b) {
    const int node = bones.node[b];
    const tinygltf::Value* extras = kinema_extras(gltf.nodes[node].extras);
    if (!extras) continue;
    const std::string place = at("nodes", node) + ".extras.kinema.limits";
    if (!extras->IsObject() || !extras->Get("limits").IsArray()) throw Error(file, place, "must be a list of joint limits");
    const tinygltf::Value& limits = extras->Get("limits");
    Bone& bone = model.skeleton[b];
    for (std::size_t k = 0; k < limits.ArrayLen(); ++k) {
      const tinygltf::Value& limit = limits.Get(static_cast<int>(k));
      const std::string lat = at(place, k);
      const int axis = limit.IsObject() && limit.Get("axis").IsInt() ? limit.Get("axis").GetNumberAsInt() : -1;
      if (axis < 0 || axis > 2) throw Error(file, lat + ".axis", "must be 0, 1 or 2");
      if (limit.Has("min")) bone.xzx_min[axis] = extras_number(file, limit.Get("min"), lat + ".min");
      if (limit.Has("max")) bone.xzx_max[axis] = extras_number(file, limit.Get("max"), lat + ".max");
      if (bone.xzx_min[axis] > bone.xzx_max[axis]) throw Error(file, lat, "the minimum exceeds the maximum");
    }
  }
  for (std::size_t i = 0; i < gltf.scenes.size(); ++i) {
    const tinygltf::Value* extras = kinema_extras(gltf.scenes[i].extras);
    if (!extras) continue;
    const std::string place = at("scenes", i) + ".extras.kinema.ik_targets";
    if (!extras->IsObject() || !extras->Has("ik_targets") || !extras->Get("ik_targets").IsArray())
      throw Error(file, place, "must be a list of IK targets");
    const tinygltf::Value& targets = extras->Get("ik_targets");
    for (std::size_t t = 0; t < targets.ArrayLen(); ++t) {
      const tinygltf::Value& target = targets.Get(static_cast<int>(t));
      const std::string tat = at(place, t);
      if (!target.IsObject() || !target.Get("bone").IsInt() || !target.Get("pinned").IsBool())
        throw Error(file, tat, "must hold bone (an index), position and pinned");
      IkTarget out;
      out.bone = target.Get("bone").GetNumberAsInt();
      if (out.bone < 0 || out.bone >= static_cast<int>(model.skeleton.size()))
        throw Error(file, tat + ".bone", "bone " + std::to_string(out.bone) + " does not exist");
      for (const IkTarget& other : model.ik_targets)
        if (other.bone == out.bone) throw Error(file, tat + ".bone", "a second target on the same bone");
      out.position = extras_vector(file, target.Get("position"), tat + ".position");
      out.pinned = target.Get("pinned").Get<bool>();
      model.ik_targets.push_back(out);
    }
  }
  for (std::size_t a = 0; a < gltf.animations.size(); ++a) {
    const tinygltf::Value* extras = kinema_extras(gltf.animations[a].extras);
    if (!extras) continue;
    const std::string place = at("animations", a) + ".extras.kinema.length";
    const tinygltf::Value& length = extras->IsObject() ? extras->Get("length") : tinygltf::Value();
    if (!length.IsNumber() || !(length.GetNumberAsDouble() > 0) || !std::isfinite(length.GetNumberAsDouble()))
      throw Error(file, place, "must be a positive number of seconds");
    model.clips[a].length = length.GetNumberAsDouble();
  }
}

}  // namespace

GltfRigNodes gltf_rig_nodes(const std::string& path, const tinygltf::Model& gltf) {
  const Hierarchy hierarchy = read_hierarchy(path, gltf);
  Bones bones = read_bones(path, gltf, hierarchy);
  add_rigid_bones(path, gltf, hierarchy, bones);
  GltfRigNodes out;
  out.nodes = still_nodes(hierarchy, bones);
  prepare_transform_animation(path, out.nodes);
  out.order = nodes_parents_first(hierarchy);
  for (const Bone& bone : bones.skeleton) out.bone_names.push_back(bone.name);
  return out;
}

namespace {

Model load_gltf_model(const std::string& path, const tinygltf::Model& gltf) {
  check_required_extensions(path, gltf);
  const Hierarchy hierarchy = read_hierarchy(path, gltf);
  Bones bones = read_bones(path, gltf, hierarchy);
  add_rigid_bones(path, gltf, hierarchy, bones);
  Mesh mesh = read_mesh(path, gltf, bones);
  mark_rigid_parts(mesh, bones);

  Model model;
  model.path = path;
  model.format = "gltf";
  const Eigen::Index n = static_cast<Eigen::Index>(mesh.has_normal.size());
  model.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(mesh.positions.data(), n, 3);
  model.F = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      mesh.faces.data(), static_cast<Eigen::Index>(mesh.faces.size() / 3), 3);
  // The file's normals where it has them (made unit), computed ones elsewhere.
  per_vertex_normals(model.V, model.F, model.N);
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d normal(mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]);
    if (mesh.has_normal[v] && normal.norm() > 0.0) model.N.row(v) = normal.normalized().transpose();
  }
  model.rigid_parts = std::move(mesh.parts);
  model.morphs = mesh.morphs;
  if (mesh.any_uv)
    model.UV = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(mesh.uv.data(), n, 2);
  read_materials(path, gltf, model);
  if (!model.materials.empty()) model.face_material = std::move(mesh.face_material);
  model.skeleton = std::move(bones.skeleton);
  rest_frames(bones, hierarchy, model.V, model.skeleton);
  model.renormalised_vertices =
      build_compact_skin(model.skeleton, model.V, mesh.vertex_bones, mesh.vertex_weights, kMaxInfluences, model.skin);
  for (std::size_t a = 0; a < gltf.animations.size(); ++a) model.clips.push_back(read_clip(path, gltf, a, hierarchy, bones, mesh));
  read_kinema_extras(path, gltf, bones, model);
  model.unkept = gltf_unkept_features(gltf);
  // The ends of the chains are what a user reaches for first.
  std::vector<char> has_child(model.skeleton.size(), 0);
  for (const Bone& bone : model.skeleton)
    if (bone.parent >= 0) has_child[bone.parent] = 1;
  for (std::size_t b = 0; b < model.skeleton.size(); ++b)
    if (!has_child[b]) model.ik_effectors.push_back(static_cast<int>(b));
  return model;
}

}  // namespace

Model load_gltf(const std::string& path) {
  std::vector<std::string> decoded;
  const tinygltf::Model gltf = parse_gltf_document(path, &decoded);
  Model model = load_gltf_model(path, gltf);
  for (const std::string& name : decoded)
    model.read_notes.push_back(name + ", decoded on load (export writes plain glTF unless --compress meshopt)");
  return model;
}

Model load_gltf_glb(const std::string& path, std::string glb) {
  return load_gltf_model(path, parse_gltf_glb(path, std::move(glb)));
}

}  // namespace kinema
