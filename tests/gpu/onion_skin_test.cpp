// Onion skins on lavapipe with the validation layer on: each ghost's skinner
// gives the CPU reference skinning of the document at the ghost's time, and
// ghosts drawn by the scene renderer tint the image, warm before the playhead
// and cool after it.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "kinema/document/onion_skins.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/gpu/offscreen_target.h"
#include "kinema/gpu/scene_renderer.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"
#include "validated_gpu_test.h"

namespace {

using namespace kinema;
using namespace kinema::gpu;

constexpr std::uint32_t kWidth = 160, kHeight = 120;

class OnionSkinTest : public kinema_test::ValidatedGpuTest {
 protected:
  void SetUp() override {
    const std::string figure = kinema_test::source_path("assets/default/figure.json");
    if (!std::filesystem::exists(figure)) {
      if (kinema_test::in_ci()) FAIL() << "missing " << figure;
      GTEST_SKIP() << figure << " is not generated yet";
    }
    start_context();
    doc = make_document(std::make_shared<const Model>(load_course_rig(figure)));
    doc.time = 1.0;
    doc.display.onion = {true, 2, 10, false, 0.5};
  }
  std::unique_ptr<GpuSkinner> skinner_at(const Transforms& T) {
    auto skinner = std::make_unique<GpuSkinner>(*context);
    skinner->upload(doc.rig->skin, doc.rig->V, doc.rig->N, doc.rig->skeleton.size());
    skinner->skin(T);
    return skinner;
  }
  Document doc;
};

double diagonal(const Eigen::MatrixXd& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

TEST_F(OnionSkinTest, EachGhostIsSkinnedAsTheCpuSkinsTheDocumentAtTheGhostsTime) {
  std::vector<OnionGhost> ghosts;
  onion_ghosts(doc, 30.0, ghosts);
  ASSERT_EQ(ghosts.size(), 4u);
  std::vector<Transforms> poses;
  std::vector<MorphWeights> morphs;
  ghost_poses(doc, ghosts, poses, morphs);
  for (std::size_t g = 0; g < ghosts.size(); ++g) {
    const auto skinner = skinner_at(poses[g]);
    std::vector<float> positions, normals;
    skinner->read_back(positions, normals);
    // The reference: the document itself with its playhead moved to the ghost.
    Document at = doc;
    at.time = ghosts[g].time;
    Skeleton skeleton;
    Transforms T;
    shown_pose(at, skeleton, T);
    Eigen::MatrixXd U, NU;
    skin_reference(SkinningMethod::Lbs, doc.rig->skin, doc.rig->V, doc.rig->N, T, U, NU);
    double position = 0, normal = 0;
    for (Eigen::Index j = 0; j < U.rows(); ++j)
      for (int c = 0; c < 3; ++c) {
        position = std::max(position, std::abs(positions[j * 3 + c] - U(j, c)));
        normal = std::max(normal, std::abs(normals[j * 3 + c] - NU(j, c)));
      }
    EXPECT_LE(position, 1e-5 * diagonal(doc.rig->V)) << "ghost " << g << " at t = " << ghosts[g].time;
    EXPECT_LE(normal, 1e-4) << "ghost " << g;
  }
}

class GhostImages : public OnionSkinTest {
 protected:
  // The mesh at the playhead, and ghosts of the given side's skinners, on black.
  Image render(const std::vector<Ghost>& ghosts) {
    SceneView view;
    view.camera = frame_bounding_box(box_min, box_max, Orbit{}, float(kWidth) / kHeight);
    view.show_grid = false;
    view.show_bones = false;
    view.materials = false;
    view.ghosts = ghosts;
    scene->prepare(0, view);
    context->submit_and_wait([&](VkCommandBuffer cmd) {
      target->begin(cmd, glm::vec4(0, 0, 0, 1));
      scene->record(cmd, 0, target->extent());
      target->end(cmd);
    });
    return target->read_back();
  }
  void SetUp() override {
    OnionSkinTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    target = std::make_unique<OffscreenTarget>(*context, kWidth, kHeight);
    scene = std::make_unique<SceneRenderer>(*context, target->render_pass(), 0);
    Skeleton skeleton;
    Transforms T;
    shown_pose(doc, skeleton, T);
    mesh = skinner_at(T);
    scene->set_mesh(*mesh, doc.rig->F, doc.rig->skin);
    // Ghosts far enough from the playhead (1 s) that they leave its silhouette.
    std::vector<Transforms> poses;
    std::vector<MorphWeights> morphs;
    ghost_poses(doc, {{0.0, false, 1}, {2.0, true, 1}}, poses, morphs);
    before = skinner_at(poses[0]);
    after = skinner_at(poses[1]);
    const glm::vec3 lo(doc.rig->V.colwise().minCoeff().cast<float>()(0), doc.rig->V.colwise().minCoeff().cast<float>()(1),
                       doc.rig->V.colwise().minCoeff().cast<float>()(2));
    const glm::vec3 hi(doc.rig->V.colwise().maxCoeff().cast<float>()(0), doc.rig->V.colwise().maxCoeff().cast<float>()(1),
                       doc.rig->V.colwise().maxCoeff().cast<float>()(2));
    box_min = lo - 0.3f * (hi - lo);
    box_max = hi + 0.3f * (hi - lo);
  }
  void TearDown() override {
    scene.reset();
    target.reset();
    mesh.reset();
    before.reset();
    after.reset();
    OnionSkinTest::TearDown();
  }
  std::unique_ptr<OffscreenTarget> target;
  std::unique_ptr<SceneRenderer> scene;
  std::unique_ptr<GpuSkinner> mesh, before, after;
  glm::vec3 box_min{-1}, box_max{1};
};

// Pixels black without ghosts and coloured with them, and how many of those lean red (or blue).
struct Gained {
  std::size_t pixels = 0, reddish = 0, bluish = 0;
};

Gained gained(const Image& plain, const Image& ghosted) {
  Gained g;
  for (std::size_t p = 0; p < plain.rgba.size(); p += 4) {
    const bool was_black = plain.rgba[p] < 4 && plain.rgba[p + 1] < 4 && plain.rgba[p + 2] < 4;
    const int r = ghosted.rgba[p], b = ghosted.rgba[p + 2];
    if (!was_black || r + ghosted.rgba[p + 1] + b < 12) continue;
    ++g.pixels;
    g.reddish += r > b;
    g.bluish += b > r;
  }
  return g;
}

TEST_F(GhostImages, GhostsBeforeThePlayheadTintTheImageWarmAndThoseAfterCool) {
  const Image plain = render({});
  const Gained warm = gained(plain, render({{before.get(), glm::vec4(1.0f, 0.45f, 0.3f, 0.5f)}}));
  const Gained cool = gained(plain, render({{after.get(), glm::vec4(0.3f, 0.75f, 1.0f, 0.5f)}}));
  EXPECT_GT(warm.pixels, 30u);
  EXPECT_EQ(warm.reddish, warm.pixels);
  EXPECT_GT(cool.pixels, 30u);
  EXPECT_EQ(cool.bluish, cool.pixels);
}

TEST_F(GhostImages, AGhostIsTransparent) {
  const Image plain = render({});
  const Image opaque = render({{before.get(), glm::vec4(1.0f, 0.45f, 0.3f, 1.0f)}});
  const Image faint = render({{before.get(), glm::vec4(1.0f, 0.45f, 0.3f, 0.25f)}});
  // Over the background, a quarter opacity gives a part of the opaque colour:
  // a quarter where one layer of the ghost covers the pixel, more where its
  // hidden layers blend too (ghosts do not write depth), never all of it.
  std::size_t covered = 0, part = 0, mesh = 0, mesh_shows = 0;
  for (std::size_t p = 0; p < plain.rgba.size(); p += 4) {
    if (opaque.rgba[p] == plain.rgba[p]) continue;
    if (plain.rgba[p] > 3) {  // over the mesh at the playhead: both show
      ++mesh;
      mesh_shows += faint.rgba[p] != opaque.rgba[p] && faint.rgba[p] != plain.rgba[p];
      continue;
    }
    if (opaque.rgba[p] < 40) continue;
    ++covered;
    part += faint.rgba[p] >= opaque.rgba[p] / 4 - 2 && faint.rgba[p] <= opaque.rgba[p] * 3 / 4;
  }
  EXPECT_GT(covered, 30u);
  EXPECT_GE(part, covered * 9 / 10);
  EXPECT_GT(mesh, 30u);
  EXPECT_GE(mesh_shows, mesh * 9 / 10);
}

TEST_F(GhostImages, AGhostOfAnotherMeshIsRejected) {
  GpuSkinner other(*context);
  Eigen::MatrixXd V(1, 3), N(1, 3);
  V << 0, 0, 0;
  N << 0, 0, 1;
  CompactSkin skin;
  skin.influences = 1;
  skin.set_bones({0});
  skin.weights = {1.0f};
  other.upload(skin, V, N, 1);
  SceneView view;
  view.ghosts = {{&other, glm::vec4(1)}};
  EXPECT_THROW(scene->prepare(0, view), kinema::Error);
}

}  // namespace
