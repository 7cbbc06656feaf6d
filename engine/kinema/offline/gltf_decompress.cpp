#include "kinema/offline/gltf_decompress.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "kinema/offline/file_io.h"
#include "kinema/offline/gltf_accessor.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

using nlohmann::json;

constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kDraco = "KHR_draco_mesh_compression";

std::string at(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

// The bytes of the plain file's one buffer, built up part by part, each part
// starting on a 4-byte boundary as accessors of every component type need.
struct Output {
  std::string bin;

  std::size_t start_part() {
    while (bin.size() % 4) bin.push_back('\0');
    return bin.size();
  }
};

class Decompressor {
 public:
  Decompressor(const std::string& file, std::string_view json_text, std::string_view glb_bin)
      : file_(file), glb_bin_(glb_bin) {
    try {
      doc_ = json::parse(json_text);
    } catch (const json::exception& e) {
      throw Error(file_, "", std::string("not valid JSON: ") + e.what());
    }
    if (!doc_.is_object()) throw Error(file_, "", "not valid glTF: the JSON is not an object");
  }

  PlainGltf run() {
    read_buffers();
    json& views = list("bufferViews");
    for (std::size_t v = 0; v < views.size(); ++v) place_view(v, views[v]);
    json& meshes = list("meshes");
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      json& primitives = list(meshes[m], "primitives", at("meshes", m));
      for (std::size_t p = 0; p < primitives.size(); ++p)
        decode_draco(at(at("meshes", m) + ".primitives", p), primitives[p]);
    }
    std::vector<std::string> decoded;
    for (const char* name : {kDraco, kMeshopt})
      if (decoded_.count(name)) decoded.push_back(name);
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) drop_names(key);
    json buffer = {{"byteLength", out_.bin.size()}};
    doc_["buffers"] = json::array({buffer});
    if (out_.bin.empty()) doc_.erase("buffers");
    return {doc_.dump(), std::move(out_.bin), decoded};
  }

 private:
  [[noreturn]] void fail(const std::string& place, const std::string& problem) const { throw Error(file_, place, problem); }

  json& list(const char* key) { return list(doc_, key, key); }

  json& list(json& object, const char* key, const std::string& place) {
    if (!object.contains(key)) object[key] = json::array();
    json& value = object[key];
    if (!value.is_array()) fail(place == key ? key : place + "." + key, "must be a list");
    return value;
  }

  const json* extension(const json& object, const char* name) const {
    if (!object.is_object() || !object.contains("extensions")) return nullptr;
    const json& extensions = object["extensions"];
    return extensions.is_object() && extensions.contains(name) ? &extensions[name] : nullptr;
  }

  static void erase_extension(json& object, const char* name) {
    json& extensions = object["extensions"];
    extensions.erase(name);
    if (extensions.empty()) object.erase("extensions");
  }

  // A member that must be a whole number in [0, limit], or `fallback` when absent.
  std::uint64_t count(const json& object, const char* key, const std::string& place, std::uint64_t limit,
                      long long fallback = -1) const {
    if (!object.contains(key)) {
      if (fallback < 0) fail(place, std::string("has no ") + key);
      return static_cast<std::uint64_t>(fallback);
    }
    const json& value = object[key];
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() > limit)
      fail(place + "." + key, "must be a whole number from 0 to " + std::to_string(limit));
    return value.get<std::uint64_t>();
  }

  std::string text(const json& object, const char* key, const std::string& place, const char* fallback) const {
    if (!object.contains(key)) return fallback;
    if (!object[key].is_string()) fail(place + "." + key, "must be a string");
    return object[key].get<std::string>();
  }

  static std::string percent_decoded(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
      if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
          std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
        out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
        i += 2;
      } else {
        out.push_back(uri[i]);
      }
    }
    return out;
  }

  std::string base64_decoded(const std::string& text, const std::string& place) const {
    auto digit = [](char c) -> int {
      if (c >= 'A' && c <= 'Z') return c - 'A';
      if (c >= 'a' && c <= 'z') return c - 'a' + 26;
      if (c >= '0' && c <= '9') return c - '0' + 52;
      if (c == '+') return 62;
      if (c == '/') return 63;
      return -1;
    };
    std::string out;
    out.reserve(text.size() / 4 * 3);
    std::uint32_t bits = 0;
    int held = 0;
    for (const char c : text) {
      if (c == '=') break;
      const int d = digit(c);
      if (d < 0) fail(place + ".uri", "is not valid base64");
      bits = (bits << 6) | static_cast<std::uint32_t>(d);
      if ((held += 6) >= 8) held -= 8, out.push_back(static_cast<char>((bits >> held) & 0xFF));
    }
    return out;
  }

  // Every buffer's bytes, under the rules tinygltf would apply through
  // gltf_document.h's callbacks. A meshopt fallback buffer has none.
  void read_buffers() {
    json& buffers = list("buffers");
    data_.resize(buffers.size());
    fallback_.assign(buffers.size(), false);
    fallback_length_.assign(buffers.size(), 0);
    for (std::size_t b = 0; b < buffers.size(); ++b) {
      const std::string place = at("buffers", b);
      const json& buffer = buffers[b];
      if (!buffer.is_object()) fail(place, "must be an object");
      const std::uint64_t length = count(buffer, "byteLength", place, kMaxInputBytes);
      if (const json* meshopt = extension(buffer, kMeshopt); meshopt && meshopt->is_object() && meshopt->value("fallback", false)) {
        fallback_[b] = true;
        fallback_length_[b] = length;
        continue;
      }
      const std::string uri = text(buffer, "uri", place, "");
      std::string bytes;
      if (uri.empty()) {
        if (b != 0 || glb_bin_.empty()) fail(place, "has no uri, and only the first buffer of a .glb may lie in its BIN chunk");
        bytes.assign(glb_bin_);
      } else if (uri.compare(0, 5, "data:") == 0) {
        const std::size_t comma = uri.find(";base64,");
        if (comma == std::string::npos) fail(place + ".uri", "is a data URI without base64 data");
        bytes = base64_decoded(uri.substr(comma + 8), place);
      } else {
        bytes = read_file(resolve_relative(file_, percent_decoded(uri)));
      }
      if (bytes.size() < length)
        fail(place, "declares " + std::to_string(length) + " bytes but holds " + std::to_string(bytes.size()));
      bytes.resize(length);
      data_[b] = std::move(bytes);
    }
  }

  // A view's bytes in the plain buffer: a compressed view's decoded, any
  // other's copied as they are.
  void place_view(std::size_t v, json& view) {
    const std::string place = at("bufferViews", v);
    if (!view.is_object()) fail(place, "must be an object");
    const json* meshopt = extension(view, kMeshopt);
    const std::uint64_t buffer = count(view, "buffer", place, data_.size() ? data_.size() - 1 : 0);
    if (buffer >= data_.size()) fail(place + ".buffer", "there are no buffers");
    const std::uint64_t offset = count(view, "byteOffset", place, kMaxInputBytes, 0);
    const std::uint64_t length = count(view, "byteLength", place, kMaxInputBytes);
    std::string bytes;
    if (meshopt) {
      if (offset + length > (fallback_[buffer] ? fallback_length_[buffer] : data_[buffer].size()))
        fail(place, "lies outside its buffer");
      bytes = decode_meshopt(place + ".extensions." + kMeshopt, *meshopt, length);
      erase_extension(view, kMeshopt);
      decoded_.insert(kMeshopt);
    } else {
      if (fallback_[buffer]) fail(place, "lies in a meshopt fallback buffer, which holds no data, but is not compressed");
      if (offset + length > data_[buffer].size()) fail(place, "lies outside its buffer");
      bytes = data_[buffer].substr(offset, length);
    }
    add_view_bytes(view, bytes);
  }

  void add_view_bytes(json& view, const std::string& bytes) {
    if (out_.bin.size() + bytes.size() + 4 > kMaxInputBytes)
      fail("", "decodes to more than " + std::to_string(kMaxInputBytes >> 20) + " MiB");
    view["buffer"] = 0;
    view["byteOffset"] = out_.start_part();
    view["byteLength"] = bytes.size();
    out_.bin += bytes;
  }

  std::string decode_meshopt(const std::string& place, const json& meshopt, std::uint64_t view_length) {
    if (!meshopt.is_object()) fail(place, "must be an object");
    const std::uint64_t buffer = count(meshopt, "buffer", place, data_.size() ? data_.size() - 1 : 0);
    if (buffer >= data_.size() || fallback_[buffer]) fail(place + ".buffer", "must be a buffer that holds data");
    const std::uint64_t offset = count(meshopt, "byteOffset", place, kMaxInputBytes, 0);
    const std::uint64_t length = count(meshopt, "byteLength", place, kMaxInputBytes);
    if (offset + length > data_[buffer].size()) fail(place, "lies outside its buffer");
    const std::uint64_t stride = count(meshopt, "byteStride", place, 256);
    const std::uint64_t elements = count(meshopt, "count", place, kMaxInputBytes);
    const std::string mode = text(meshopt, "mode", place, "");
    const std::string filter = text(meshopt, "filter", place, "NONE");
    if (elements * stride > view_length)
      fail(place, std::to_string(elements) + " elements of " + std::to_string(stride) + " bytes do not fit the " +
                      std::to_string(view_length) + " bytes of the view");
    // meshoptimizer's codecs give at most 64 bytes for every byte of a stream
    // (2 header bits per 16 bytes of a vertex byte channel; the index codecs
    // far less): a view claiming more would be allocated for nothing.
    if (view_length > 64 * length + 1024)
      fail(place, "declares " + std::to_string(view_length) + " bytes for a stream of " + std::to_string(length) +
                      ", more than meshopt decodes from it");
    const auto* source = reinterpret_cast<const unsigned char*>(data_[buffer].data() + offset);
    std::string out(view_length, '\0');
    int status = -1;
    if (mode == "ATTRIBUTES") {
      if (stride == 0 || stride % 4) fail(place + ".byteStride", "must be a multiple of 4 from 4 to 256 for ATTRIBUTES");
      status = meshopt_decodeVertexBuffer(out.data(), elements, stride, source, length);
    } else if (mode == "TRIANGLES" || mode == "INDICES") {
      if (stride != 2 && stride != 4) fail(place + ".byteStride", "must be 2 or 4 for " + mode);
      if (mode == "TRIANGLES" && elements % 3) fail(place + ".count", "must be a multiple of 3 for TRIANGLES");
      if (filter != "NONE") fail(place + ".filter", "must be NONE for " + mode);
      status = mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(out.data(), elements, stride, source, length)
                                   : meshopt_decodeIndexSequence(out.data(), elements, stride, source, length);
    } else {
      fail(place + ".mode", "\"" + mode + "\" is not ATTRIBUTES, TRIANGLES or INDICES");
    }
    if (status != 0) fail(place, "the meshopt " + mode + " stream is malformed (meshoptimizer refused it)");
    if (filter == "OCTAHEDRAL") {
      if (stride != 4 && stride != 8) fail(place + ".byteStride", "must be 4 or 8 for the OCTAHEDRAL filter");
      meshopt_decodeFilterOct(out.data(), elements, stride);
    } else if (filter == "QUATERNION") {
      if (stride != 8) fail(place + ".byteStride", "must be 8 for the QUATERNION filter");
      meshopt_decodeFilterQuat(out.data(), elements, stride);
    } else if (filter == "EXPONENTIAL") {
      meshopt_decodeFilterExp(out.data(), elements, stride);
    } else if (filter != "NONE") {
      fail(place + ".filter", "\"" + filter + "\" is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL");
    }
    return out;
  }

  // The accessor a primitive names under `key` of `object`, checked.
  json& accessor_of(const json& object, const char* key, const std::string& place) {
    json& accessors = list("accessors");
    const std::uint64_t index = count(object, key, place, accessors.size() ? accessors.size() - 1 : 0);
    if (index >= accessors.size() || !accessors[index].is_object()) fail(place + "." + key, "names no accessor");
    return accessors[index];
  }

  // Gives the accessor a new view holding `values` (element by element,
  // `width` each) in the component type it declares, with its min and max
  // made those of the values: the ones the file declares bound the data
  // before Draco quantized it.
  void fill_accessor(json& accessor, const std::string& place, const std::vector<double>& values, int width,
                     int target) {
    if (accessor.contains("bufferView")) fail(place, "already has data, yet a Draco primitive decodes into it");
    if (accessor.contains("sparse")) fail(place, "is sparse, which a Draco primitive's accessor cannot be");
    const std::size_t elements = values.size() / width;
    const std::uint64_t declared = count(accessor, "count", place, kMaxInputBytes);
    if (declared != elements)
      fail(place + ".count", "is " + std::to_string(declared) + ", but the Draco data holds " + std::to_string(elements));
    const int component = static_cast<int>(count(accessor, "componentType", place, 5126));
    const std::size_t size = static_cast<std::size_t>(gltf_component_size(component));
    if (size == 0) fail(place + ".componentType", std::to_string(component) + " is not a glTF component type");
    if (values.size() * size + out_.bin.size() + 4 > kMaxInputBytes)
      fail(place, "decodes to more than " + std::to_string(kMaxInputBytes >> 20) + " MiB");
    std::string bytes(values.size() * size, '\0');
    std::vector<double> lo(width, INFINITY), hi(width, -INFINITY);
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (!write_component(values[k], component, bytes.data() + k * size))
        fail(place, "the Draco value " + std::to_string(values[k]) + " does not fit its component type");
      lo[k % width] = std::min(lo[k % width], values[k]);
      hi[k % width] = std::max(hi[k % width], values[k]);
    }
    json view = {{"target", target}};
    add_view_bytes(view, bytes);
    list("bufferViews").push_back(view);
    accessor["bufferView"] = list("bufferViews").size() - 1;
    accessor.erase("byteOffset");
    if (accessor.contains("min") || accessor.contains("max")) {
      // Stored as float, the bounds must be the stored floats themselves.
      auto stored = [&](double v) { return component == 5126 ? json(double(static_cast<float>(v))) : json(v); };
      json min = json::array(), max = json::array();
      for (int c = 0; c < width; ++c) min.push_back(stored(lo[c])), max.push_back(stored(hi[c]));
      accessor["min"] = min, accessor["max"] = max;
    }
  }

  // A value into a component of the given type: a float, or an integer that fits.
  static bool write_component(double v, int component, char* p) {
    if (component == 5126) {
      const float f = static_cast<float>(v);
      std::memcpy(p, &f, 4);
      return true;
    }
    auto put = [&](auto typed, double lo, double hi) {
      if (!(v >= lo && v <= hi) || v != std::floor(v)) return false;
      typed = static_cast<decltype(typed)>(v);
      std::memcpy(p, &typed, sizeof typed);
      return true;
    };
    switch (component) {
      case 5120: return put(std::int8_t(), INT8_MIN, INT8_MAX);
      case 5121: return put(std::uint8_t(), 0, UINT8_MAX);
      case 5122: return put(std::int16_t(), INT16_MIN, INT16_MAX);
      case 5123: return put(std::uint16_t(), 0, UINT16_MAX);
      case 5125: return put(std::uint32_t(), 0, UINT32_MAX);
      default: return false;
    }
  }

  static int width_of(const std::string& type) {
    if (type == "SCALAR") return 1;
    if (type == "VEC2") return 2;
    if (type == "VEC3") return 3;
    if (type == "VEC4") return 4;
    return 0;
  }

  // One decoded attribute of a Draco primitive, before it is written.
  struct DecodedAttribute {
    std::string name;
    json* accessor;
    int width;
    bool real;
    std::vector<double> values;
  };

  void decode_draco(const std::string& place, json& primitive) {
    if (!primitive.is_object()) fail(place, "must be an object");
    const json* extension_ptr = extension(primitive, kDraco);
    if (!extension_ptr) return;
    const json draco = *extension_ptr;
    const std::string dplace = place + ".extensions." + kDraco;
    if (!draco.is_object() || !draco.contains("attributes") || !draco["attributes"].is_object())
      fail(dplace, "must hold bufferView and attributes");
    const std::uint64_t view_index = count(draco, "bufferView", dplace, kMaxInputBytes);
    json& views = list("bufferViews");
    if (view_index >= views.size()) fail(dplace + ".bufferView", "names no buffer view");
    // The views are already in the plain buffer, decoded if meshopt held them.
    const json& view = views[view_index];
    const std::string_view stream =
        std::string_view(out_.bin).substr(view["byteOffset"].get<std::size_t>(), view["byteLength"].get<std::size_t>());

    draco::DecoderBuffer buffer;
    buffer.Init(stream.data(), stream.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) fail(dplace, "the Draco stream is malformed: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();

    const int mode = primitive.contains("mode") && primitive["mode"].is_number_integer() ? primitive["mode"].get<int>() : 4;
    if (mode != 4) fail(place + ".mode", "a Draco primitive must be a list of triangles (mode 4)");
    if (!primitive.contains("indices")) fail(place, "a Draco primitive must have indices");
    if (!primitive.contains("attributes") || !primitive["attributes"].is_object()) fail(place, "has no attributes");
    const std::size_t faces = mesh->num_faces(), points = mesh->num_points();

    std::vector<DecodedAttribute> attributes;
    for (auto it = draco["attributes"].begin(); it != draco["attributes"].end(); ++it) {
      const std::string aplace = dplace + ".attributes." + it.key();
      if (!it.value().is_number_unsigned()) fail(aplace, "must be a Draco attribute id");
      const draco::PointAttribute* attribute = mesh->GetAttributeByUniqueId(it.value().get<std::uint32_t>());
      if (!attribute) fail(aplace, "the Draco stream has no attribute " + std::to_string(it.value().get<std::uint32_t>()));
      if (!primitive["attributes"].contains(it.key())) fail(aplace, "names an attribute the primitive does not have");
      json& accessor = accessor_of(primitive["attributes"], it.key().c_str(), place + ".attributes");
      const int width = width_of(text(accessor, "type", place + ".attributes." + it.key(), ""));
      const int components = attribute->num_components();
      if (width == 0 || width > components)
        fail(aplace, "the accessor's type does not match the Draco attribute's " + std::to_string(components) + " components");
      DecodedAttribute out{it.key(), &accessor, width, accessor.value("componentType", 0) == 5126, {}};
      if (points * width + out_.bin.size() / 4 > kMaxInputBytes / 4)
        fail(aplace, "decodes to more than " + std::to_string(kMaxInputBytes >> 20) + " MiB");
      out.values.resize(points * width);
      std::vector<double> reals(components);
      std::vector<std::int64_t> integers(components);
      for (std::size_t p = 0; p < points; ++p) {
        const draco::AttributeValueIndex value = attribute->mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
        const bool ok = out.real ? attribute->ConvertValue<double>(value, components, reals.data())
                                 : attribute->ConvertValue<std::int64_t>(value, components, integers.data());
        if (!ok) fail(aplace, "the Draco attribute cannot be read as the accessor's component type");
        for (int c = 0; c < width; ++c)
          out.values[p * width + c] = out.real ? reals[c] : static_cast<double>(integers[c]);
      }
      attributes.push_back(std::move(out));
    }
    renormalise_weights(attributes, points);

    std::vector<double> indices(3 * faces);
    for (std::size_t f = 0; f < faces; ++f)
      for (int k = 0; k < 3; ++k) indices[3 * f + k] = mesh->face(draco::FaceIndex(static_cast<std::uint32_t>(f)))[k].value();
    fill_accessor(accessor_of(primitive, "indices", place), place + ".indices", indices, 1, 34963);
    for (const DecodedAttribute& a : attributes)
      fill_accessor(*a.accessor, place + ".attributes." + a.name, a.values, a.width, 34962);
    erase_extension(primitive, kDraco);
    decoded_.insert(kDraco);
  }

  // Draco quantizes float weights one by one, so a vertex's no longer sum to
  // 1 exactly as the file's source did (glTF requires it): they are scaled
  // back to 1, over all of the primitive's float WEIGHTS_n sets together.
  static void renormalise_weights(std::vector<DecodedAttribute>& attributes, std::size_t points) {
    std::vector<DecodedAttribute*> sets;
    for (DecodedAttribute& a : attributes)
      if (a.real && a.name.compare(0, 8, "WEIGHTS_") == 0) sets.push_back(&a);
    for (std::size_t p = 0; p < points; ++p) {
      double sum = 0.0;
      for (const DecodedAttribute* set : sets)
        for (int c = 0; c < set->width; ++c) sum += set->values[p * set->width + c];
      if (!(sum > 0.0)) continue;
      for (DecodedAttribute* set : sets)
        for (int c = 0; c < set->width; ++c) set->values[p * set->width + c] /= sum;
    }
  }

  void drop_names(const char* key) {
    if (!doc_.contains(key) || !doc_[key].is_array()) return;
    json kept = json::array();
    for (const json& name : doc_[key])
      if (name != kMeshopt && name != kDraco) kept.push_back(name);
    if (kept.empty()) doc_.erase(key);
    else doc_[key] = kept;
  }

  const std::string& file_;
  std::string_view glb_bin_;
  json doc_;
  std::vector<std::string> data_;
  std::vector<bool> fallback_;
  std::vector<std::uint64_t> fallback_length_;  // the byteLength a fallback buffer declares
  std::set<std::string> decoded_;
  Output out_;
};

}  // namespace

bool uses_mesh_compression(std::string_view json) {
  return json.find(kMeshopt) != std::string_view::npos || json.find(kDraco) != std::string_view::npos;
}

PlainGltf decompress_gltf(const std::string& file, std::string_view json, std::string_view glb_bin) {
  try {
    return Decompressor(file, json, glb_bin).run();
  } catch (const nlohmann::json::exception& e) {
    throw Error(file, "", std::string("malformed glTF: ") + e.what());
  }
}

}  // namespace kinema
