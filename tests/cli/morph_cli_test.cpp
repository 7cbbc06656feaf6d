// Morph targets on the command line: `info` lists them, `pose` follows the
// clip's weights channel and `--morph MESH:TARGET=W` on top of it (on the CPU
// and with --gpu), `render` takes --morph, and `export` keeps them. Expected
// vertices come from gltf_morph_rigs.h's reference, which reads the file alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "engine/gltf_morph_rigs.h"
#include "obj_file.h"
#include "test_assets.h"

using kinema_test::run_kinema;

namespace {

struct MorphCli : ::testing::Test {
  std::string dir, rig;
  void SetUp() override {
    dir = kinema_test::scratch_dir("morph_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    rig = dir + "/face.gltf";
    gltf_test::morph_chain_rig().write_gltf(rig);
  }
  Eigen::MatrixXd pose(const std::string& options, const std::string& name) {
    const std::string out = dir + "/" + name + ".obj";
    const auto result = run_kinema("pose " + kinema_test::quoted(rig) + " " + options + " --out " + kinema_test::quoted(out));
    EXPECT_EQ(result.status, 0) << result.output;
    return kinema_test::obj_vertices(out);
  }
};

}  // namespace

TEST_F(MorphCli, InfoListsEachMeshsTargets) {
  const auto result = run_kinema("info " + kinema_test::quoted(rig) + " --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json info = nlohmann::json::parse(result.output);
  ASSERT_EQ(info["morph_targets"].size(), 1u);
  const nlohmann::json& mesh = info["morph_targets"][0];
  EXPECT_EQ(mesh["mesh"], "face");
  ASSERT_EQ(mesh["targets"].size(), 2u);
  EXPECT_EQ(mesh["targets"][0]["name"], "smile");
  EXPECT_EQ(mesh["targets"][0]["vertices_moved"], 2);
  EXPECT_DOUBLE_EQ(mesh["targets"][0]["largest_delta"].get<double>(), std::sqrt(0.3125));
  EXPECT_DOUBLE_EQ(mesh["targets"][0]["default_weight"].get<double>(), 0.25);
  const auto text = run_kinema("info " + kinema_test::quoted(rig));
  EXPECT_NE(text.output.find("morph targets: 1 meshes"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("blink  moves 1 vertices"), std::string::npos) << text.output;
}

TEST_F(MorphCli, PoseFollowsTheWeightsChannel) {
  const gltf_test::ReferenceGltf reference(rig);
  for (const double t : {0.0, 1.0, 1.5}) {
    const Eigen::MatrixXd U = pose("--time " + std::to_string(t), "t" + std::to_string(int(10 * t)));
    EXPECT_LT(gltf_test::largest_difference(U, gltf_test::reference_posed(reference, 0, t)), 1e-9) << "t = " << t;
  }
  EXPECT_GT((pose("--time 1", "one") - pose("--time 0", "zero")).cwiseAbs().maxCoeff(), 0.1)
      << "the morph must move the mesh between 0 s and 1 s";
}

TEST_F(MorphCli, MorphOptionsSetTargetsByNameOrIndexOnTopOfTheClip) {
  // The reference with the node's weights set to what --morph asks for.
  gltf_test::GltfFile f = gltf_test::morph_chain_rig();
  f.doc.erase("animations");
  f.doc["nodes"][2]["weights"] = {0.8, -0.5};
  const std::string still = dir + "/still.gltf";
  f.write_gltf(still);
  const auto expected = gltf_test::reference_posed(gltf_test::ReferenceGltf(still), -1, 0.0);
  // At 0 s the clip holds both weights at 0; the options replace them.
  EXPECT_LT(gltf_test::largest_difference(pose("--morph face:smile=0.8 --morph 0:1=-0.5", "by_names"), expected), 1e-9);
  // Zero angles pose a glTF rig at its bind pose, the file's rest here.
  std::ofstream(dir + "/rest.json") << R"({"angles": [[0, 0, 0], [0, 0, 0]]})";
  EXPECT_LT(gltf_test::largest_difference(pose("--angles " + kinema_test::quoted(dir + "/rest.json") + " --morph 0:0=0.8 --morph face:blink=-0.5",
                                    "with_angles"),
                               expected),
            1e-9);
}

TEST_F(MorphCli, MorphOptionsThatNameNothingAreErrors) {
  const std::string out = dir + "/never.obj";
  const auto no_target = run_kinema("pose " + kinema_test::quoted(rig) + " --morph face:frown=1 --out " + kinema_test::quoted(out));
  EXPECT_EQ(no_target.status, 1) << no_target.output;
  EXPECT_NE(no_target.output.find("has no target named or numbered \"frown\""), std::string::npos) << no_target.output;
  const auto no_mesh = run_kinema("pose " + kinema_test::quoted(rig) + " --morph body:0=1 --out " + kinema_test::quoted(out));
  EXPECT_EQ(no_mesh.status, 1) << no_mesh.output;
  EXPECT_NE(no_mesh.output.find("\"body\""), std::string::npos) << no_mesh.output;
  for (const std::string bad : {"face:smile", "smile=1", "face:smile=lots", "face:smile=nan"}) {
    const auto malformed = run_kinema("pose " + kinema_test::quoted(rig) + " --morph " + kinema_test::quoted(bad) + " --out " + kinema_test::quoted(out));
    EXPECT_EQ(malformed.status, 2) << bad << ": " << malformed.output;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(MorphCli, PoseOnTheGpuMorphsAsTheCpuDoes) {
  setenv("KINEMA_VALIDATION", "1", 1);
  for (const std::string options : {"--time 1.25", "--time 0.5 --morph face:blink=0.7 --skinning dqs"}) {
    const std::string gpu_out = dir + "/gpu.obj";
    const auto result = run_kinema("pose " + kinema_test::quoted(rig) + " " + options + " --gpu --out " + kinema_test::quoted(gpu_out));
    ASSERT_EQ(result.status, 0) << result.output;
    EXPECT_EQ(result.output.find("kinema: vulkan "), std::string::npos) << "validation: " << result.output;
    const Eigen::MatrixXd cpu = pose(options, "cpu"), gpu = kinema_test::obj_vertices(gpu_out);
    ASSERT_EQ(gpu.rows(), cpu.rows());
    EXPECT_LE((gpu - cpu).cwiseAbs().maxCoeff(), 1e-5 * 2.5) << options;
  }
}

TEST_F(MorphCli, RenderTakesMorphOptions) {
  const std::string png = dir + "/face.png";
  const auto result = run_kinema("render " + kinema_test::quoted(rig) + " --morph face:smile=1 --size 64x48 --out " + kinema_test::quoted(png));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_TRUE(std::filesystem::exists(png));
  const auto refused = run_kinema("render " + kinema_test::quoted(rig) + " --frames 3 --morph face:smile=1 --out " + kinema_test::quoted(dir + "/f/"));
  EXPECT_EQ(refused.status, 2) << refused.output;
}

TEST_F(MorphCli, AnExportPosesAsItsSourceAtEveryTime) {
  const std::string exported = dir + "/exported.glb";
  const auto result = run_kinema("export " + kinema_test::quoted(rig) + " --out " + kinema_test::quoted(exported));
  ASSERT_EQ(result.status, 0) << result.output;
  const std::string source = rig;
  for (const double t : {0.0, 0.4, 1.0, 1.9}) {
    const std::string time = "--time " + std::to_string(t);
    rig = source;
    const Eigen::MatrixXd before = pose(time, "source");
    rig = exported;
    const Eigen::MatrixXd after = pose(time, "export");
    ASSERT_EQ(after.rows(), before.rows());
    EXPECT_LE((after - before).cwiseAbs().maxCoeff(), 1e-6 * 2.5) << "t = " << t;
  }
}
