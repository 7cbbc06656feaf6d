// The authoring loop end to end: a scripted edit session on a course rig
// (keys on several bones, two clips, every interpolation), saved, exported by
// `kinema export doc.kinema`, and read back by Kinema's glTF loader, poses as
// `kinema pose doc.kinema` does.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "cli_run.h"
#include "obj_file.h"
#include "editor/script/script.h"
#include "editor/session/session.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace kinema;
using namespace kinema::editor;

namespace {

const char* const kSession = R"(# clip 0: the rig's own keys, two of them retimed to other interpolations
interpolation 2 linear
interpolation 3 step
# clip 1: three keys on three bones
add-clip reach 2
scrub 0
set-angles 2 0 0 0
set-angles 3 0 -20 0
set-angles 4 0 40 0
key-all
scrub 0.8
set-angles 2 90 0 0
set-angles 3 0 25 0
set-angles 4 0 -30 0
key-all
scrub 2
set-angles 2 -45 0 0
set-angles 3 0 60 0
set-angles 4 0 10 0
key-all
interpolation 2 linear
interpolation 3 step
interpolation 4 catmull-rom
)";

// What `kinema pose doc.kinema --time t --clip k` computes for a course rig.
Eigen::MatrixXd document_pose(const Model& model, int k, double t) {
  Skeleton posed;
  Transforms T;
  pose_at(model, k, t, posed, T);
  Eigen::MatrixXd U;
  linear_blend_skinning(model.V, posed, T, model.W, U);
  return U;
}

Eigen::MatrixXd gltf_pose(const Model& model, int k, double t) {
  Skeleton posed;
  Transforms T;
  pose_at(model, k, t, posed, T);
  Eigen::MatrixXd U, NU;
  skin_reference(SkinningMethod::Lbs, model.skin, model.V, model.N, T, U, NU);
  return U;
}


}  // namespace

TEST(AuthoringRoundTrip, AScriptedSessionExportedAndReimportedPosesAsKinemaPoseDoes) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("authoring_roundtrip");
  const std::string doc_path = dir + "/arm.kinema", glb = dir + "/arm.glb";
  Session session(open_document(rig));
  ScriptRunner runner(parse_script(std::string(kSession) + "save " + doc_path + "\n", "session.txt"), "session.txt");
  for (int frame = 0; frame < 100 && !runner.done(); ++frame) runner.frame(session, {});
  ASSERT_TRUE(runner.done());
  ASSERT_TRUE(session.messages.empty()) << session.messages.front();
  ASSERT_EQ(session.doc.state.clips.size(), 2u);
  ASSERT_EQ(session.doc.state.clips[1].tracks.size(), 7u);
  // Each key holds the pose set just before it, in the same frame.
  const Track& bend = session.doc.state.clips[1].tracks[4];
  ASSERT_EQ(bend.keys.size(), 3u);
  EXPECT_EQ(bend.keys[0].second, Eigen::Vector3d(0, 40, 0));
  EXPECT_EQ(bend.keys[1].second, Eigen::Vector3d(0, -30, 0));
  EXPECT_EQ(bend.keys[2].second, Eigen::Vector3d(0, 10, 0));

  const kinema_test::CliResult exported = kinema_test::run_kinema("export " + doc_path + " --out " + glb);
  ASSERT_EQ(exported.status, 0) << exported.output;
  const Model document = document_model(open_document(doc_path));
  const Model gltf = load_gltf(glb);
  ASSERT_EQ(gltf.clips.size(), 2u);
  const double size = (document.V.colwise().maxCoeff() - document.V.colwise().minCoeff()).norm();

  std::mt19937 rng(2026);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(gltf.clips[k].name, document.clips[k].name);
    EXPECT_EQ(gltf.clips[k].length, document.clips[k].length);
    std::uniform_real_distribution<double> time(0.0, document.clips[k].length);
    double worst = 0;
    for (int i = 0; i < 50; ++i) {
      const double t = time(rng);
      worst = std::max(worst, (gltf_pose(gltf, k, t) - document_pose(document, k, t)).rowwise().norm().maxCoeff());
      if (i % 10 == 0) {  // and that is what the command line writes
        const std::string obj = dir + "/pose.obj";
        std::ostringstream t_text;
        t_text.precision(17);
        t_text << t;
        const kinema_test::CliResult posed =
            kinema_test::run_kinema("pose " + doc_path + " --time " + t_text.str() + " --clip " + std::to_string(k) + " --out " + obj);
        ASSERT_EQ(posed.status, 0) << posed.output;
        EXPECT_LT((kinema_test::obj_vertices(obj) - document_pose(document, k, t)).cwiseAbs().maxCoeff(), 1e-12 * size) << "t " << t;
      }
    }
    std::printf("clip %d (%s): largest vertex deviation %.2e of the size over 50 random times\n", k,
                document.clips[k].name.c_str(), worst / size);
    EXPECT_LT(worst, 1e-5 * size) << "clip " << k << ": " << worst / size << " of the size";
  }
}
