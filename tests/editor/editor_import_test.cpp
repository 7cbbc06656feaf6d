// Files other than glTF opened in the real editor under real X input
// (File > Open..., then Ctrl+O): a malformed FBX gives a message naming the
// file and the editor goes on with its scene; a BVH then opens with its
// skeleton. Assimp reads in a child process of the editor (load_assimp.h).
// A glTF whose image is corrupt opens, drawn in its materials' colours, with a
// message naming the file and the image: textures decode on a worker thread
// after the first frames.
#include <gtest/gtest.h>

#include <fstream>

#include "editor_harness.h"
#include "engine/gltf_textured_quad.h"

using kinema_test::Editor;


TEST(EditorWindow, AMalformedFbxIsAMessageAndABvhThenOpensWithItsSkeleton) {
  const std::string dir = kinema_test::scratch_dir("editor_import");
  const std::string fbx = dir + "/broken.fbx", bvh = dir + "/walk.bvh";
  std::ofstream(fbx, std::ios::binary) << "Kaydara FBX Binary  " << std::string(3000, '\x7f');
  std::ofstream(bvh) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                        "  JOINT Spine\n  {\n    OFFSET 0 3 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                        "    End Site\n    {\n      OFFSET 0 2 0\n    }\n  }\n}\n"
                        "MOTION\nFrames: 2\nFrame Time: 0.04\n0 1 0 0 0 0 0 0 0\n0 1 0 10 20 30 5 0 0\n";
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), dir);
  editor.wait_frames(3);
  const std::size_t scene_bones = editor.state()["bones"].get<std::size_t>();

  ASSERT_TRUE(editor.choose("menu.file", "menu.file.open")) << editor.state()["ui"]["rects"].dump();
  editor.enter_path(fbx);
  nlohmann::json s = editor.state();
  EXPECT_TRUE(kinema_test::has_message(s, fbx)) << s["messages"].dump();
  EXPECT_EQ(s["bones"], scene_bones) << "the default scene stays open";
  editor.key("Return");  // dismisses the message
  editor.wait_frames(2);

  editor.key("ctrl+o");
  editor.enter_path(bvh);
  s = editor.state();
  EXPECT_EQ(s["bones"], 3) << s["messages"].dump();  // Hips, Spine and the end site
}

TEST(EditorWindow, AGltfWithACorruptImageOpensWithItsColoursAndAMessageNamingTheImage) {
  const std::string dir = kinema_test::scratch_dir("editor_corrupt_image");
  gltf_test::GltfFile f = gltf_test::textured_quad();
  const std::string png = gltf_test::png_rgba(4, 4, gltf_test::quad_texels());
  f.doc["images"][0] = {{"bufferView", f.add_view(png.substr(0, png.size() - 30))}, {"mimeType", "image/png"}};
  const std::string quad = dir + "/quad.gltf";
  f.write_gltf(quad);
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), dir);
  editor.wait_frames(3);
  const std::size_t scene_bones = editor.state()["bones"].get<std::size_t>();
  editor.key("ctrl+o");
  editor.enter_path(quad);
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return !s["textures"]["pending"].get<bool>(); }));
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(kinema_test::has_message(s, quad + ": images[0]: cannot be decoded")) << s["messages"].dump();
  EXPECT_TRUE(kinema_test::has_message(s, "(drawn without it)")) << s["messages"].dump();
  EXPECT_NE(s["bones"], scene_bones) << "the quad opened";
  EXPECT_NE(s["document"].dump().find("quad.gltf"), std::string::npos) << s["document"].dump();
  editor.key("Return");
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

// The Fox's PNG takes tens of milliseconds to decode: the editor draws frames
// before it (the mesh in its material's colour), then with it.
TEST(EditorWindow, TheFirstFramesComeBeforeTheTexturesHaveDecoded) {
  REQUIRE_SHARED_ASSET(rig, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("editor_textures_later");
  START_EDITOR(editor, rig, dir);
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return !s["textures"]["pending"].get<bool>(); }));
  const nlohmann::json s = editor.state();
  EXPECT_GT(s["textures"]["from_frame"].get<long>(), 1) << "the first frame waited for the textures";
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}
