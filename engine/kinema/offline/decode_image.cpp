#include "kinema/offline/decode_image.h"

#include <stb_image.h>

#include <cstring>
#include <memory>

#include "kinema/runtime/error.h"

namespace kinema {

void read_image_header(const std::string& file, const std::string& place, const std::vector<unsigned char>& bytes,
                       std::size_t max_pixels, int& width, int& height) {
  if (bytes.empty()) throw Error(file, place, "has no image data (a missing file or an empty buffer view?)");
  if (bytes.size() > kMaxImageBytes)
    throw Error(file, place, std::to_string(bytes.size()) + " bytes of image, more than Kinema's " +
                                 std::to_string(kMaxImageBytes));
  const bool png = bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
  const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (!png && !jpeg) throw Error(file, place, "is neither a PNG nor a JPEG image");
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), size, &w, &h, &channels))
    throw Error(file, place, std::string("cannot be read: ") + stbi_failure_reason());
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
    throw Error(file, place, "is " + std::to_string(w) + "×" + std::to_string(h) + " pixels; each side must be 1 to " +
                                 std::to_string(kMaxImageSide));
  if (std::size_t(w) * std::size_t(h) > max_pixels)
    throw Error(file, place, "is " + std::to_string(w) + "×" + std::to_string(h) +
                                 " pixels, more than the " + std::to_string(max_pixels) + " left of the model's budget");
  width = w;
  height = h;
}

void decode_image(const std::string& file, const std::string& place, const std::vector<unsigned char>& bytes,
                  std::size_t max_pixels, int& width, int& height, std::vector<std::uint8_t>& rgba) {
  read_image_header(file, place, bytes, max_pixels, width, height);
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  const std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(bytes.data(), size, &w, &h, &channels, 4),
                                                         &stbi_image_free);
  if (!pixels) throw Error(file, place, std::string("cannot be decoded: ") + stbi_failure_reason());
  width = w;
  height = h;
  rgba.assign(pixels.get(), pixels.get() + std::size_t(w) * std::size_t(h) * 4);
}

}  // namespace kinema
