#pragma once
// What a surface looks like: glTF's base colour, as a factor and as a texture
// read through TEXCOORD_0 with its sampler's wrap and filter modes. Loaders
// fill it (offline/load_gltf.h); the renderer draws it (gpu/scene_renderer.h).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace kinema {

enum class TextureWrap { Repeat, MirroredRepeat, ClampToEdge };
enum class TextureFilter { Nearest, Linear };

// An image with the sampler a glTF texture pairs it with.
//
// Its pixels are decoded when something first asks for them (rgba()), not
// when the file loads: a loader reads the image's header (its size, checked
// against the limits) and hands over a decoder of the file's bytes. So the
// commands that never draw (info, pose, ik, tips, export of a glTF source)
// never decode; the Fox's PNG was 66 of its 67 ms of loading.
struct Texture {
  int width = 0, height = 0;
  TextureWrap wrap_s = TextureWrap::Repeat, wrap_t = TextureWrap::Repeat;
  TextureFilter mag_filter = TextureFilter::Linear, min_filter = TextureFilter::Linear;
  // Mipmaps: none (sample level 0 only), or between levels by this filter.
  bool mipmaps = true;
  TextureFilter mipmap_filter = TextureFilter::Linear;

  // width·height·4 bytes, sRGB-encoded colour, rows from the top (uv (0,0)).
  // The first call runs the decoder, once for this texture and its copies
  // (also from several threads at once); when it throws (a kinema::Error
  // naming the file and the image), the error reaches the caller and the
  // next call tries again.
  const std::vector<std::uint8_t>& rgba() const;
  // Pixels made in code (or changed): this texture's own from now on.
  void set_rgba(std::vector<std::uint8_t> rgba);
  // A decoder of the file's image, run by the first rgba(); it must return
  // width·height·4 bytes.
  void set_decoder(std::function<std::vector<std::uint8_t>()> decode);
  // True once the pixels are there (made in code, or decoded).
  bool decoded() const;

 private:
  struct Pixels {
    std::mutex mutex;
    std::function<std::vector<std::uint8_t>()> decode;  // empty once run
    std::vector<std::uint8_t> rgba;
  };
  std::shared_ptr<Pixels> pixels_ = std::make_shared<Pixels>();
};

struct Material {
  std::string name;
  Eigen::Vector4d base_colour = Eigen::Vector4d::Ones();  // linear RGBA factor
  int base_colour_texture = -1;                           // index into Model::textures, -1 for none
  // glTF's metallic and roughness factors: drawn as base colour alone, but
  // kept so that an export gives the material back as it came.
  double metallic = 1.0, roughness = 1.0;
};

}  // namespace kinema
