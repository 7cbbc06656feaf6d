// Export from the real editor under real X input: File > Export glTF... and
// Ctrl+E write every clip through kinema export's writer, and a message in
// the window names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "editor_harness.h"
#include "kinema/offline/load_gltf.h"

using kinema_test::Editor;


TEST(EditorWindow, ExportByMenuAndByCtrlEWritesEveryClipAndSaysWhere) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("editor_export");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip reach 2\nscrub 1\nset-angles 3 0 30 0\nkey-all\nset-limits 4 0 -30 0 0 30 0\n"
                           "wait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(3);

  const std::string by_menu = dir + "/by-menu.glb";
  ASSERT_TRUE(editor.choose("menu.file", "menu.file.export")) << editor.state()["ui"]["rects"].dump();
  editor.enter_path(by_menu);
  nlohmann::json s = editor.state();
  EXPECT_TRUE(std::filesystem::exists(by_menu));
  EXPECT_TRUE(kinema_test::has_message(s, "Exported " + by_menu)) << s["messages"].dump();
  editor.key("Return");  // dismisses the message
  editor.wait_frames(2);

  const std::string by_key = dir + "/by-key.gltf";
  editor.key("ctrl+e");
  editor.enter_path(by_key);
  s = editor.state();
  EXPECT_TRUE(std::filesystem::exists(by_key));
  EXPECT_TRUE(kinema_test::has_message(s, "Exported " + by_key)) << s["messages"].dump();
  editor.key("Return");
  editor.wait_frames(2);

  for (const std::string& file : {by_menu, by_key}) {
    const kinema::Model exported = kinema::load_gltf(file);
    ASSERT_EQ(exported.clips.size(), 2u) << file;
    EXPECT_EQ(exported.clips[1].name, "reach");
    EXPECT_EQ(exported.skeleton[4].xzx_max[1], 30.0) << "the joint limits travel in the extras";
  }
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}
