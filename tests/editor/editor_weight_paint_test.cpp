// Weight painting in the editor with real input: a drag over a bone-heat
// weighted tube paints the selected bone under the brush only, every row
// still sums to 1, the stroke is one undo step, and undo and redo give back
// the exact weights.
#include <gtest/gtest.h>

#include <fstream>

#include "editor_harness.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/offline/write_course_rig.h"
#include "kinema/rigging/bind_rig.h"
#include "test_assets.h"
#include "tube_rig.h"

namespace {

using kinema_test::Editor;

// A tube of four bones along +x, bound by bone heat, as a course rig.
std::string write_tube_rig(const std::string& dir) {
  kinema::Model mesh, skeleton;
  kinema_test::tube_rig(4.0, 0.3, 41, 24, 4, mesh.V, mesh.F, skeleton.skeleton);
  std::vector<std::string> notes;
  const kinema::Model rig = kinema::bind_rig(mesh, skeleton, 4, notes);
  kinema::write_course_rig(rig, dir + "/tube.json");
  return dir + "/tube.json";
}

TEST(EditorWeightPaint, ADragPaintsTheSelectedBoneUnderTheBrushOnlyAndUndoGivesBackTheExactWeights) {
  const std::string dir = kinema_test::scratch_dir("editor_weight_paint");
  const std::string path = write_tube_rig(dir);
  const kinema::Model rig = kinema::load_course_rig(path);
  std::ofstream(dir + "/setup.txt") << "select 1\npaint on\nbrush radius 0.04\nbrush strength 0.8\n";
  START_EDITOR(editor, path, dir, {"--script", dir + "/setup.txt"});
  nlohmann::json before = editor.state();
  ASSERT_TRUE(before["paint"]["on"].get<bool>());
  ASSERT_FALSE(before["document"].contains("painted_weights"));
  // Along bone 1, from a fifth to four fifths of it: its axis, seen through the tube's near side.
  const auto& tips = before["ui"]["tip_pixels"];
  const double x0 = tips[0][0].get<double>(), y0 = tips[0][1].get<double>();
  const double x1 = tips[1][0].get<double>(), y1 = tips[1][1].get<double>();
  editor.drag(x0 + 0.2 * (x1 - x0), y0 + 0.2 * (y1 - y0), x0 + 0.8 * (x1 - x0), y0 + 0.8 * (y1 - y0), 10);
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return !s["paint"]["stroking"].get<bool>() && s["undo_depth"] == 1; }))
      << editor.log();
  const nlohmann::json after = editor.state();
  ASSERT_TRUE(after["document"].contains("painted_weights")) << after["paint"].dump();
  const auto& rows = after["document"]["painted_weights"];
  const auto& stroke = after["paint"]["last_stroke"];
  EXPECT_EQ(stroke["bone"], 1);
  const double radius = stroke["radius"].get<double>();
  EXPECT_NEAR(radius, 0.04 * rig.skin.size, 1e-12);
  ASSERT_GE(stroke["dabs"].size(), 4u);  // the drag spans 0.6 of bone 1, the dabs a quarter radius apart
  EXPECT_GT(rows.size(), 20u);
  for (const auto& row : rows) {
    const int vertex = row[0].get<int>();
    // Under the brush: within its radius of one of the stroke's dabs.
    double nearest = 1e300;
    for (const auto& dab : stroke["dabs"])
      nearest = std::min(nearest, (rig.V.row(vertex).transpose() -
                                   Eigen::Vector3d(dab[0].get<double>(), dab[1].get<double>(), dab[2].get<double>()))
                                      .norm());
    EXPECT_LE(nearest, radius * (1 + 1e-9)) << "vertex " << vertex;
    double sum = 0, bone1 = 0;
    for (const auto& influence : row[1]) {
      sum += influence[1].get<double>();
      if (influence[0] == 1) bone1 = influence[1].get<double>();
    }
    EXPECT_NEAR(sum, 1.0, 1e-6) << "vertex " << vertex;
    EXPECT_GT(bone1, rig.W(vertex, 1)) << "vertex " << vertex;  // add raised bone 1
  }
  // Undo gives back the rig's own weights; redo the stroke's, bit for bit.
  editor.key("ctrl+z");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 0; }));
  EXPECT_FALSE(editor.state()["document"].contains("painted_weights"));
  editor.key("ctrl+shift+z");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 1; }));
  EXPECT_EQ(editor.state()["document"]["painted_weights"], rows);
}

TEST(EditorWeightPaint, AStrokeWithNoBoneSelectedSaysSoAndPaintsNothing) {
  const std::string dir = kinema_test::scratch_dir("editor_weight_paint_no_bone");
  const std::string path = write_tube_rig(dir);
  std::ofstream(dir + "/setup.txt") << "paint on\n";
  START_EDITOR(editor, path, dir, {"--script", dir + "/setup.txt"});
  const nlohmann::json before = editor.state();
  const auto& tips = before["ui"]["tip_pixels"];
  const double x = 0.5 * (tips[1][0].get<double>() + tips[2][0].get<double>());
  const double y = 0.5 * (tips[1][1].get<double>() + tips[2][1].get<double>());
  editor.drag(x - 10, y, x + 10, y, 4);
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return kinema_test::has_message(s, "Select a bone to paint its weights."); }));
  EXPECT_EQ(editor.state()["undo_depth"], 0);
  EXPECT_FALSE(editor.state()["document"].contains("painted_weights"));
}

}  // namespace
