#pragma once
// What a surface looks like: glTF's base colour, as a factor and as a texture
// read through TEXCOORD_0 with its sampler's wrap and filter modes. Loaders
// fill it (offline/load_gltf.h); the renderer draws it (gpu/scene_renderer.h).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace kinema {

enum class TextureWrap { Repeat, MirroredRepeat, ClampToEdge };
enum class TextureFilter { Nearest, Linear };

// A decoded image with the sampler a glTF texture pairs it with.
struct Texture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width·height·4 bytes, sRGB-encoded colour, rows from the top (uv (0,0))
  TextureWrap wrap_s = TextureWrap::Repeat, wrap_t = TextureWrap::Repeat;
  TextureFilter mag_filter = TextureFilter::Linear, min_filter = TextureFilter::Linear;
  // Mipmaps: none (sample level 0 only), or between levels by this filter.
  bool mipmaps = true;
  TextureFilter mipmap_filter = TextureFilter::Linear;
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
