#pragma once
// A textured glTF for the material tests, written by hand:
//   png_rgba         a PNG encoder of its own (stored deflate blocks, CRC-32,
//                    Adler-32), so the loader's decoder is checked against
//                    bytes it did not write
//   textured_quad    the square [-1, 1]² in the z = 0 plane facing +z, a rigid
//                    part (no skin), with TEXCOORD_0 putting uv (0, 0) at its
//                    top left corner (-1, 1, 0), one material with a base
//                    colour factor and a 4×4 texture of distinct colours
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/gltf_test_file.h"

namespace gltf_test {

inline std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char c : bytes) {
    crc ^= static_cast<unsigned char>(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

inline std::string big_endian(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xFF), char((v >> 8) & 0xFF), char(v & 0xFF)};
}

inline std::string png_chunk(const std::string& type, const std::string& data) {
  return big_endian(static_cast<std::uint32_t>(data.size())) + type + data + big_endian(crc32(type + data));
}

// An 8-bit RGBA PNG of the given pixels (rows from the top), uncompressed.
inline std::string png_rgba(std::uint32_t width, std::uint32_t height, const std::vector<std::uint8_t>& rgba) {
  std::string raw;
  for (std::uint32_t y = 0; y < height; ++y) {
    raw += '\0';  // filter: none
    raw.append(reinterpret_cast<const char*>(rgba.data()) + std::size_t(y) * width * 4, std::size_t(width) * 4);
  }
  std::string zlib = "\x78\x01";
  for (std::size_t at = 0; at < raw.size(); at += 65535) {  // stored blocks; raw has a byte per row at least
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    zlib += char(at + n >= raw.size() ? 1 : 0);  // the final block?
    zlib += {char(n & 0xFF), char(n >> 8), char(~n & 0xFF), char((~n >> 8) & 0xFF)};
    zlib += raw.substr(at, n);
  }
  std::uint32_t a = 1, b = 0;
  for (const char c : raw) a = (a + static_cast<unsigned char>(c)) % 65521, b = (b + a) % 65521;
  zlib += big_endian((b << 16) | a);
  const std::string header = big_endian(width) + big_endian(height) + std::string("\x08\x06\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", header) + png_chunk("IDAT", zlib) +
         png_chunk("IEND", "");
}

// The 4×4 texture: texel (column i, row j) is (60i + 15, 60j + 15, 200 - 40i, 255).
inline std::vector<std::uint8_t> quad_texels() {
  std::vector<std::uint8_t> rgba;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      rgba.insert(rgba.end(), {std::uint8_t(60 * i + 15), std::uint8_t(60 * j + 15), std::uint8_t(200 - 40 * i), 255});
  return rgba;
}

// The quad with its texture as a PNG in a buffer view, sampled NEAREST and
// CLAMP_TO_EDGE without mipmaps, and the base colour factor (1, 1, 1, 1).
inline GltfFile textured_quad() {
  GltfFile f;
  const std::vector<float> positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> uvs = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::vector<std::uint16_t> indices = {0, 1, 2, 0, 2, 3};
  json attributes = {{"POSITION", f.floats(positions, "VEC3", 3)},
                     {"NORMAL", f.floats(normals, "VEC3", 3)},
                     {"TEXCOORD_0", f.floats(uvs, "VEC2", 2)}};
  const int index = f.add_accessor(bytes_of(indices), kUnsignedShort, "SCALAR", indices.size());
  f.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", attributes}, {"indices", index}, {"material", 0}}})}}});
  f.doc["nodes"] = json::array({{{"name", "quad"}, {"mesh", 0}}});
  f.doc["scenes"] = json::array({{{"nodes", {0}}}});
  f.doc["materials"] = json::array(
      {{{"name", "painted"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"baseColorTexture", {{"index", 0}}}}}}});
  f.doc["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}});
  f.doc["textures"] = json::array({{{"sampler", 0}, {"source", 0}}});
  f.doc["images"] = json::array({{{"bufferView", f.add_view(png_rgba(4, 4, quad_texels()))}, {"mimeType", "image/png"}}});
  return f;
}

}  // namespace gltf_test
