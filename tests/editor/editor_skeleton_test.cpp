// Skeleton editing in the editor with real input: Shift+clicks on an OBJ tube
// draw a chain of bones inside it, and dragging the selected bone's joint
// handle moves its joint under the mouse (its tip stays, the connected
// parent's tip follows) in one undo step, and undo gives back the exact
// skeleton; on the figure, the Skeleton panel's buttons extrude a finger,
// symmetrise it onto the other hand and reparent it from the parent list,
// and its Delete takes a bone of the rig, whose child and weights go to its
// parent, in one undo step.
#include <gtest/gtest.h>

#include <fstream>

#include "editor/viewport/camera.h"
#include "editor_harness.h"
#include "test_assets.h"
#include "tube_rig.h"

namespace {

using kinema_test::Editor;

constexpr double kLength = 4.0, kRadius = 0.3;

std::string write_tube_obj(const std::string& dir) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  kinema::Skeleton unused;
  kinema_test::tube_rig(kLength, kRadius, 41, 24, 1, V, F, unused);
  std::ofstream out(dir + "/tube.obj");
  out.precision(17);
  for (Eigen::Index i = 0; i < V.rows(); ++i) out << "v " << V(i, 0) << " " << V(i, 1) << " " << V(i, 2) << "\n";
  for (Eigen::Index f = 0; f < F.rows(); ++f) out << "f " << F(f, 0) + 1 << " " << F(f, 1) + 1 << " " << F(f, 2) + 1 << "\n";
  return dir + "/tube.obj";
}

// Where a rest-space point shows in the window, by the camera the dump's document has.
Eigen::Vector2d pixel_of(const nlohmann::json& s, const Eigen::Vector3d& p) {
  const auto& c = s["document"]["camera"];
  kinema::Camera camera;
  camera.target = Eigen::Vector3d(c["target"][0].get<double>(), c["target"][1].get<double>(), c["target"][2].get<double>());
  camera.yaw = c["yaw"].get<double>();
  camera.pitch = c["pitch"].get<double>();
  camera.distance = c["distance"].get<double>();
  camera.fov = c["fov"].get<double>();
  const auto& r = s["ui"]["view_rect"];
  const kinema::editor::ViewRect rect{r[0].get<double>(), r[1].get<double>(), r[2].get<double>(),
                                      r[3].get<double>(), r[4].get<double>(), r[5].get<double>()};
  Eigen::Vector2d px(-1, -1);
  EXPECT_TRUE(kinema::editor::project_to_pixel(camera, rect, p, px));
  return px;
}

// A bone's rest joint and tip from the dumped document (the rig's rest where the bone was not edited).
void rest_of(const nlohmann::json& bone, Eigen::Vector3d& joint, Eigen::Vector3d& tip) {
  const auto& T = bone["rest"]["T"];
  Eigen::Matrix<double, 3, 4> M;
  for (int k = 0; k < 12; ++k) M(k / 4, k % 4) = T[k].get<double>();
  joint = M.col(3);
  tip = joint + bone["rest"]["length"].get<double>() * M.col(0);
}

bool inside_tube(const Eigen::Vector3d& p) {
  return p.x() > 0 && p.x() < kLength && std::hypot(p.y(), p.z()) < kRadius;
}

TEST(EditorSkeleton, ShiftClicksDrawAChainInsideTheMeshAndAJointDragMovesItUnderTheMouse) {
  const std::string dir = kinema_test::scratch_dir("editor_skeleton");
  const std::string obj = write_tube_obj(dir);
  std::ofstream(dir + "/setup.txt") << "edit-skeleton on\nframe-all\n";
  START_EDITOR(editor, obj, dir, {"--script", dir + "/setup.txt"});
  const nlohmann::json before = editor.state();
  ASSERT_TRUE(before["skeleton_edit"]["on"].get<bool>());
  const std::size_t rig_bones = before["document"]["bones"].size();

  // Three Shift+clicks along the tube's axis (seen from outside, through its near wall).
  for (const double x : {0.6, 1.8, 3.0}) {
    const Eigen::Vector2d px = pixel_of(editor.state(), Eigen::Vector3d(x, 0, 0));
    editor.xdotool("keydown shift");
    editor.click(px.x(), px.y());
    editor.xdotool("keyup shift");
  }
  ASSERT_TRUE(editor.wait_until([&](const nlohmann::json& s) { return s["document"]["bones"].size() == rig_bones + 2; }))
      << editor.log();
  const nlohmann::json drawn = editor.state();
  EXPECT_EQ(drawn["undo_depth"], 2);
  Eigen::Vector3d j0, t0, j1, t1;
  rest_of(drawn["document"]["bones"][rig_bones], j0, t0);
  rest_of(drawn["document"]["bones"][rig_bones + 1], j1, t1);
  EXPECT_EQ(drawn["document"]["bones"][rig_bones + 1]["rest"]["parent"], rig_bones);
  for (const Eigen::Vector3d& p : {j0, t0, j1, t1}) EXPECT_TRUE(inside_tube(p)) << p.transpose();
  EXPECT_LT((t0 - j1).norm(), 1e-12);  // a chain
  EXPECT_NEAR(j0.x(), 0.6, 0.05);
  EXPECT_NEAR(t1.x(), 3.0, 0.05);

  // The second bone is selected: drag its joint handle 40 pixels down the screen.
  const auto& handles = drawn["skeleton_edit"]["handle_pixels"];
  ASSERT_EQ(handles.size(), 2u);
  const double hx = handles[0][0].get<double>(), hy = handles[0][1].get<double>();
  editor.drag(hx, hy, hx, hy + 40, 8);
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 3 && s["skeleton_edit"]["handle"] == -1; }))
      << editor.log();
  const nlohmann::json moved = editor.state();
  Eigen::Vector3d mj0, mt0, mj1, mt1;
  rest_of(moved["document"]["bones"][rig_bones], mj0, mt0);
  rest_of(moved["document"]["bones"][rig_bones + 1], mj1, mt1);
  EXPECT_GT((mj1 - j1).norm(), 0.05);       // the joint moved
  EXPECT_LT((mt1 - t1).norm(), 1e-12);      // its tip stayed
  EXPECT_LT((mt0 - mj1).norm(), 1e-12);     // the connected parent's tip came with it
  EXPECT_LT((mj0 - j0).norm(), 1e-12);
  const Eigen::Vector2d shown = pixel_of(moved, mj1);
  EXPECT_NEAR(shown.x(), hx, 2.0);
  EXPECT_NEAR(shown.y(), hy + 40, 2.0);

  // Undo the drag: the skeleton as drawn, bit for bit (the bind following a
  // moved joint is skeleton_editing_test.cpp's).
  editor.key("ctrl+z");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 2; })) << editor.log();
  EXPECT_EQ(editor.state()["document"]["bones"], drawn["document"]["bones"]);
}

// Clicks the named widget once it shows in the dump.
void click_widget(const Editor& editor, const std::string& name) {
  ASSERT_TRUE(editor.wait_until([&](const nlohmann::json& s) { return s["ui"]["rects"].contains(name); }))
      << name << "\n" << editor.log();
  double x, y;
  ASSERT_TRUE(editor.centre(name, x, y));
  editor.click(x, y);
}

TEST(EditorSkeleton, ThePanelExtrudesSymmetrisesAndReparentsTheSelectedBone) {
  const std::string dir = kinema_test::scratch_dir("editor_skeleton_panel");
  std::ofstream(dir + "/setup.txt") << "edit-skeleton on\nselect 7\n";  // hand_l
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), dir, {"--script", dir + "/setup.txt"});
  click_widget(editor, "inspector.skeleton");  // the section starts closed, below the window's fold
  editor.move(150, 300);
  for (int wheel = 0; wheel < 10; ++wheel) editor.xdotool("click 5");
  editor.wait_frames(3);
  click_widget(editor, "skeleton.extrude");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["document"]["bones"].size() == 17u; }))
      << editor.log();
  click_widget(editor, "skeleton.symmetrise");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["document"]["bones"].size() == 18u; }))
      << editor.log();
  const nlohmann::json mirrored = editor.state();
  const auto& bones = mirrored["document"]["bones"];
  EXPECT_EQ(bones[16]["name"], "hand_l.001");
  EXPECT_EQ(bones[17]["name"], "hand_r.001");
  EXPECT_EQ(bones[17]["rest"]["parent"], 11);  // hand_r
  Eigen::Vector3d left_joint, left_tip, right_joint, right_tip;
  rest_of(bones[16], left_joint, left_tip);
  rest_of(bones[17], right_joint, right_tip);
  const Eigen::Vector3d S(-1, 1, 1);
  EXPECT_LT((right_joint - left_joint.cwiseProduct(S)).norm(), 1e-12);
  EXPECT_LT((right_tip - left_tip.cwiseProduct(S)).norm(), 1e-12);
  EXPECT_EQ(mirrored["undo_depth"], 2);

  // The parent list: the finger goes under the head (bone 3), one undo step.
  click_widget(editor, "skeleton.parent");
  click_widget(editor, "skeleton.parent_item.3");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 3; })) << editor.log();
  const nlohmann::json reparented = editor.state();
  EXPECT_EQ(reparented["document"]["bones"][16]["rest"]["parent"], 3);
  EXPECT_EQ(reparented["document"]["bones"][16]["rest"]["T"], bones[16]["rest"]["T"]);  // it stays where it is
  editor.key("ctrl+z");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 2; })) << editor.log();
  EXPECT_EQ(editor.state()["document"]["bones"], bones);
}

TEST(EditorSkeleton, ThePanelDeletesABoneOfTheRigAndItsChildAndWeightsGoToItsParent) {
  const std::string dir = kinema_test::scratch_dir("editor_skeleton_delete");
  std::ofstream(dir + "/setup.txt") << "edit-skeleton on\nselect 6\n";  // forearm_l
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), dir, {"--script", dir + "/setup.txt"});
  click_widget(editor, "inspector.skeleton");
  editor.move(150, 300);
  for (int wheel = 0; wheel < 10; ++wheel) editor.xdotool("click 5");
  editor.wait_frames(3);
  const nlohmann::json before = editor.state();
  click_widget(editor, "skeleton.delete");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["document"]["bones"].size() == 15u; }))
      << editor.log();
  editor.wait_frames(3);  // drawn with the weights it gave the upper arm
  const nlohmann::json deleted = editor.state();
  const auto& bones = deleted["document"]["bones"];
  EXPECT_EQ(bones[6]["name"], "hand_l");
  EXPECT_EQ(bones[6]["rest"]["parent"], 5);  // upper_arm_l
  ASSERT_EQ(deleted["document"]["deleted_rig_bones"].size(), 1u);
  EXPECT_EQ(deleted["document"]["deleted_rig_bones"][0]["name"], "forearm_l");
  EXPECT_EQ(deleted["document"]["deleted_rig_bones"][0]["heir"], "upper_arm_l");
  EXPECT_EQ(deleted["selected_bone"], 5);
  EXPECT_EQ(deleted["undo_depth"], 1);
  editor.key("ctrl+z");
  ASSERT_TRUE(editor.wait_until([](const nlohmann::json& s) { return s["undo_depth"] == 0; })) << editor.log();
  EXPECT_EQ(editor.state()["document"]["bones"], before["document"]["bones"]);
  EXPECT_FALSE(editor.state()["document"].contains("deleted_rig_bones"));
}

}  // namespace
