#include "editor/app/texture_decoding.h"

#include "kinema/runtime/error.h"

namespace kinema::editor {

TextureDecoding::TextureDecoding(std::shared_ptr<const Model> model)
    : model_(std::move(model)), textures_(model_->textures) {
  worker_ = std::thread([this] { run(); });
}

TextureDecoding::~TextureDecoding() {
  stop_ = true;
  worker_.join();
}

void TextureDecoding::run() {
  for (std::size_t t = 0; t < textures_.size() && !stop_; ++t) {
    try {
      textures_[t].rgba();
    } catch (const Error& e) {
      Texture plain;
      plain.width = plain.height = 1;
      plain.set_rgba({255, 255, 255, 255});
      plain.mipmaps = false;
      textures_[t] = plain;
      std::lock_guard<std::mutex> lock(mutex_);
      errors_.push_back(std::string(e.what()) + " (drawn without it)");
    }
  }
  finished_ = true;
}

std::vector<std::string> TextureDecoding::take_errors() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> taken;
  taken.swap(errors_);
  return taken;
}

}  // namespace kinema::editor
