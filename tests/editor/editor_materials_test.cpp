// The real editor on a textured glTF quad (gltf_textured_quad.h): its texture
// shows in the viewport, and `display materials off` (View ▸ Materials) brings
// back the clay grey; the toggle is saved with the document.
#include <gtest/gtest.h>

#include <algorithm>

#include "editor_harness.h"
#include "engine/gltf_textured_quad.h"
#include "screenshot_pixels.h"

using kinema_test::Editor;

namespace {

// Pixels of a screenshot inside the 3D view (x0 y0 x1 y1, the panels left
// out) whose channels differ by more than 40: coloured, not grey.
int coloured_pixels(const std::string& png, const nlohmann::json& view) {
  int width = 0, height = 0;
  const std::vector<std::uint8_t> rgba = kinema_test::screenshot_pixels(png, width, height);
  int count = 0;
  for (int y = std::max(0, view[1].get<int>()); y < std::min(height, view[3].get<int>()); ++y)
    for (int x = std::max(0, view[0].get<int>()); x < std::min(width, view[2].get<int>()); ++x) {
      const std::uint8_t* p = &rgba[(std::size_t(y) * width + x) * 4];
      const auto [lo, hi] = std::minmax({p[0], p[1], p[2]});
      count += hi - lo > 40;
    }
  return count;
}

}  // namespace

TEST(EditorWindow, MaterialsShowTheTextureAndTheToggleBringsBackClay) {
  const std::string dir = kinema_test::scratch_dir("editor_materials");
  const std::string rig = dir + "/quad.gltf";
  gltf_test::textured_quad().write_gltf(rig);
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "display bones off\nframe-all\nwait-frames 2\nscreenshot " << dir << "/on.png\nwait-frames 2\n"
                        << "display materials off\nwait-frames 2\nscreenshot " << dir << "/off.png\nwait-frames 2\n"
                        << "save " << dir << "/quad.kinema\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(12);
  const nlohmann::json s = editor.state();
  EXPECT_EQ(s["document"]["display"]["materials"], false) << s["document"]["display"].dump();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
  // The quad covers a good part of the view: its texels are blue to orange; clay and the grid are grey.
  EXPECT_GT(coloured_pixels(dir + "/on.png", s["view_rect"]), 2000);
  EXPECT_EQ(coloured_pixels(dir + "/off.png", s["view_rect"]), 0);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
  // The saved document keeps the toggle.
  const nlohmann::json saved = nlohmann::json::parse(kinema::read_file(dir + "/quad.kinema"));
  EXPECT_EQ(saved["display"]["materials"], false);
}
