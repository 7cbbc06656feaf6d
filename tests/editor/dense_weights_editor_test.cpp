// The editor on the dense-weights rig (tests/dense_weights_rig.h: small
// negatives, 18 influences per vertex, skinned on the GPU in 24 slots): a
// scripted session poses a bone, drags an IK target and takes a screenshot,
// with no message and no validation error.
#include <gtest/gtest.h>

#include <filesystem>

#include "dense_weights_rig.h"
#include "editor_harness.h"

using kinema_test::Editor;

TEST(EditorWindow, PosesAndSolvesIkOnARigWithDenseNegativeWeights) {
  const std::string dir = kinema_test::scratch_dir("editor_dense_weights");
  const std::string rig = kinema_test::DenseRig().write(dir);
  const std::string script = dir + "/session.txt", shot = dir + "/dense.png";
  std::ofstream(script) << "select 9\nset-angles 9 0 -30 40\nadd-target 17\ndrag-target 0 12 6 0 5\n"
                           "wait-frames 2\nscreenshot " << shot << "\nwait-frames 2\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(12);
  const nlohmann::json s = editor.state();
  ASSERT_EQ(s["targets"].size(), 1u) << s["messages"].dump();
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(s["targets"][0]["tip"][c].get<double>(), (Eigen::Vector3d(12, 6, 0))[c], 1e-3) << "axis " << c;
  EXPECT_TRUE(std::filesystem::exists(shot));
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  const nlohmann::json after = editor.state();
  EXPECT_EQ(after["validation_messages"], 0) << editor.log();
  EXPECT_TRUE(after["messages"].empty()) << after["messages"].dump();
}
