// Retargeting in the editor with real input: File > Retarget from... with a
// BVH walk opens the Retarget window with the bone map the names give, its
// button adds the clip kinema retarget makes (root motion and record too) as
// one undo step, and a source that cannot be read leaves a message and the
// document as it was.
#include <gtest/gtest.h>

#include <fstream>

#include "../engine/bvh_walk.h"
#include "cli_run.h"
#include "editor_harness.h"
#include "test_assets.h"

namespace {

using kinema_test::Editor;

TEST(EditorRetarget, TheRetargetWindowAddsTheClipKinemaRetargetMakesAsOneUndoStep) {
  const std::string dir = kinema_test::scratch_dir("editor_retarget");
  const std::string walk = dir + "/walk.bvh";
  std::ofstream(walk, std::ios::binary) << bvh_walk::bvh_text();
  const std::string figure = kinema_test::source_path("assets/default/figure.json");
  START_EDITOR(editor, figure, dir);
  const nlohmann::json before = editor.state();
  const std::size_t clips = before["document"]["clips"].size();

  ASSERT_TRUE(editor.choose("menu.file", "menu.file.retarget")) << editor.log();
  editor.enter_path(walk);
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s.contains("retarget"); })) << editor.log();
  const nlohmann::json loaded = editor.state();
  const auto& map = loaded["retarget"]["map"];
  ASSERT_EQ(map.size(), 16u);
  EXPECT_EQ(map[0], 0);   // pelvis <- Hips
  EXPECT_EQ(map[12], 1);  // thigh_l <- LeftUpLeg
  EXPECT_EQ(map[13], 2);  // shin_l <- LeftLeg
  EXPECT_EQ(map[14], -1);  // the walk has no right leg

  double x, y;
  ASSERT_TRUE(editor.centre("retarget.run", x, y));
  editor.click(x, y);
  ASSERT_TRUE(editor.wait_until([&](const nlohmann::json& s) { return s["document"]["clips"].size() == clips + 1; }))
      << editor.log();
  const nlohmann::json after = editor.state();
  EXPECT_EQ(after["undo_depth"], 1);
  const nlohmann::json& clip = after["document"]["clips"][clips];
  EXPECT_EQ(after["document"]["clip"], clips);  // the new clip is the current one
  ASSERT_TRUE(clip.contains("translation_tracks"));
  EXPECT_EQ(clip["translation_tracks"][0]["bone"], 0);
  EXPECT_EQ(clip["retargeted"]["clip"], "Motion");  // the BVH's clip, as Assimp names it

  // The same clip as kinema retarget writes, key for key.
  const auto made = kinema_test::run_kinema("retarget " + kinema_test::quoted(walk) + " --onto " +
                                            kinema_test::quoted(figure) + " --out " + kinema_test::quoted(dir + "/cli.kinema"));
  ASSERT_EQ(made.status, 0) << made.output;
  std::ifstream in(dir + "/cli.kinema");
  const nlohmann::json cli = nlohmann::json::parse(in);
  const nlohmann::json& cli_clip = cli["clips"][cli["clip"].get<int>()];
  EXPECT_EQ(clip["tracks"], cli_clip["tracks"]);
  EXPECT_EQ(clip["translation_tracks"], cli_clip["translation_tracks"]);

  editor.key("ctrl+z");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 0; }));
  EXPECT_EQ(editor.state()["document"]["clips"].size(), clips);
}

TEST(EditorRetarget, ASourceThatCannotBeReadLeavesAMessageAndTheDocumentAsItWas) {
  const std::string dir = kinema_test::scratch_dir("editor_retarget_broken");
  const std::string broken = dir + "/broken.bvh";
  std::ofstream(broken, std::ios::binary) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), dir);
  const nlohmann::json before = editor.state();
  ASSERT_TRUE(editor.choose("menu.file", "menu.file.retarget")) << editor.log();
  editor.enter_path(broken);
  ASSERT_TRUE(editor.wait_until([&](const nlohmann::json& s) { return kinema_test::has_message(s, "broken.bvh"); }))
      << editor.log();
  const nlohmann::json after = editor.state();
  EXPECT_FALSE(after.contains("retarget"));
  EXPECT_EQ(after["undo_depth"], 0);
  EXPECT_EQ(after["document"]["clips"], before["document"]["clips"]);
}

}  // namespace
