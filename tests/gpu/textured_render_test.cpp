// Rendering glTF materials on lavapipe with the validation layer on: a quad
// facing the camera shows its texture's colours at each texel, through the
// sRGB decode, the lighting in linear light and the sRGB encode that the
// shader documents; a base colour factor tints it; the clay toggle and weight
// colours still override it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/gltf_textured_quad.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/model_renderer.h"
#include "kinema/gpu/texture.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"
#include "validated_gpu_test.h"

namespace {

using namespace kinema;
using namespace kinema::gpu;

constexpr std::uint32_t kSize = 200;

double decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double encode(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

class TexturedRender : public kinema_test::ValidatedGpuTest {
 protected:
  Model load(const gltf_test::GltfFile& f, const std::string& name) {
    const std::string path = kinema_test::scratch_dir("textured_render_" + name) + "/quad.gltf";
    f.write_gltf(path);
    return load_gltf(path);
  }

  // Renders the quad head on (camera on +z) and returns the image with the camera used.
  Image render(const Model& model, RenderOptions options, Camera& camera) {
    ModelRenderer renderer(*context, model, kSize, kSize);
    Skeleton posed;
    Transforms T;
    pose_at(model, -1, 0.0, posed, T);
    options.framed = renderer.skinned_box(posed, T, SkinningMethod::Lbs);
    options.orbit.yaw_degrees = 0.0f;
    options.orbit.pitch_degrees = 0.0f;
    options.show_bones = options.show_grid = false;
    options.background = glm::vec4(0, 0, 0, 1);
    camera = renderer.camera(options);
    return renderer.render(posed, T, options);
  }
};

// The pixel under a world point, by the camera's matrices and Vulkan's viewport mapping.
const std::uint8_t* pixel_at(const Image& image, const Camera& camera, const glm::vec3& p) {
  const glm::vec4 clip = camera.view_projection() * glm::vec4(p, 1.0f);
  const float x = (clip.x / clip.w * 0.5f + 0.5f) * float(image.width);
  const float y = (clip.y / clip.w * 0.5f + 0.5f) * float(image.height);
  return &image.rgba[(std::size_t(y) * image.width + std::size_t(x)) * 4];
}

// What scene_textured.frag gives a surface facing the eye: the headlight sits
// half the eye distance above it, so |n · l| = 1 / √1.25.
double lighting() { return 0.3 + 0.7 / std::sqrt(1.25); }

// The centre of texel (i, j) on the quad: uv ((i + ½)/4, (j + ½)/4), uv (0,0) at (-1, 1).
glm::vec3 texel_centre(int i, int j) { return {-1.0f + 2.0f * (i + 0.5f) / 4.0f, 1.0f - 2.0f * (j + 0.5f) / 4.0f, 0.0f}; }

}  // namespace

TEST_F(TexturedRender, EachTexelShowsItsOwnColour) {
  const Model model = load(gltf_test::textured_quad(), "texels");
  Camera camera;
  const Image image = render(model, RenderOptions{}, camera);
  const std::vector<std::uint8_t> texels = gltf_test::quad_texels();
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const std::uint8_t* rendered = pixel_at(image, camera, texel_centre(i, j));
      for (int c = 0; c < 3; ++c) {
        const double expected = 255.0 * encode(decode(texels[(4 * j + i) * 4 + c] / 255.0) * lighting());
        EXPECT_NEAR(rendered[c], expected, 2.0) << "texel " << i << "," << j << " channel " << c;
      }
    }
}

TEST_F(TexturedRender, TheBaseColourFactorTintsTheTextureInLinearLight) {
  gltf_test::GltfFile f = gltf_test::textured_quad();
  f.doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 1.0, 0.25, 1.0};
  const Model model = load(f, "tinted");
  Camera camera;
  const Image image = render(model, RenderOptions{}, camera);
  const std::vector<std::uint8_t> texels = gltf_test::quad_texels();
  const double factor[3] = {0.5, 1.0, 0.25};
  for (const auto& [i, j] : {std::pair{0, 0}, std::pair{3, 1}, std::pair{2, 3}}) {
    const std::uint8_t* rendered = pixel_at(image, camera, texel_centre(i, j));
    for (int c = 0; c < 3; ++c) {
      const double expected = 255.0 * encode(factor[c] * decode(texels[(4 * j + i) * 4 + c] / 255.0) * lighting());
      EXPECT_NEAR(rendered[c], expected, 2.0) << "texel " << i << "," << j << " channel " << c;
    }
  }
}

TEST_F(TexturedRender, LinearFilteringWithMipmapsShowsTexelCentresExactly) {
  gltf_test::GltfFile f = gltf_test::textured_quad();
  f.doc["samplers"][0] = {{"magFilter", 9729}, {"minFilter", 9987}};
  const Model model = load(f, "linear");
  Camera camera;
  const Image image = render(model, RenderOptions{}, camera);
  const std::vector<std::uint8_t> texels = gltf_test::quad_texels();
  // Magnified about 40 times, the base level is sampled; at a texel's centre linear filtering is that texel.
  for (const auto& [i, j] : {std::pair{1, 1}, std::pair{2, 2}}) {
    const std::uint8_t* rendered = pixel_at(image, camera, texel_centre(i, j));
    for (int c = 0; c < 3; ++c) {
      const double expected = 255.0 * encode(decode(texels[(4 * j + i) * 4 + c] / 255.0) * lighting());
      EXPECT_NEAR(rendered[c], expected, 3.0) << "texel " << i << "," << j << " channel " << c;
    }
  }
}

TEST_F(TexturedRender, ClayAndWeightColoursStillOverrideTheMaterials) {
  const Model model = load(gltf_test::textured_quad(), "toggles");
  Camera camera;
  RenderOptions clay;
  clay.materials = false;
  const Image plain = render(model, clay, camera);
  // Texel (0, 0) is dark red-blue; the clay grey lit head on is about 0.72-0.78 × 0.93 in every channel.
  const std::uint8_t* p = pixel_at(plain, camera, texel_centre(0, 0));
  EXPECT_NEAR(p[0], 255 * 0.72 * lighting(), 3.0);
  EXPECT_NEAR(p[1], 255 * 0.74 * lighting(), 3.0);
  EXPECT_NEAR(p[2], 255 * 0.78 * lighting(), 3.0);
  RenderOptions weights;
  weights.weight_colours = true;
  const Image weighted = render(model, weights, camera);
  const glm::vec3 bone = bone_colour(0);  // every vertex weighs 1 on the quad's own bone
  const std::uint8_t* w = pixel_at(weighted, camera, texel_centre(0, 0));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(w[c], 255 * bone[c] * lighting(), 3.0) << c;
}

TEST(MipChain, EachLevelHalvesAndAveragesInLinearLight) {
  Texture texture;
  texture.width = 2;
  texture.height = 1;
  texture.set_rgba({255, 0, 0, 255, 0, 0, 0, 255});
  const std::vector<MipLevel> chain = mip_chain(texture);
  ASSERT_EQ(chain.size(), 2u);
  EXPECT_EQ(chain[1].width, 1u);
  EXPECT_EQ(chain[1].height, 1u);
  // Half of full red in linear light is sRGB 188, not 128.
  EXPECT_EQ(chain[1].rgba, std::vector<std::uint8_t>({188, 0, 0, 255}));
  texture.mipmaps = false;
  EXPECT_EQ(mip_chain(texture).size(), 1u);
}
