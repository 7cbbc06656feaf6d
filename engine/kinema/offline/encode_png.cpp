#include "kinema/offline/encode_png.h"

#include <stb_image_write.h>

#include "kinema/runtime/error.h"

namespace kinema {

std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgba) {
  if (width < 1 || height < 1 || rgba.size() != std::size_t(width) * std::size_t(height) * 4)
    throw Error("png", "", "the image's pixels do not match its size " + std::to_string(width) + "×" + std::to_string(height));
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, width, height, 4, rgba.data(), width * 4))
    throw Error("png", "", "the image could not be encoded");
  return bytes;
}

}  // namespace kinema
