#include "kinema/offline/gltf_unkept.h"

#include <set>

#include "kinema/offline/unkept_parts.h"

namespace kinema {

namespace {

std::string at(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

std::string named(const std::string& place, const std::string& name) {
  return name.empty() ? place : place + " \"" + name + "\"";
}

// Extras other than Kinema's own ("kinema") and the target names convention.
bool foreign_extras(const tinygltf::Value& extras, const char* known = nullptr) {
  if (!extras.IsObject()) return extras.Type() != tinygltf::NULL_TYPE;
  for (const std::string& key : extras.Keys())
    if (key != "kinema" && (!known || key != known)) return true;
  return false;
}

bool kept_attribute(const std::string& name) {
  if (name == "POSITION" || name == "NORMAL" || name == "TEXCOORD_0") return true;
  for (const std::string prefix : {"JOINTS_", "WEIGHTS_"})
    if (name.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

}  // namespace

std::vector<std::string> gltf_unkept_features(const tinygltf::Model& gltf) {
  UnkeptParts found;
  for (std::size_t i = 0; i < gltf.cameras.size(); ++i) found.add("cameras", named(at("cameras", i), gltf.cameras[i].name));
  for (std::size_t i = 0; i < gltf.lights.size(); ++i)
    found.add("KHR_lights_punctual lights", named(at("lights", i), gltf.lights[i].name));

  for (std::size_t m = 0; m < gltf.meshes.size(); ++m) {
    const tinygltf::Mesh& mesh = gltf.meshes[m];
    if (foreign_extras(mesh.extras, "targetNames")) found.add("extras", at("meshes", m));
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = mesh.primitives[p];
      const std::string place = at(at("meshes", m) + ".primitives", p);
      for (const auto& [name, accessor] : primitive.attributes)
        if (!kept_attribute(name)) found.add("vertex attribute " + name, place);
      for (std::size_t t = 0; t < primitive.targets.size(); ++t)
        if (primitive.targets[t].count("TANGENT")) found.add("morph target TANGENT deltas", at(place + ".targets", t));
      if (foreign_extras(primitive.extras)) found.add("extras", place);
    }
  }

  for (std::size_t m = 0; m < gltf.materials.size(); ++m) {
    const tinygltf::Material& material = gltf.materials[m];
    const std::string place = named(at("materials", m), material.name);
    if (material.normalTexture.index >= 0) found.add("normal textures", place);
    if (material.occlusionTexture.index >= 0) found.add("occlusion textures", place);
    if (material.emissiveTexture.index >= 0) found.add("emissive textures", place);
    if (material.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0) found.add("metallic-roughness textures", place);
    bool emissive = false;
    for (const double e : material.emissiveFactor) emissive |= e != 0.0;
    if (emissive) found.add("emissive factors", place);
    if (material.doubleSided) found.add("doubleSided materials", place);
    if (material.alphaMode != "OPAQUE") found.add("alpha mode " + material.alphaMode, place);
    for (const auto& [name, value] : material.extensions) found.add("material extension " + name, place);
    if (foreign_extras(material.extras)) found.add("extras", place);
  }

  std::set<int> joints;
  for (const tinygltf::Skin& skin : gltf.skins) joints.insert(skin.joints.begin(), skin.joints.end());
  std::size_t skinned_nodes = 0;
  for (const tinygltf::Node& node : gltf.nodes) skinned_nodes += node.mesh >= 0 && node.skin >= 0;
  for (std::size_t i = 0; i < gltf.nodes.size(); ++i) {
    const tinygltf::Node& node = gltf.nodes[i];
    const std::string place = named(at("nodes", i), node.name);
    // The root node an export rebuilt by Kinema adds comes back with every such file.
    if (node.mesh < 0 && !joints.count(static_cast<int>(i)) && node.name != "kinema_root")
      found.add("empty nodes (Kinema's rig bakes their transforms into what they hold)", place);
    if (node.mesh >= 0 && node.skin >= 0) {
      // A rebuilt export writes one skinned node "mesh", its mesh named "mesh", or
      // after its morph targets' set when it is the only one.
      const tinygltf::Mesh& mesh = gltf.meshes[node.mesh];
      const bool mesh_name_kept = mesh.name.empty() || mesh.name == "mesh" ||
                                  (skinned_nodes == 1 && !mesh.primitives.empty() && !mesh.primitives[0].targets.empty());
      if ((!node.name.empty() && node.name != "mesh") || !mesh_name_kept)
        found.add("names of skinned mesh nodes and meshes (Kinema's rig merges skinned meshes into one)",
                  place + " with " + named(at("meshes", node.mesh), mesh.name));
    }
    if (foreign_extras(node.extras)) found.add("extras", place);
  }
  for (std::size_t i = 1; i < gltf.scenes.size(); ++i) found.add("scenes past the first", named(at("scenes", i), gltf.scenes[i].name));
  for (std::size_t i = 0; i < gltf.scenes.size(); ++i)
    if (foreign_extras(gltf.scenes[i].extras)) found.add("extras", at("scenes", i));
  for (std::size_t i = 0; i < gltf.animations.size(); ++i)
    if (foreign_extras(gltf.animations[i].extras)) found.add("extras", at("animations", i));
  if (foreign_extras(gltf.asset.extras)) found.add("extras", "asset");

  // Extensions Kinema honours: quantized accessors decode like any other.
  // Lights and material extensions are named above with their places.
  static const std::set<std::string> honoured = {"KHR_mesh_quantization", "KHR_lights_punctual"};
  for (const std::string& name : gltf.extensionsUsed)
    if (!honoured.count(name) && name.compare(0, 14, "KHR_materials_") != 0) found.add("extension " + name, "extensionsUsed");

  return found.lines();
}

}  // namespace kinema
