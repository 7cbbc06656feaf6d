// The real editor on a character holding a prop (a rigid part, gltf_rigid_rigs.h):
// a scripted session (the clip off, so angles drive the pose) poses, keys and
// drags an IK target on the prop's bone,
// checked against rotations worked out by hand from the documented rest frames.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "editor_harness.h"
#include "engine/gltf_rigid_rigs.h"

using kinema_test::Editor;

namespace {

Eigen::Vector3d vector_of(const nlohmann::json& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

TEST(EditorWindow, APropInAHandIsPosedKeyedAndMovedByIkLikeAJoint) {
  const std::string dir = kinema_test::scratch_dir("editor_rigid_part");
  const std::string rig = dir + "/prop.gltf";
  gltf_test::character_with_prop().write_gltf(rig);
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip keys\nselect 2\nset-angles 1 0 30 0\nset-angles 2 0 45 0\nwait-frames 1\nkey-all\nwait-frames 2\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  nlohmann::json s = editor.state();
  ASSERT_EQ(s["bones"], 3) << s["messages"].dump();
  EXPECT_EQ(s["vertices"], 9);

  // Rest frames (load_gltf.h): the hand at (1,0,0) along +x with +y from its bind frame, so it bends
  // about world z; the sword at (1.5,0,0) along +x, its +y the bind's +z, so it bends about world -y.
  const Eigen::Vector3d hand(1, 0, 0), sword(1.5, 0, 0);
  const double degree = M_PI / 180.0;
  const Eigen::Vector3d sword_bent =
      sword + Eigen::AngleAxisd(45 * degree, -Eigen::Vector3d::UnitY()) * Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d expected = hand + Eigen::AngleAxisd(30 * degree, Eigen::Vector3d::UnitZ()) * (sword_bent - hand);
  EXPECT_LT((vector_of(s["tips"][2]) - expected).norm(), 1e-9) << s["tips"][2].dump();
  bool keyed = false;
  const auto& tracks = s["document"]["clips"][s["document"]["clip"].get<int>()]["tracks"];
  for (const auto& track : tracks)
    if (track["bone"] == 2) keyed = track["keys"].size() == 1 && track["keys"][0]["xzx"][1] == 45.0;
  EXPECT_TRUE(keyed) << tracks.dump();

  // IK reaches for a point the sword's tip can get to by turning the hand and the sword.
  const std::string ik = dir + "/ik.txt";
  std::ofstream(ik) << "add-clip keys\nadd-target 2\ndrag-target 0 1.9 0.9 0.4 10\nwait-frames 3\n";
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  START_EDITOR(second, rig, dir, {"--script", ik});
  second.wait_frames(14);
  s = second.state();
  ASSERT_EQ(s["targets"].size(), 1u) << s["messages"].dump();
  EXPECT_LT((vector_of(s["targets"][0]["tip"]) - Eigen::Vector3d(1.9, 0.9, 0.4)).norm(), 1e-3) << s["targets"].dump();
  EXPECT_EQ(second.quit(), 0) << second.log();
  s = second.state();
  EXPECT_EQ(s["validation_messages"], 0) << second.log();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
}
