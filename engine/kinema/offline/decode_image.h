#pragma once
// Decodes a PNG or JPEG image (the two formats glTF 2.0 allows without an
// extension) into 8-bit RGBA with stb_image.
//
// Inputs:
//   file, place  where the bytes come from, for errors ("images[0]")
//   bytes        the encoded image
//   max_pixels   the most width·height may be (what is left of a budget)
// Outputs:
//   width, height  in pixels
//   rgba           width·height·4 bytes, rows from the top, channels as stored
//                  (colour stays sRGB-encoded); grey and RGB images get
//                  opaque alpha, 16-bit channels are reduced to 8
// Throws kinema::Error(file, place, problem) for: no bytes or more than
// kMaxImageBytes; bytes that are neither PNG nor JPEG; a width or height of 0
// or above kMaxImageSide, or width·height above max_pixels, read from the
// header before any pixel is allocated;
// and whatever stb_image refuses (its reason included).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace kinema {

constexpr int kMaxImageSide = 8192;
constexpr std::size_t kMaxImageBytes = std::size_t(256) << 20;

void decode_image(const std::string& file, const std::string& place, const std::vector<unsigned char>& bytes,
                  std::size_t max_pixels, int& width, int& height, std::vector<std::uint8_t>& rgba);

// The same checks on the header alone, which gives the size without decoding
// (no pixel is allocated); decode_image may still refuse what follows it.
void read_image_header(const std::string& file, const std::string& place, const std::vector<unsigned char>& bytes,
                       std::size_t max_pixels, int& width, int& height);

}  // namespace kinema
