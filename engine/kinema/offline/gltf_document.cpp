#include "kinema/offline/gltf_document.h"

#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kinema/offline/file_io.h"
#include "kinema/offline/export_gltf_parts.h"
#include "kinema/offline/gltf_decompress.h"
#include "kinema/offline/json_limits.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

// What tinygltf's file-system callbacks share: the glTF file, and the first
// external reference refused (the callbacks cannot throw through tinygltf).
struct FileAccess {
  std::string file;
  std::string refused_uri, refusal;

  // The path of a URI named by the file, or "" (and the refusal noted).
  std::string resolve(const std::string& uri) {
    try {
      return resolve_relative(file, uri);
    } catch (const Error& e) {
      if (refusal.empty()) refused_uri = uri, refusal = e.problem();
      return "";
    }
  }
};

// tinygltf is given an empty base folder, so it hands the callbacks each URI as
// the file wrote it (or with "./" in front, its second guess).
bool file_exists(const std::string& uri, void* user) {
  FileAccess& access = *static_cast<FileAccess*>(user);
  const std::string path = access.resolve(uri);
  std::error_code ec;
  return !path.empty() && std::filesystem::is_regular_file(path, ec);
}

std::string expand_file_path(const std::string& uri, void*) { return uri; }

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& uri, void* user) {
  FileAccess& access = *static_cast<FileAccess*>(user);
  const std::string path = access.resolve(uri);
  if (path.empty()) return false;
  try {
    const std::string bytes = read_file(path);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const Error& e) {
    if (err) *err += e.what();
    return false;
  }
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "Kinema does not write files while loading";
  return false;
}

// Keeps image bytes as they are (image.as_is): load_gltf decodes only the
// images a material draws, with its own size checks (decode_image.h).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->as_is = true;
  image->image.assign(bytes, bytes + size);
  return true;
}

std::uint32_t word(const std::string& bytes, std::size_t offset) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + offset, 4);  // GLB is little-endian, like every target machine
  return v;
}

// The GLB container per the glTF 2.0 specification, section 4.4: a 12-byte
// header, a JSON chunk, an optional BIN chunk, each with an 8-byte header.
void check_glb_layout(const std::string& path, const std::string& bytes) {
  const std::size_t size = bytes.size();
  if (size < 20) throw Error(path, "GLB header", "file is " + std::to_string(size) + " bytes, too short for a GLB header");
  if (word(bytes, 4) != 2)
    throw Error(path, "GLB header", "container version " + std::to_string(word(bytes, 4)) + " is not 2");
  const std::uint64_t length = word(bytes, 8);
  if (length != size)
    throw Error(path, "GLB header", "declares " + std::to_string(length) + " bytes but the file has " +
                                        std::to_string(size) + (length > size ? " (truncated?)" : ""));
  const std::uint64_t json_end = 20ull + word(bytes, 12);
  if (word(bytes, 16) != 0x4E4F534Au) throw Error(path, "GLB chunk 0", "is not the JSON chunk");
  if (json_end > length) throw Error(path, "GLB chunk 0", "JSON chunk runs past the end of the file (truncated?)");
  if (json_end == length) return;
  if (json_end + 8 > length) throw Error(path, "GLB chunk 1", "chunk header runs past the end of the file (truncated?)");
  if (word(bytes, json_end + 4) != 0x004E4942u) throw Error(path, "GLB chunk 1", "is not the BIN chunk");
  if (json_end + 8 + word(bytes, json_end) > length)
    throw Error(path, "GLB chunk 1", "BIN chunk runs past the end of the file (truncated?)");
}

// A .gltf is JSON text, its buffers (if embedded) in base64: capped like the
// other JSON readers, so a file of one endless line is refused before it is
// read. A .glb carries its buffers raw and may be as large as read_file allows.
constexpr std::size_t kMaxGltfTextBytes = std::size_t(256) << 20;

bool has_glb_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && std::memcmp(magic, "glTF", 4) == 0;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// tinygltf hands an image's buffer view to the image callback without
// checking that the view lies inside its buffer, so a file whose view runs
// past it would be read out of bounds: such views are refused first. (The
// loader's accessors check their own views, gltf_accessor.h.)
void check_image_views(const std::string& path, std::string_view json_text) {
  if (json_text.find("\"images\"") == std::string_view::npos) return;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception&) {
    return;  // tinygltf says what is wrong with it
  }
  auto unsigned_at = [](const nlohmann::json& object, const char* key, long long fallback) -> long long {
    if (!object.is_object() || !object.contains(key)) return fallback;
    return object[key].is_number_integer() ? object[key].get<long long>() : -1;
  };
  if (!doc.is_object() || !doc.contains("images") || !doc["images"].is_array()) return;
  const nlohmann::json& images = doc["images"];
  const nlohmann::json views = doc.value("bufferViews", nlohmann::json::array());
  const nlohmann::json buffers = doc.value("buffers", nlohmann::json::array());
  for (std::size_t i = 0; i < images.size(); ++i) {
    const long long v = unsigned_at(images[i], "bufferView", -2);
    if (v == -2) continue;
    const std::string place = "images[" + std::to_string(i) + "].bufferView";
    if (v < 0 || !views.is_array() || v >= static_cast<long long>(views.size()))
      throw Error(path, place, "names no buffer view");
    const nlohmann::json& view = views[v];
    const long long b = unsigned_at(view, "buffer", -1), offset = unsigned_at(view, "byteOffset", 0),
                    length = unsigned_at(view, "byteLength", -1);
    const long long size = b >= 0 && buffers.is_array() && b < static_cast<long long>(buffers.size())
                               ? unsigned_at(buffers[b], "byteLength", -1)
                               : -1;
    if (size < 0 || offset < 0 || length < 0 || offset > size || length > size - offset)
      throw Error(path, "bufferViews[" + std::to_string(v) + "]", "lies outside its buffer (read as " + place + ")");
  }
}

// The file's bytes and, within them, its JSON, both checked.
struct GltfBytes {
  std::string bytes;
  bool binary = false;
  std::string_view json;
  std::vector<std::string> decoded;  // mesh compression extensions decoded
};

// The checks on a file's bytes (read from `path`, or made for it in memory).
GltfBytes checked_gltf_bytes(const std::string& path, std::string bytes) {
  GltfBytes out;
  out.bytes = std::move(bytes);
  out.binary = out.bytes.size() >= 4 && out.bytes.compare(0, 4, "glTF") == 0;
  if (out.binary) check_glb_layout(path, out.bytes);
  out.json = out.binary ? std::string_view(out.bytes).substr(20, word(out.bytes, 12)) : std::string_view(out.bytes);
  // tinygltf copies "extras" and "extensions" recursively (json_limits.h).
  check_json_limits(path, out.json);
  check_image_views(path, out.json);
  if (uses_mesh_compression(out.json)) {
    const std::string_view bin = out.binary && out.bytes.size() > 28 + out.json.size()
                                     ? std::string_view(out.bytes).substr(28 + out.json.size(), word(out.bytes, 20 + out.json.size()))
                                     : std::string_view();
    PlainGltf plain = decompress_gltf(path, out.json, bin);
    out.bytes = gltf_export::glb(std::move(plain.json), std::move(plain.bin));
    out.binary = true;
    out.json = std::string_view(out.bytes).substr(20, word(out.bytes, 12));
    out.decoded = std::move(plain.decoded);
  }
  return out;
}

GltfBytes read_gltf_bytes(const std::string& path) {
  return checked_gltf_bytes(path, read_file(path, has_glb_magic(path) ? kMaxInputBytes : kMaxGltfTextBytes));
}

tinygltf::Model parse_checked(const std::string& path, const GltfBytes& file, std::vector<std::string>* decoded,
                              std::string* json_text) {
  if (decoded) *decoded = file.decoded;
  if (json_text) *json_text = std::string(file.json);
  const std::string& bytes = file.bytes;
  const bool binary = file.binary;

  FileAccess access{path, "", ""};
  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks({&file_exists, &expand_file_path, &read_whole_file, &refuse_write, &access});
  parser.SetImageLoader(&keep_image_bytes, nullptr);

  tinygltf::Model gltf;
  std::string err, warn;
  bool ok = false;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const auto size = static_cast<unsigned int>(bytes.size());  // read_file's limit keeps it below 4 GiB
  try {
    ok = binary ? parser.LoadBinaryFromMemory(&gltf, &err, &warn, data, size, "")
                : parser.LoadASCIIFromString(&gltf, &err, &warn, bytes.data(), size, "");
  } catch (const std::exception& e) {
    // tinygltf's JSON layer may throw on input it did not expect.
    throw Error(path, "", std::string("not valid glTF: ") + e.what());
  }
  if (!access.refusal.empty()) throw Error(path, "uri \"" + access.refused_uri + "\"", access.refusal);
  if (!ok) {
    std::string problem = "not valid glTF: " + trimmed(err);
    if (!trimmed(warn).empty()) problem += " (warnings: " + trimmed(warn) + ")";
    throw Error(path, "", problem);
  }
  return gltf;
}

}  // namespace

tinygltf::Model parse_gltf_document(const std::string& path, std::vector<std::string>* decoded, std::string* json_text) {
  return parse_checked(path, read_gltf_bytes(path), decoded, json_text);
}

tinygltf::Model parse_gltf_glb(const std::string& path, std::string glb) {
  return parse_checked(path, checked_gltf_bytes(path, std::move(glb)), nullptr, nullptr);
}

}  // namespace kinema
