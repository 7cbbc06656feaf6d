#include "kinema/runtime/material.h"

#include "kinema/runtime/error.h"

namespace kinema {

const std::vector<std::uint8_t>& Texture::rgba() const {
  std::lock_guard<std::mutex> lock(pixels_->mutex);
  if (pixels_->decode) {
    std::vector<std::uint8_t> decoded = pixels_->decode();
    if (decoded.size() != std::size_t(width) * std::size_t(height) * 4)
      throw Error("texture", "pixels", "the decoder gave " + std::to_string(decoded.size()) + " bytes for " +
                                           std::to_string(width) + "×" + std::to_string(height) + " pixels");
    pixels_->rgba = std::move(decoded);
    pixels_->decode = nullptr;
  }
  return pixels_->rgba;
}

void Texture::set_rgba(std::vector<std::uint8_t> rgba) {
  pixels_ = std::make_shared<Pixels>();
  pixels_->rgba = std::move(rgba);
}

void Texture::set_decoder(std::function<std::vector<std::uint8_t>()> decode) {
  pixels_ = std::make_shared<Pixels>();
  pixels_->decode = std::move(decode);
}

bool Texture::decoded() const {
  std::lock_guard<std::mutex> lock(pixels_->mutex);
  return !pixels_->decode;
}

}  // namespace kinema
