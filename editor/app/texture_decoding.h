#pragma once
// Decodes a model's textures on a worker thread, so that the editor draws its
// first frames (untextured) before a large image has decoded.
//
// Input: the model (kept alive by the decoding). Output, once finished():
// textures() — the model's textures with each one that failed to decode
// replaced by a plain white texel, so that indices stay valid — and the
// failures' messages (kinema::Error text naming the file and the image),
// taken once by take_errors(). Destroying it mid-way stops after the texture
// being decoded.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "kinema/runtime/model.h"

namespace kinema::editor {

class TextureDecoding {
 public:
  explicit TextureDecoding(std::shared_ptr<const Model> model);
  ~TextureDecoding();
  TextureDecoding(const TextureDecoding&) = delete;
  TextureDecoding& operator=(const TextureDecoding&) = delete;

  const std::shared_ptr<const Model>& model() const { return model_; }
  bool finished() const { return finished_.load(); }
  // Valid once finished().
  const std::vector<Texture>& textures() const { return textures_; }
  std::vector<std::string> take_errors();

 private:
  void run();
  std::shared_ptr<const Model> model_;
  std::vector<Texture> textures_;
  std::mutex mutex_;
  std::vector<std::string> errors_;
  std::atomic<bool> stop_{false}, finished_{false};
  std::thread worker_;
};

}  // namespace kinema::editor
