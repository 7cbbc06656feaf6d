// The editor's onion skins on lavapipe with the validation layer on: after a
// weight-paint stroke, each ghost is skinned with the painted weights, as
// the CPU skins the document at the ghost's time, both for ghosts made
// before the stroke and for ones made after it.
#include <gtest/gtest.h>

#include <memory>

#include "editor/session/session.h"
#include "editor/viewport/onion_skin_pass.h"
#include "gpu/validated_gpu_test.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/onion_skins.h"
#include "kinema/document/opened_file.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

namespace {

using namespace kinema;

class OnionSkinPassTest : public kinema_test::ValidatedGpuTest {};

double diagonal(const Eigen::MatrixXd& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

// The largest distance between a ghost's skinned positions and the CPU's
// skinning with `skin` of the document at the ghost's time.
double ghost_error(const editor::Session& s, const gpu::Ghost& ghost, const OnionGhost& at, const CompactSkin& skin) {
  std::vector<float> positions, normals;
  ghost.skinner->read_back(positions, normals);
  Document moved = s.doc;
  moved.time = at.time;
  Skeleton skeleton;
  Transforms T;
  shown_pose(moved, skeleton, T);
  T.resize(s.doc.rig->skeleton.size());
  Eigen::MatrixXd U, NU;
  skin_reference(SkinningMethod::Lbs, skin, s.doc.rig->V, s.doc.rig->N, T, U, NU);
  double error = 0;
  for (Eigen::Index j = 0; j < U.rows(); ++j)
    for (int c = 0; c < 3; ++c) error = std::max(error, std::abs(positions[j * 3 + c] - U(j, c)));
  return error;
}

TEST_F(OnionSkinPassTest, GhostsPoseWithThePaintedWeightsOnceAStrokeChangesThem) {
  editor::Session s(open_document(kinema_test::source_path("assets/default/figure.json")));
  s.doc.time = 1.0;
  s.doc.display.onion = {true, 1, 10, false, 0.5};
  s.forward();
  ASSERT_EQ(s.ghosts.size(), 2u);
  editor::OnionSkinPass pass(*context);
  pass.set_mesh(s.doc.rig);
  gpu::SceneView view;
  pass.prepare(s, view);  // ghosts made with the rig's weights
  context->submit_and_wait([&](VkCommandBuffer cmd) { pass.record(cmd); });
  const double size = diagonal(s.doc.rig->V);
  for (std::size_t g = 0; g < view.ghosts.size(); ++g)
    EXPECT_LE(ghost_error(s, view.ghosts[g], s.ghosts[g], s.doc.rig->skin), 1e-5 * size) << g;

  // The spine takes every vertex of the left forearm and hand at full weight.
  WeightStroke stroke;
  for (std::size_t b = 0; b < s.doc.state.skeleton.size(); ++b)
    if (s.doc.state.skeleton[b].name == "spine") stroke.bone = static_cast<int>(b);
  stroke.mode = BrushMode::Set;
  stroke.falloff = BrushFalloff::Constant;
  stroke.radius = 0.15 * size;
  stroke.strength = 1.0;
  for (const char* name : {"forearm_l", "hand_l"})
    for (const Bone& b : s.doc.state.skeleton)
      if (b.name == name) stroke.dabs.push_back(b.rest_T * Eigen::Vector3d(0.5 * b.length, 0, 0));
  ASSERT_TRUE(s.execute(paint_weights(paint_surface(s.doc.rig), stroke)));
  const CompactSkin& painted = s.skin();
  pass.set_skin(painted, s.skin_bones());  // as the editor does once the device is idle
  s.doc.display.onion.count = 2;  // two more ghosts, made after the stroke
  s.forward();
  ASSERT_EQ(s.ghosts.size(), 4u);
  pass.prepare(s, view);
  context->submit_and_wait([&](VkCommandBuffer cmd) { pass.record(cmd); });
  ASSERT_EQ(view.ghosts.size(), 4u);
  for (std::size_t g = 0; g < view.ghosts.size(); ++g) {
    EXPECT_LE(ghost_error(s, view.ghosts[g], s.ghosts[g], painted), 1e-5 * size) << g;
    // The stroke shows: the rig's weights would put the ghost elsewhere.
    EXPECT_GT(ghost_error(s, view.ghosts[g], s.ghosts[g], s.doc.rig->skin), 1e-2 * size) << g;
  }
}

}  // namespace
