// Headless rendering on lavapipe with the validation layer on: image size,
// silhouettes against an independent CPU rasterisation of the reference-skinned
// mesh, animation, toggles, overlays, PNG output and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "kinema/gpu/context.h"
#include "kinema/gpu/model_renderer.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"
#include "validated_gpu_test.h"

namespace {

using namespace kinema;
using namespace kinema::gpu;

constexpr std::uint32_t kWidth = 160, kHeight = 120;

using SceneRendererTest = kinema_test::ValidatedGpuTest;

std::string default_figure() { return kinema_test::source_path("assets/default/figure.json"); }

#define REQUIRE_DEFAULT_FIGURE()                                               \
  if (!std::filesystem::exists(default_figure())) {                            \
    if (kinema_test::in_ci()) FAIL() << "missing " << default_figure();        \
    GTEST_SKIP() << default_figure() << " is not generated yet";               \
  }

// Pixels that differ from a black background.
std::vector<bool> foreground(const Image& image) {
  std::vector<bool> mask(std::size_t(image.width) * image.height);
  for (std::size_t p = 0; p < mask.size(); ++p)
    mask[p] = image.rgba[4 * p] > 3 || image.rgba[4 * p + 1] > 3 || image.rgba[4 * p + 2] > 3;
  return mask;
}

std::size_t count(const std::vector<bool>& mask) { return std::size_t(std::count(mask.begin(), mask.end(), true)); }

std::size_t differing_pixels(const Image& a, const Image& b) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < a.rgba.size(); p += 4)
    n += a.rgba[p] != b.rgba[p] || a.rgba[p + 1] != b.rgba[p + 1] || a.rgba[p + 2] != b.rgba[p + 2];
  return n;
}

RenderOptions mesh_only(const Box& box) {
  RenderOptions options;
  options.framed = box;
  options.show_bones = false;
  options.show_grid = false;
  options.background = glm::vec4(0, 0, 0, 1);
  return options;
}

// Coverage of pixel centres by the triangles, projected with the same camera
// matrices and the Vulkan viewport mapping (either winding counts).
std::vector<bool> cpu_silhouette(const Eigen::MatrixXd& U, const Eigen::MatrixXi& F, const Camera& camera,
                                 std::uint32_t width, std::uint32_t height) {
  const glm::mat4 M = camera.view_projection();
  std::vector<glm::vec2> screen(U.rows());
  for (Eigen::Index j = 0; j < U.rows(); ++j) {
    const glm::vec4 clip = M * glm::vec4(float(U(j, 0)), float(U(j, 1)), float(U(j, 2)), 1.0f);
    screen[j] = glm::vec2((clip.x / clip.w + 1.0f) * 0.5f * width, (clip.y / clip.w + 1.0f) * 0.5f * height);
  }
  std::vector<bool> mask(std::size_t(width) * height, false);
  auto edge = [](glm::vec2 a, glm::vec2 b, glm::vec2 p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const glm::vec2 a = screen[F(f, 0)], b = screen[F(f, 1)], c = screen[F(f, 2)];
    const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(int(width) - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(int(height) - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const glm::vec2 p(x + 0.5f, y + 0.5f);
        const float e0 = edge(a, b, p), e1 = edge(b, c, p), e2 = edge(c, a, p);
        if ((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0)) mask[std::size_t(y) * width + x] = true;
      }
  }
  return mask;
}

double iou(const std::vector<bool>& a, const std::vector<bool>& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    both += a[p] && b[p];
    either += a[p] || b[p];
  }
  return either ? double(both) / double(either) : 0.0;
}

void expect_silhouette_matches(Context& context, const std::string& path, double t, SkinningMethod method) {
  const Model model = load_model(path);
  Skeleton posed;
  Transforms T;
  pose_at(model, model.clips.empty() ? -1 : 0, t, posed, T);
  ModelRenderer renderer(context, model, kWidth, kHeight);
  RenderOptions options = mesh_only(renderer.skinned_box(posed, T, method));
  options.method = method;
  options.orbit.yaw_degrees = 50.0f;
  const Image image = renderer.render(posed, T, options);
  Eigen::MatrixXd U, NU;
  skin_reference(method, model.skin, model.V, model.N, T, U, NU);
  const std::vector<bool> cpu = cpu_silhouette(U, model.F, renderer.camera(options), kWidth, kHeight);
  const std::vector<bool> gpu = foreground(image);
  ASSERT_GT(count(cpu), kWidth * kHeight / 50) << "the model should cover a fair part of the image";
  EXPECT_GE(iou(cpu, gpu), 0.95) << path;
}

TEST_F(SceneRendererTest, ImageHasTheRequestedSize) {
  REQUIRE_DEFAULT_FIGURE();
  const Model model = load_model(default_figure());
  ModelRenderer renderer(*context, model, 123, 45);
  Skeleton posed;
  Transforms T;
  pose_at(model, -1, 0.0, posed, T);
  RenderOptions options;
  options.framed = renderer.skinned_box(posed, T, SkinningMethod::Lbs);
  const Image image = renderer.render(posed, T, options);
  EXPECT_EQ(image.width, 123u);
  EXPECT_EQ(image.height, 45u);
  EXPECT_EQ(image.rgba.size(), 123u * 45u * 4u);
}

TEST_F(SceneRendererTest, ForegroundCoversAPlausiblePartOfTheImage) {
  REQUIRE_DEFAULT_FIGURE();
  const Model model = load_model(default_figure());
  ModelRenderer renderer(*context, model, kWidth, kHeight);
  Skeleton posed;
  Transforms T;
  pose_at(model, -1, 0.0, posed, T);
  const Image image = renderer.render(posed, T, mesh_only(renderer.skinned_box(posed, T, SkinningMethod::Lbs)));
  const double fraction = double(count(foreground(image))) / (kWidth * kHeight);
  EXPECT_GT(fraction, 0.03);
  EXPECT_LT(fraction, 0.8);
  // The corners are background: the camera frames the model with a margin.
  EXPECT_FALSE(foreground(image)[0]);
  EXPECT_FALSE(foreground(image)[kWidth * kHeight - 1]);
}

TEST_F(SceneRendererTest, SilhouetteOfTheDefaultFigureMatchesACpuProjection) {
  REQUIRE_DEFAULT_FIGURE();
  expect_silhouette_matches(*context, default_figure(), 0.5, SkinningMethod::Lbs);
}

TEST_F(SceneRendererTest, SilhouetteOfTheRobotArmMatchesACpuProjectionWithDqs) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  expect_silhouette_matches(*context, path, 2.0, SkinningMethod::Dqs);
}

TEST_F(SceneRendererTest, SilhouetteOfTheFoxMatchesACpuProjection) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  expect_silhouette_matches(*context, path, 0.4, SkinningMethod::Lbs);
}

TEST_F(SceneRendererTest, TwoTimesOfAnAnimationDiffer) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const Model model = load_model(path);
  ModelRenderer renderer(*context, model, kWidth, kHeight);
  Skeleton posed0, posed1;
  Transforms T0, T1;
  pose_at(model, 0, 0.0, posed0, T0);
  pose_at(model, 0, 3.0, posed1, T1);
  RenderOptions options;
  options.framed = renderer.skinned_box(posed0, T0, SkinningMethod::Lbs);
  options.framed.extend(renderer.skinned_box(posed1, T1, SkinningMethod::Lbs));
  const Image a = renderer.render(posed0, T0, options), b = renderer.render(posed1, T1, options);
  EXPECT_GT(differing_pixels(a, b), kWidth * kHeight / 100);
}

class FigureScene : public SceneRendererTest {
 protected:
  void SetUp() override {
    SceneRendererTest::SetUp();
    if (!std::filesystem::exists(default_figure())) {
      if (kinema_test::in_ci()) FAIL() << "missing " << default_figure();
      GTEST_SKIP() << default_figure() << " is not generated yet";
    }
    model = std::make_unique<Model>(load_model(default_figure()));
    renderer = std::make_unique<ModelRenderer>(*context, *model, kWidth, kHeight);
    pose_at(*model, -1, 0.0, posed, T);
    options = mesh_only(renderer->skinned_box(posed, T, SkinningMethod::Lbs));
  }
  void TearDown() override {
    renderer.reset();
    SceneRendererTest::TearDown();
  }
  std::unique_ptr<Model> model;
  std::unique_ptr<ModelRenderer> renderer;
  Skeleton posed;
  Transforms T;
  RenderOptions options;
};

TEST_F(FigureScene, BonesAloneAreDrawn) {
  options.show_mesh = false;
  options.show_bones = true;
  EXPECT_GT(count(foreground(renderer->render(posed, T, options))), 50u);
}

TEST_F(FigureScene, BonesShowThroughTheMesh) {
  const Image mesh = renderer->render(posed, T, options);
  options.show_bones = true;
  const Image both = renderer->render(posed, T, options);
  // The figure's bones run inside its mesh: only drawn over it can they change the image.
  EXPECT_GT(differing_pixels(mesh, both), 50u);
  EXPECT_EQ(count(foreground(mesh)), count(foreground(both))) << "the bones lie within the silhouette";
}

TEST_F(FigureScene, SelectedBoneIsHighlighted) {
  options.show_mesh = false;
  options.show_bones = true;
  const Image plain = renderer->render(posed, T, options);
  // The longest bone, so that it shows at this small size.
  int longest = 0;
  for (int i = 0; i < int(posed.size()); ++i)
    if (posed[i].length > posed[longest].length) longest = i;
  options.selected_bone = longest;
  const Image selected = renderer->render(posed, T, options);
  EXPECT_GT(differing_pixels(plain, selected), 5u);
}

TEST_F(FigureScene, GridAloneIsDrawnBelowTheModel) {
  options.show_mesh = false;
  options.show_grid = true;
  const std::vector<bool> mask = foreground(renderer->render(posed, T, options));
  std::size_t top = 0, bottom = 0;
  for (std::size_t p = 0; p < mask.size(); ++p) (p / kWidth < kHeight / 2 ? top : bottom) += mask[p];
  EXPECT_GT(bottom, 100u);
  EXPECT_GT(bottom, top) << "seen from above, the ground lies in the lower half";
}

TEST_F(FigureScene, WeightColouringChangesTheMeshColours) {
  const Image plain = renderer->render(posed, T, options);
  options.weight_colours = true;
  const Image weighted = renderer->render(posed, T, options);
  EXPECT_GT(differing_pixels(plain, weighted), count(foreground(plain)) / 2);
}

// Pixels brighter than the wireframe's dark edge colour can be: lit surface.
std::size_t bright_pixels(const Image& image) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < image.rgba.size(); p += 4)
    n += image.rgba[p] > 60 || image.rgba[p + 1] > 60 || image.rgba[p + 2] > 60;
  return n;
}

TEST_F(FigureScene, WireframeDrawsEdgesInsteadOfTheSurface) {
  const Image solid = renderer->render(posed, T, options);
  options.wireframe = true;
  const Image wire = renderer->render(posed, T, options);
  EXPECT_GT(bright_pixels(solid), 500u);
  EXPECT_GT(count(foreground(wire)), 500u);
  EXPECT_EQ(bright_pixels(wire), 0u);
}

TEST(SceneRendererFallback, WireframeWithoutFillModeNonSolidDrawsTheEdgesAsLines) {
  REQUIRE_DEFAULT_FIGURE();
  ContextOptions context_options;
  context_options.validation = true;
  context_options.basic_features = true;
  std::shared_ptr<const std::atomic<int>> counter;
  {
    Context context(context_options);
    counter = context.validation_counter();
    const Model model = load_model(default_figure());
    ModelRenderer renderer(context, model, kWidth, kHeight);
    Skeleton posed;
    Transforms T;
    pose_at(model, -1, 0.0, posed, T);
    RenderOptions options = mesh_only(renderer.skinned_box(posed, T, SkinningMethod::Lbs));
    const Image solid = renderer.render(posed, T, options);
    options.wireframe = true;
    const Image wire = renderer.render(posed, T, options);
    EXPECT_GT(count(foreground(wire)), 500u);
    EXPECT_EQ(bright_pixels(wire), 0u);
    EXPECT_GT(differing_pixels(solid, wire), 500u);
  }
  EXPECT_EQ(*counter, 0);
}

TEST_F(SceneRendererTest, OverlayLinesAndMarkersAreDrawnWhereTheyProject) {
  OffscreenTarget target(*context, kWidth, kHeight);
  SceneRenderer scene(*context, target.render_pass(), 0);
  SceneView view;
  view.camera = frame_bounding_box(glm::vec3(-1), glm::vec3(1), Orbit{}, float(kWidth) / kHeight);
  view.show_grid = false;
  view.markers.push_back({glm::vec3(0.5f, 0.2f, 0.0f), 0.1f, glm::vec4(0, 1, 0, 1)});
  view.lines.push_back({glm::vec3(-1, -0.5f, 0), glm::vec3(1, -0.5f, 0), glm::vec4(1, 0, 0, 1)});
  scene.prepare(0, view);
  context->submit_and_wait([&](VkCommandBuffer cmd) {
    target.begin(cmd, glm::vec4(0, 0, 0, 1));
    scene.record(cmd, 0, target.extent());
    target.end(cmd);
  });
  const Image image = target.read_back();
  auto pixel_of = [&](glm::vec3 p) {
    const glm::vec4 clip = view.camera.view_projection() * glm::vec4(p, 1.0f);
    const int x = int((clip.x / clip.w + 1) * 0.5f * kWidth), y = int((clip.y / clip.w + 1) * 0.5f * kHeight);
    return &image.rgba[(std::size_t(y) * kWidth + x) * 4];
  };
  const std::uint8_t* marker = pixel_of(glm::vec3(0.5f, 0.2f, 0.0f));
  EXPECT_GT(marker[1], 60);  // green, lit
  EXPECT_LT(marker[0], 10);
  std::size_t red = 0;
  for (std::size_t p = 0; p < image.rgba.size(); p += 4) red += image.rgba[p] > 200 && image.rgba[p + 1] < 20;
  EXPECT_GT(red, kWidth / 3) << "the red line should cross a good part of the image";
}

TEST_F(SceneRendererTest, PngIsWrittenWithTheImageSize) {
  Image image;
  image.width = 7;
  image.height = 5;
  image.rgba.assign(7 * 5 * 4, 200);
  const std::string path = kinema_test::scratch_dir("scene_renderer_png") + "/out.png";
  write_png(path, image);
  const std::string bytes = read_file(path);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // IHDR: big-endian width then height at bytes 16 and 20.
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  EXPECT_EQ(be32(16), 7u);
  EXPECT_EQ(be32(20), 5u);
}

TEST_F(SceneRendererTest, RejectsAnEmptyTarget) {
  EXPECT_THROW(OffscreenTarget(*context, 0, 10), kinema::Error);
}

TEST_F(SceneRendererTest, RejectsAFaceIndexBeyondTheMesh) {
  CompactSkin skin;
  skin.influences = 1;
  skin.set_bones({0, 0, 0});
  skin.weights = {1, 1, 1};
  const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(3, 3);
  GpuSkinner skinner(*context);
  skinner.upload(skin, V, V, 1);
  OffscreenTarget target(*context, 8, 8);
  SceneRenderer scene(*context, target.render_pass(), 0);
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 3;
  try {
    scene.set_mesh(skinner, F, skin);
    ADD_FAILURE() << "no error";
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex index 3"), std::string::npos) << e.what();
  }
}

}  // namespace
