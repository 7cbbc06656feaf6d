// kinema bind on the course meshes and skeletons: the rig it writes in each
// format reads back with the weights bone heat gives (bone_heat_job.h), poses
// alike in each, passes the glTF-Validator; and its usage and input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_run.h"
#include "gltf_validator.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/rigging/bone_heat_job.h"
#include "kinema/offline/load_model.h"
#include "obj_file.h"
#include "test_assets.h"
#include "tube_rig.h"

namespace {

using kinema_test::quoted;
using kinema_test::run_kinema;

std::string scratch() { return kinema_test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }

std::string bind_command(const std::string& mesh, const std::string& skeleton, const std::string& out) {
  return "bind " + quoted(mesh) + " --skeleton " + quoted(skeleton) + " --out " + quoted(out);
}

TEST(BindCli, ACourseRigFromBindHoldsBoneHeatsWeightsAndTheSkeletonsAnimation) {
  REQUIRE_SHARED_ASSET(skeleton, "course/robot-arm.json");
  const std::string mesh = kinema_test::shared_asset("course/robot-arm.ply");
  const std::string dir = scratch();
  const auto result = run_kinema(bind_command(mesh, skeleton, dir + "/arm.json"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("wrote " + dir + "/arm.json (7 bones, 4646 vertices"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("robot-arm.ply: 92 degenerate triangles"), std::string::npos) << result.output;

  const kinema::Model course = kinema::load_course_rig(skeleton);
  const kinema::Model bound = kinema::load_course_rig(dir + "/arm.json");
  kinema::BoneHeatJob job;
  job.V = &course.V;
  job.F = &course.F;
  job.skeleton = &course.skeleton;
  job.Run();
  EXPECT_EQ(bound.V, course.V);
  EXPECT_EQ(bound.F, course.F);
  EXPECT_EQ(bound.W, job.W);  // 17 digits give back every bit
  ASSERT_EQ(bound.skeleton.size(), course.skeleton.size());
  for (size_t i = 0; i < bound.skeleton.size(); ++i) {
    EXPECT_EQ(bound.skeleton[i].rest_T.matrix(), course.skeleton[i].rest_T.matrix()) << "bone " << i;
    EXPECT_EQ(bound.skeleton[i].xzx_max, course.skeleton[i].xzx_max) << "bone " << i;
  }
  ASSERT_EQ(bound.clips.size(), 1u);
  EXPECT_EQ(bound.clips[0].tracks.size(), course.clips[0].tracks.size());
  EXPECT_EQ(bound.ik_effectors, course.ik_effectors);
}

TEST(BindCli, AGltfFromBindIsValidatorCleanAndPosesAsTheCourseRigFromBindDoes) {
  REQUIRE_SHARED_ASSET(skeleton, "course/ikea-lamp.json");
  REQUIRE_VALIDATOR();
  const std::string mesh = kinema_test::shared_asset("course/ikea-lamp.ply");
  const std::string dir = scratch();
  ASSERT_EQ(run_kinema(bind_command(mesh, skeleton, dir + "/lamp.glb")).status, 0);
  const auto course = run_kinema(bind_command(mesh, skeleton, dir + "/lamp.json"));
  ASSERT_EQ(course.status, 0) << course.output;
  EXPECT_NE(course.output.find("parts ("), std::string::npos) << course.output;  // the lamp's unseen parts are said
  const auto report = kinema_test::validate({dir + "/lamp.glb"});
  EXPECT_EQ(kinema_test::validator_counts(report, dir + "/lamp.glb"), std::make_pair(0, 0)) << report.output;
  std::ofstream(dir + "/angles.json") << R"({"angles": [[0,0,0],[40,0,0],[0,30,0],[0,-50,0],[0,20,0]]})";
  for (const std::string rig : {"lamp.glb", "lamp.json"})
    ASSERT_EQ(run_kinema("pose " + quoted(dir + "/" + rig) + " --angles " + quoted(dir + "/angles.json") + " --out " +
                         quoted(dir + "/" + rig + ".obj"))
                  .status,
              0);
  const Eigen::MatrixXd from_gltf = kinema_test::obj_vertices(dir + "/lamp.glb.obj");
  const Eigen::MatrixXd from_course = kinema_test::obj_vertices(dir + "/lamp.json.obj");
  ASSERT_EQ(from_gltf.rows(), 12440);
  ASSERT_EQ(from_course.rows(), 12440);
  const double size = (from_course.colwise().maxCoeff() - from_course.colwise().minCoeff()).norm();
  EXPECT_LT((from_gltf - from_course).rowwise().norm().maxCoeff(), 1e-6 * size);  // float glTF buffers
}

TEST(BindCli, ADocumentFromBindOpensOnTheCourseRigWrittenBesideIt) {
  REQUIRE_SHARED_ASSET(skeleton, "course/robot-arm.json");
  const std::string dir = scratch();
  const auto result = run_kinema(bind_command(kinema_test::shared_asset("course/robot-arm.ply"), skeleton, dir + "/arm.kinema"));
  ASSERT_EQ(result.status, 0) << result.output;
  for (const char* file : {"arm.json", "arm.ply", "arm.dmat", "arm.kinema"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  const kinema::Document document = kinema::open_document(dir + "/arm.kinema");
  EXPECT_EQ(document.rig->V.rows(), 4646);
}

TEST(BindCli, UsageAndInputErrorsNameTheProblemAndWriteNothing) {
  REQUIRE_SHARED_ASSET(skeleton, "course/robot-arm.json");
  const std::string mesh = kinema_test::shared_asset("course/robot-arm.ply");
  const std::string dir = scratch();
  auto expect_error = [&](const std::string& arguments, int status, const std::string& message) {
    const auto result = run_kinema(arguments);
    EXPECT_EQ(result.status, status) << arguments << "\n" << result.output;
    EXPECT_NE(result.output.find(message), std::string::npos) << arguments << "\n" << result.output;
  };
  expect_error("bind " + quoted(mesh) + " --out " + quoted(dir + "/x.json"), 2, "--skeleton SKEL is required");
  expect_error(bind_command(mesh, skeleton, dir + "/x.json") + " --max-influences 0", 2,
               "--max-influences expects an integer in [1, 32], got 0");
  expect_error(bind_command(mesh, skeleton, dir + "/x.obj"), 2, "--out expects a .gltf, .glb, .kinema or course rig .json");
  // robot-arm.json as the output would write robot-arm.ply over the mesh.
  const std::string copy = dir + "/robot-arm.ply";
  std::filesystem::copy_file(mesh, copy);
  expect_error(bind_command(copy, skeleton, dir + "/robot-arm.json"), 2, "would overwrite the input " + copy);
  // A mesh 100 sizes away from the skeleton: different units or placement.
  std::ofstream(dir + "/far.obj") << "v 100 0 0\nv 101 0 0\nv 100 1 0\nv 100 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  expect_error(bind_command(dir + "/far.obj", skeleton, dir + "/far.json"), 1,
               "kinema: error: " + dir + "/far.obj: every bone lies farther from the mesh than its size");
  std::filesystem::remove(copy);
  EXPECT_TRUE(std::filesystem::is_empty(dir) || std::filesystem::exists(dir + "/far.obj"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename(), "far.obj") << "written: " << entry.path();
}

// The README's loop without a rig: an OBJ opens with one bone, the skeleton
// is drawn on it in a document (moved, then extruded), and bind weights the
// mesh to every bone drawn.
TEST(BindCli, ASkeletonDrawnOnAnObjInADocumentBindsTheObj) {
  const std::string dir = scratch();
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  kinema::Skeleton unused;
  kinema_test::tube_rig(4.0, 0.3, 41, 24, 1, V, F, unused);
  {
    std::ofstream out(dir + "/tube.obj");
    out.precision(17);
    for (Eigen::Index i = 0; i < V.rows(); ++i) out << "v " << V(i, 0) << " " << V(i, 1) << " " << V(i, 2) << "\n";
    for (Eigen::Index f = 0; f < F.rows(); ++f) out << "f " << F(f, 0) + 1 << " " << F(f, 1) + 1 << " " << F(f, 2) + 1 << "\n";
  }
  kinema::Document doc = kinema::open_document(dir + "/tube.obj");
  ASSERT_EQ(doc.state.skeleton.size(), 1u);
  kinema::History history;
  history.execute(doc.state, kinema::move_joint(0, Eigen::Vector3d(0.1, 0, 0)));
  history.execute(doc.state, kinema::move_tip(0, Eigen::Vector3d(1.0, 0, 0)));
  for (const double x : {2.0, 3.0, 3.9}) {
    const int parent = static_cast<int>(doc.state.skeleton.size()) - 1;
    const kinema::Bone& p = doc.state.skeleton[parent];
    history.execute(doc.state, kinema::add_bone(parent, p.rest_T * Eigen::Vector3d(p.length, 0, 0), Eigen::Vector3d(x, 0, 0),
                                                kinema::unused_bone_name(doc.state.skeleton, "bone")));
  }
  kinema::save_document(doc, dir + "/drawn.kinema");
  const auto result = run_kinema(bind_command(dir + "/tube.obj", dir + "/drawn.kinema", dir + "/bound.glb"));
  ASSERT_EQ(result.status, 0) << result.output;
  const kinema::Model bound = kinema::load_model(dir + "/bound.glb");
  ASSERT_EQ(bound.skeleton.size(), 4u);
  EXPECT_EQ(bound.skeleton[3].name, "bone.002");
  // Each vertex follows the bone drawn through its part of the tube most.
  std::vector<int> strongest(4, 0);
  for (std::size_t v = 0; v < bound.skin.vertex_count(); ++v) {
    int best = -1;
    float weight = 0;
    for (int k = 0; k < bound.skin.influences; ++k) {
      const std::size_t slot = v * bound.skin.influences + k;
      if (bound.skin.weights[slot] > weight) {
        weight = bound.skin.weights[slot];
        best = bound.skin.bones()[slot];
      }
    }
    ASSERT_GE(best, 0) << "vertex " << v;
    ++strongest[best];
  }
  for (int b = 0; b < 4; ++b) EXPECT_GT(strongest[b], 100) << "bone " << b;
}

}  // namespace
