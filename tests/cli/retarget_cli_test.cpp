// kinema retarget: a BVH walk onto the default figure makes a document whose
// clip poses, exports (with its root motion) and reopens; its usage and input
// errors name the file and the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../engine/bvh_walk.h"
#include "cli_run.h"
#include "kinema/document/document_file.h"
#include "test_assets.h"

namespace {

using kinema_test::quoted;
using kinema_test::run_kinema;

std::string scratch() { return kinema_test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }

std::string figure() { return kinema_test::source_path("assets/default/figure.json"); }

std::string write_walk(const std::string& dir) {
  const std::string path = dir + "/walk.bvh";
  std::ofstream(path, std::ios::binary) << bvh_walk::bvh_text();
  return path;
}

nlohmann::json tips(const std::string& file, double t, const std::string& clip) {
  const auto result = run_kinema("tips " + quoted(file) + " --clip " + quoted(clip) + " --time " + std::to_string(t));
  EXPECT_EQ(result.status, 0) << result.output;
  return nlohmann::json::parse(result.output);
}

TEST(RetargetCli, ABvhWalkOnTheFigurePosesExportsWithItsRootMotionAndReopens) {
  const std::string dir = scratch();
  const std::string walk = write_walk(dir), doc = dir + "/walk.kinema";
  const auto result = run_kinema("retarget " + quoted(walk) + " --onto " + quoted(figure()) + " --out " + quoted(doc));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("pelvis <- Hips"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("thigh_l <- LeftUpLeg"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("11 target bones keep their angles (no source bone): head clavicle_l"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("root motion scaled by 0.109375"), std::string::npos) << result.output;  // 0.875 / 8

  const kinema::Document opened = kinema::open_document(doc);
  ASSERT_EQ(opened.state.clip().translation_tracks.size(), 1u);
  EXPECT_EQ(opened.state.clip().name, "Motion");  // the BVH's clip, as Assimp names it
  // The pelvis travels as the BVH's hips do, scaled to the figure's legs: 2.5 units along x by frame 5.
  const kinema::Track& offsets = opened.state.clip().translation_tracks[0];
  const auto at = std::find_if(offsets.keys.begin(), offsets.keys.end(), [&](const kinema::Keyframe& k) {
    return std::abs(k.first - 5 * bvh_walk::kFrameTime) < 1e-6;
  });
  ASSERT_NE(at, offsets.keys.end());
  const double t = at->first;
  EXPECT_NEAR(at->second.x() - offsets.keys.front().second.x(), 2.5 * 0.109375, 1e-9);
  const nlohmann::json later = tips(doc, t, "Motion");

  // Exported, the glTF poses as the document does (float precision), root motion and all.
  const std::string glb = dir + "/walk.glb";
  const auto exported = run_kinema("export " + quoted(doc) + " --out " + quoted(glb));
  ASSERT_EQ(exported.status, 0) << exported.output;
  const nlohmann::json from_glb = tips(glb, t, "Motion");
  ASSERT_EQ(from_glb.size(), later.size());
  // A glTF leaf takes its length from its parent (SPEC §4): the tips of bones with children are the joints.
  const kinema::Skeleton& bones = opened.rig->skeleton;
  int compared = 0;
  for (std::size_t b = 0; b < later.size(); ++b) {
    if (std::none_of(bones.begin(), bones.end(), [&](const kinema::Bone& c) { return c.parent == int(b); })) continue;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(from_glb[b][c].get<double>(), later[b][c].get<double>(), 1e-5) << b;
    ++compared;
  }
  EXPECT_EQ(compared, 11);
}

TEST(RetargetCli, UsageAndInputErrorsNameTheProblem) {
  const std::string dir = scratch();
  const std::string walk = write_walk(dir);
  const auto fails = [&](const std::string& args, int status, const std::string& words) {
    const auto result = run_kinema("retarget " + args);
    EXPECT_EQ(result.status, status) << args << "\n" << result.output;
    EXPECT_NE(result.output.find(words), std::string::npos) << args << "\n" << result.output;
  };
  fails(quoted(walk) + " --out " + quoted(dir + "/a.kinema"), 2, "--onto RIG is required");
  fails(quoted(walk) + " --onto " + quoted(figure()) + " --out " + quoted(dir + "/a.glb"), 2,
        "--out expects a .kinema document");
  fails(quoted(walk) + " --onto " + quoted(figure()) + " --clip 3 --out " + quoted(dir + "/a.kinema"), 1,
        "no such clip (the file has 1)");
  std::ofstream(dir + "/map.json") << R"({"bones": {"pelvis": "Root"}})";
  fails(quoted(walk) + " --onto " + quoted(figure()) + " --map " + quoted(dir + "/map.json") + " --out " +
            quoted(dir + "/a.kinema"),
        1, "map.json: bones.pelvis: the source has no bone named \"Root\"");
  std::ofstream(dir + "/none.json") << R"({"bones": {"pelvis": null, "thigh_l": null, "shin_l": null, "spine": null, "neck": null}})";
  fails(quoted(walk) + " --onto " + quoted(figure()) + " --map " + quoted(dir + "/none.json") + " --out " +
            quoted(dir + "/a.kinema"),
        1, "no target bone is mapped to a source bone (retargeting onto");
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.kinema"));
  // The figure has a clip, so it can be the source too; writing over it is refused.
  fails(quoted(figure()) + " --onto " + quoted(walk) + " --out " + quoted(walk), 2, "--out expects a .kinema document");
}

}  // namespace
