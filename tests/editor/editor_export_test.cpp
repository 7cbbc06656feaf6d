// Export from the real editor under real X input: File > Export glTF... and
// Ctrl+E write every clip through kinema export's writer, and a message in
// the window names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "editor_harness.h"
#include "kinema/offline/load_gltf.h"

using kinema_test::Editor;

namespace {

// Types a path into the open export prompt, replacing the suggested one.
void enter_path(const Editor& editor, const std::string& path) {
  editor.wait_frames(2);
  editor.key("ctrl+a");
  editor.type(path);
  editor.key("Return");
  editor.wait_frames(2);
}

bool names_file(const nlohmann::json& s, const std::string& path) {
  for (const auto& m : s["messages"])
    if (m.get<std::string>().find("Exported " + path) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(EditorWindow, ExportByMenuAndByCtrlEWritesEveryClipAndSaysWhere) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("editor_export");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip reach 2\nscrub 1\nset-angles 3 0 30 0\nkey-all\nset-limits 4 0 -30 0 0 30 0\n"
                           "wait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(3);

  const std::string by_menu = dir + "/by-menu.glb";
  double x, y;
  ASSERT_TRUE(editor.centre("menu.file", x, y));
  editor.click(x, y);
  editor.wait_frames(2);
  ASSERT_TRUE(editor.centre("menu.file.export", x, y)) << editor.state()["ui"]["rects"].dump();
  editor.click(x, y);
  enter_path(editor, by_menu);
  nlohmann::json s = editor.state();
  EXPECT_TRUE(std::filesystem::exists(by_menu));
  EXPECT_TRUE(names_file(s, by_menu)) << s["messages"].dump();
  editor.key("Return");  // dismisses the message
  editor.wait_frames(2);

  const std::string by_key = dir + "/by-key.gltf";
  editor.key("ctrl+e");
  enter_path(editor, by_key);
  s = editor.state();
  EXPECT_TRUE(std::filesystem::exists(by_key));
  EXPECT_TRUE(names_file(s, by_key)) << s["messages"].dump();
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
