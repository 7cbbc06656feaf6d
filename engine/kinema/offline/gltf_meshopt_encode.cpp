#include "kinema/offline/gltf_meshopt_encode.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include "kinema/offline/gltf_accessor.h"

namespace kinema {

namespace {

using nlohmann::json;

std::size_t type_width(const std::string& type) {
  static const std::map<std::string, std::size_t> widths = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                            {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
  const auto it = widths.find(type);
  return it == widths.end() ? 0 : it->second;
}

// How a view is read: the element size of its accessors (0 when they
// disagree), whether it holds a primitive's indices, or an image.
struct ViewUse {
  std::size_t element = 0;
  bool mixed = false;
  bool indices = false;
  bool image = false;
};

std::vector<ViewUse> view_uses(const json& doc) {
  std::vector<ViewUse> uses(doc.contains("bufferViews") ? doc["bufferViews"].size() : 0);
  auto use_of = [&](const json& ref) -> ViewUse* {
    // The export builds its documents in code, where counts are signed.
    return ref.is_number_integer() && ref.get<long long>() >= 0 && ref.get<std::size_t>() < uses.size()
               ? &uses[ref.get<std::size_t>()]
               : nullptr;
  };
  if (doc.contains("accessors"))
    for (const json& accessor : doc["accessors"]) {
      if (accessor.contains("sparse")) {  // sparse parts are small: left as they are
        for (const char* part : {"indices", "values"})
          if (ViewUse* use = use_of(accessor["sparse"][part].value("bufferView", json()))) use->mixed = true;
      }
      ViewUse* use = accessor.contains("bufferView") ? use_of(accessor["bufferView"]) : nullptr;
      if (!use) continue;
      const std::size_t element =
          static_cast<std::size_t>(gltf_component_size(accessor.value("componentType", 0))) * type_width(accessor.value("type", std::string()));
      if (element == 0 || (use->element && use->element != element)) use->mixed = true;
      use->element = element;
    }
  if (doc.contains("meshes"))
    for (const json& mesh : doc["meshes"])
      for (const json& primitive : mesh.value("primitives", json::array())) {
        if (!primitive.contains("indices")) continue;
        const json& accessor = doc["accessors"][primitive["indices"].get<std::size_t>()];
        if (ViewUse* use = accessor.contains("bufferView") ? use_of(accessor["bufferView"]) : nullptr) use->indices = true;
      }
  if (doc.contains("images"))
    for (const json& image : doc["images"])
      if (ViewUse* use = image.contains("bufferView") ? use_of(image["bufferView"]) : nullptr) use->image = true;
  return uses;
}

}  // namespace

void compress_meshopt(json& doc, std::string& bin) {
  const std::vector<ViewUse> uses = view_uses(doc);
  std::string kept, stream;
  std::size_t fallback = 0;
  auto align = [](std::string& s) {
    while (s.size() % 4) s.push_back('\0');
  };
  for (std::size_t v = 0; v < uses.size(); ++v) {
    json& view = doc["bufferViews"][v];
    const ViewUse& use = uses[v];
    const std::size_t offset = view.value("byteOffset", std::size_t(0)), length = view["byteLength"].get<std::size_t>();
    const std::size_t stride = view.value("byteStride", use.element);
    const char* bytes = bin.data() + offset;
    json meshopt;
    const bool codable = !use.image && !use.mixed && use.element && stride && length % stride == 0;
    if (codable && use.indices && (use.element == 2 || use.element == 4) && stride == use.element) {
      // INDICES, not TRIANGLES: that codec may start a triangle at another of
      // its corners, which draws the same but is not the same file.
      const std::size_t count = length / stride;
      std::vector<std::uint32_t> indices(count, 0);
      for (std::size_t k = 0; k < count; ++k) std::memcpy(&indices[k], bytes + k * stride, stride);
      stream.resize(meshopt_encodeIndexSequenceBound(count, count));
      stream.resize(meshopt_encodeIndexSequence(reinterpret_cast<unsigned char*>(stream.data()), stream.size(),
                                                indices.data(), count));
      meshopt = {{"mode", "INDICES"}, {"byteStride", stride}, {"count", count}};
    } else if (codable && !use.indices && stride % 4 == 0 && stride <= 256) {
      const std::size_t count = length / stride;
      stream.resize(meshopt_encodeVertexBufferBound(count, stride));
      stream.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(stream.data()), stream.size(), bytes,
                                               count, stride));
      meshopt = {{"mode", "ATTRIBUTES"}, {"byteStride", stride}, {"count", count}};
    } else {
      align(kept);
      view["byteOffset"] = kept.size();
      kept.append(bytes, length);
      continue;
    }
    align(kept);
    meshopt["buffer"] = 0;
    meshopt["byteOffset"] = kept.size();
    meshopt["byteLength"] = stream.size();
    kept += stream;
    view["buffer"] = 1;
    view["byteOffset"] = fallback;
    fallback += (length + 3) / 4 * 4;
    view["extensions"]["EXT_meshopt_compression"] = meshopt;
  }
  align(kept);
  bin = std::move(kept);
  doc["buffers"] = json::array({{{"byteLength", bin.size()}},
                                {{"byteLength", fallback}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    json& names = doc[key];
    if (!names.is_array()) names = json::array();
    if (std::find(names.begin(), names.end(), "EXT_meshopt_compression") == names.end()) names.push_back("EXT_meshopt_compression");
  }
}

}  // namespace kinema
