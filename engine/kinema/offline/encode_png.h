#pragma once
// PNG bytes of an 8-bit RGBA image, rows from the top (stb_image_write).
//
// Inputs:
//   width, height  the image's size in pixels, both ≥ 1
//   rgba           width·height·4 bytes
// Outputs:
//   the PNG file's bytes
// Throws kinema::Error("png", ...) when the size does not match or encoding fails.
#include <cstdint>
#include <string>
#include <vector>

namespace kinema {

std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgba);

}  // namespace kinema
