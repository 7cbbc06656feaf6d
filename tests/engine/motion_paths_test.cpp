// Motion paths and onion skin times on the default scene: each path point is
// the tip forward kinematics gives at that frame, keys are flagged, and the
// ghosts sit where the settings say; both settings survive a .kinema file.
#include "kinema/document/motion_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "kinema/document/document_file.h"
#include "kinema/document/onion_skins.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/transformed_tips.h"
#include "test_assets.h"

using namespace kinema;

namespace {

Document figure_document() {
  static const auto rig =
      std::make_shared<const Model>(load_course_rig(kinema_test::source_path("assets/default/figure.json")));
  return make_document(rig);
}

// The tip the document shows for a bone with its playhead at t.
Eigen::Vector3d shown_tip(Document doc, int bone, double t) {
  doc.time = t;
  Skeleton skeleton;
  Transforms T;
  shown_pose(doc, skeleton, T);
  Eigen::VectorXi b(1);
  b << bone;
  return transformed_tips(skeleton, T, b);
}

}  // namespace

TEST(MotionPaths, EachPointIsTheShownTipAtItsFrame) {
  const Document doc = figure_document();
  const std::vector<int> bones = {2, 5, 9, static_cast<int>(doc.state.skeleton.size()) - 1};
  std::vector<MotionPath> paths;
  motion_paths(doc, bones, 30.0, paths);
  const int frames = path_frames(timeline_length(doc), 30.0);
  ASSERT_EQ(frames, static_cast<int>(std::lround(timeline_length(doc) * 30.0)));
  ASSERT_EQ(paths.size(), bones.size());
  for (std::size_t p = 0; p < bones.size(); ++p) {
    EXPECT_EQ(paths[p].bone, bones[p]);
    ASSERT_EQ(paths[p].points.size(), std::size_t(frames + 1));
    for (int k = 0; k <= frames; k += 7)
      EXPECT_LT((paths[p].points[k] - shown_tip(doc, bones[p], std::min(k / 30.0, timeline_length(doc)))).norm(), 1e-12)
          << "bone " << bones[p] << " frame " << k;
    EXPECT_LT((paths[p].points[frames] - shown_tip(doc, bones[p], timeline_length(doc))).norm(), 1e-12);
  }
  // A keyed bone's path moves; the root's tip (never keyed) stays.
  EXPECT_GT((paths[0].points[30] - paths[0].points[0]).norm(), 1e-3);
}

TEST(MotionPaths, FlagsThePointsAtTheBonesOwnKeys) {
  const Document doc = figure_document();
  std::vector<MotionPath> paths;
  motion_paths(doc, {2, 3, 0}, 30.0, paths);
  std::vector<int> keyed;
  for (std::size_t k = 0; k < paths[0].keyed.size(); ++k)
    if (paths[0].keyed[k]) keyed.push_back(int(k));
  EXPECT_EQ(keyed, (std::vector<int>{0, 30, 60, 90, 120}));  // bone 2 keys at 0, 1, 2, 3, 4 s
  keyed.clear();
  for (std::size_t k = 0; k < paths[1].keyed.size(); ++k)
    if (paths[1].keyed[k]) keyed.push_back(int(k));
  EXPECT_EQ(keyed, (std::vector<int>{0, 60, 120}));  // bone 3 keys at 0, 2, 4 s
  for (char flag : paths[2].keyed) EXPECT_EQ(flag, 0);  // the root has no track
}

TEST(MotionPaths, FollowAPosedBoneAsTheViewShowsIt) {
  Document doc = figure_document();
  doc.state.skeleton[2].xzx = Eigen::Vector3d(0, 40, 0);
  doc.state.posed[2] = 1;
  std::vector<MotionPath> paths;
  motion_paths(doc, {2}, 30.0, paths);
  EXPECT_LT((paths[0].points[45] - shown_tip(doc, 2, 1.5)).norm(), 1e-12);
  EXPECT_LT((paths[0].points[45] - paths[0].points[0]).norm(), 1e-12);  // posed: held at the user's angles
}

TEST(MotionPaths, RejectABoneOutOfRangeAndARateThatIsNotPositive) {
  const Document doc = figure_document();
  std::vector<MotionPath> paths;
  EXPECT_THROW(motion_paths(doc, {int(doc.state.skeleton.size())}, 30.0, paths), Error);
  EXPECT_THROW(motion_paths(doc, {-1}, 30.0, paths), Error);
  EXPECT_THROW(motion_paths(doc, {1}, 0.0, paths), Error);
  EXPECT_THROW(motion_paths(doc, {1}, std::nan(""), paths), Error);
}

TEST(OnionSkins, GhostsByFramesSitStepFramesApartInsideTheClip) {
  Document doc = figure_document();
  doc.display.onion = {true, 3, 2, false, 0.5};
  doc.time = 1.0;
  std::vector<OnionGhost> ghosts;
  onion_ghosts(doc, 30.0, ghosts);
  ASSERT_EQ(ghosts.size(), 6u);
  // Farthest first, before then after at each distance.
  EXPECT_NEAR(ghosts[0].time, 1.0 - 6 / 30.0, 1e-12);
  EXPECT_FALSE(ghosts[0].after);
  EXPECT_EQ(ghosts[0].distance, 3);
  EXPECT_NEAR(ghosts[1].time, 1.0 + 6 / 30.0, 1e-12);
  EXPECT_TRUE(ghosts[1].after);
  EXPECT_NEAR(ghosts[5].time, 1.0 + 2 / 30.0, 1e-12);
  EXPECT_EQ(ghosts[5].distance, 1);
  doc.time = 0.0;  // nothing before the clip's start
  onion_ghosts(doc, 30.0, ghosts);
  ASSERT_EQ(ghosts.size(), 3u);
  for (const OnionGhost& g : ghosts) EXPECT_TRUE(g.after);
}

TEST(OnionSkins, GhostsByKeysLandOnTheClipsKeyTimes) {
  Document doc = figure_document();
  doc.display.onion = {true, 2, 1, true, 0.5};
  doc.time = 2.0;  // on a key: that key is the playhead's, not a ghost's
  std::vector<OnionGhost> ghosts;
  onion_ghosts(doc, 30.0, ghosts);
  std::vector<double> times;
  for (const OnionGhost& g : ghosts) times.push_back(g.time);
  std::set<double> keys;
  for (const Track& track : doc.state.clip().tracks)
    for (const Keyframe& key : track.keys) keys.insert(key.first);
  auto at = keys.find(2.0);
  ASSERT_NE(at, keys.end());
  const double before1 = *std::prev(at), before2 = *std::prev(at, 2), after1 = *std::next(at), after2 = *std::next(at, 2);
  EXPECT_EQ(times, (std::vector<double>{before2, after2, before1, after1}));
}

TEST(OnionSkins, RejectSettingsOutOfRange) {
  Document doc = figure_document();
  std::vector<OnionGhost> ghosts;
  doc.display.onion = {true, 0, 1, false, 0.5};
  EXPECT_THROW(onion_ghosts(doc, 30.0, ghosts), Error);
  doc.display.onion = {true, 2, 0, false, 0.5};
  EXPECT_THROW(onion_ghosts(doc, 30.0, ghosts), Error);
  doc.display.onion = {true, 2, 1, false, 0.0};
  EXPECT_THROW(onion_ghosts(doc, 30.0, ghosts), Error);
}

TEST(AnimatorDisplay, SettingsRoundTripThroughADocumentFileAndMayBeAbsent) {
  Document doc = figure_document();
  doc.display.motion_paths = true;
  doc.display.onion = {true, 4, 3, true, 0.25};
  const std::string text = document_to_json(doc, "a.kinema");
  Document back = figure_document();
  document_from_json(text, "a.kinema", back);
  EXPECT_TRUE(back.display.motion_paths);
  EXPECT_TRUE(back.display.onion.on);
  EXPECT_EQ(back.display.onion.count, 4);
  EXPECT_EQ(back.display.onion.step, 3);
  EXPECT_TRUE(back.display.onion.by_keys);
  EXPECT_EQ(back.display.onion.opacity, 0.25);

  nlohmann::json older = nlohmann::json::parse(text);
  older["display"].erase("motion_paths");
  older["display"].erase("onion_skins");
  Document old_back = figure_document();
  old_back.display.motion_paths = true;
  document_from_json(older.dump(), "a.kinema", old_back);
  EXPECT_FALSE(old_back.display.motion_paths);
  EXPECT_FALSE(old_back.display.onion.on);
  EXPECT_EQ(old_back.display.onion.count, OnionSkins().count);

  nlohmann::json bad = nlohmann::json::parse(text);
  bad["display"]["onion_skins"]["count"] = 20;
  try {
    document_from_json(bad.dump(), "a.kinema", old_back);
    FAIL() << "a count of 20 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("display.onion_skins"), std::string::npos) << e.what();
  }
  bad["display"]["onion_skins"]["count"] = 2;
  bad["display"]["onion_skins"]["step_by"] = "seconds";
  EXPECT_THROW(document_from_json(bad.dump(), "a.kinema", old_back), Error);
}
