// Documents with several clips, and glTF clips made editable without loss:
// they play their source exactly, bake without changing playback, keep their
// sources through .kinema files, and export back to glTF as they came.
#include "kinema/document/document.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "kinema/document/bake_clip.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace kinema;

namespace {

double model_size(const Model& m) { return (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm(); }

// The skinned mesh of clip k at time t, in double precision.
Eigen::MatrixXd skinned(const Model& m, int k, double t) {
  Skeleton posed;
  Transforms T;
  pose_at(m, k, t, posed, T);
  Eigen::MatrixXd U, NU;
  skin_reference(SkinningMethod::Lbs, m.skin, m.V, m.N, T, U, NU);
  return U;
}

// The skinned mesh the document shows at time t of its current clip.
Eigen::MatrixXd shown_mesh(const Document& doc) {
  Skeleton skeleton;
  Transforms T;
  shown_pose(doc, skeleton, T);
  Eigen::MatrixXd U, NU;
  skin_reference(SkinningMethod::Lbs, doc.rig->skin, doc.rig->V, doc.rig->N, T, U, NU);
  return U;
}

double max_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).rowwise().norm().maxCoeff(); }

// Every key time of a glTF clip's channels.
std::set<double> key_times(const Clip& clip) {
  std::set<double> times;
  for (const TransformChannel& channel : clip.transforms->channels) times.insert(channel.times.begin(), channel.times.end());
  return times;
}

// The shown mesh just after each of `times` (between keys, where an
// interpolation shows), the playhead moved there.
std::vector<Eigen::MatrixXd> meshes_after(Document& doc, const std::set<double>& times) {
  std::vector<Eigen::MatrixXd> meshes;
  for (const double t : times) {
    doc.time = t + 0.013;
    meshes.push_back(shown_mesh(doc));
  }
  return meshes;
}

std::string file_text_of(const std::string& path) { return read_file(path, 64u << 20); }

std::shared_ptr<const Model> fox() { return std::make_shared<const Model>(load_gltf(kinema_test::shared_asset("gltf/Fox/Fox.glb"))); }

}  // namespace

TEST(Document, OpeningAGltfRigMakesEveryClipEditableUnderItsName) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const Document doc = make_document(fox());
  ASSERT_EQ(doc.state.clips.size(), 3u);
  const char* names[] = {"Survey", "Walk", "Run"};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(doc.state.clips[k].name, names[k]);
    EXPECT_EQ(doc.state.clips[k].source, k);
    EXPECT_TRUE(doc.state.clips[k].tracks.empty());
    EXPECT_DOUBLE_EQ(doc.state.clips[k].length, doc.rig->clips[k].end());
  }
}

TEST(Document, AGltfClipPlaysItsSourceExactlyIncludingTheRootsTranslation) {
  // At 240 samples a second, between keys as at them, and after baking: no
  // sample strays from the source, so none can jump where the source does not.
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  Document doc = make_document(fox());
  const double size = model_size(*doc.rig);
  for (int k = 0; k < 6; ++k) {
    doc.state.current = k % 3;
    if (k >= 3) doc.state.clip().tracks = bake_clip(doc, k % 3);
    const int samples = static_cast<int>(doc.state.clip().length * 240);
    for (int i = 0; i <= samples; ++i) {
      const double t = doc.state.clip().length * i / samples;
      doc.time = t;
      // The source played as glTF defines it: G(joint) · IBM, no kinematic model in between.
      Transforms exact;
      sample_transform_animation(*doc.rig->clips[k % 3].transforms, t, exact);
      Eigen::MatrixXd U, NU;
      skin_reference(SkinningMethod::Lbs, doc.rig->skin, doc.rig->V, doc.rig->N, exact, U, NU);
      ASSERT_LT(max_distance(shown_mesh(doc), U), 1e-12 * size) << "clip " << k << " t " << t;
    }
  }
}

TEST(BakeClip, KeysEveryMovedBoneAtItsSourceKeyTimesAndLeavesPlaybackAsItWas) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  Document doc = make_document(fox());
  const double size = model_size(*doc.rig);
  doc.state.current = 1;  // Walk
  const std::set<double> times = key_times(doc.rig->clips[1]);
  const std::vector<Eigen::MatrixXd> before = meshes_after(doc, times);
  doc.state.clip().tracks = bake_clip(doc, 1);
  ASSERT_FALSE(doc.state.clip().tracks.empty());
  for (const Track& track : doc.state.clip().tracks) {
    EXPECT_EQ(track.interpolation, Interpolation::Linear);
    for (const Keyframe& key : track.keys) EXPECT_TRUE(times.count(key.first)) << "bone " << track.bone << " t " << key.first;
  }
  const std::vector<Eigen::MatrixXd> after = meshes_after(doc, times);
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_LT(max_distance(after[i], before[i]), 1e-12 * size) << "key " << i;
}

// A bone keyed before baking (a layer over the Walk) keeps its two keys and
// gets one at every source time between: a linear or step layer plays as
// before exactly, a Catmull-Rom one within what the added keys bend it.
TEST(BakeClip, ABoneKeyedBeforeBakingKeepsItsKeysAndGetsTheSourceTimes) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  for (const Interpolation interpolation : {Interpolation::Linear, Interpolation::Step, Interpolation::CatmullRom}) {
    Document doc = make_document(fox());
    const double size = model_size(*doc.rig);
    doc.state.current = 1;  // Walk
    History history;
    int bone = -1;
    for (std::size_t b = 0; b < doc.state.skeleton.size() && bone < 0; ++b)
      if (doc.state.skeleton[b].name == "b_LeftLeg02_016") bone = static_cast<int>(b);
    ASSERT_GE(bone, 0);
    history.execute(doc.state, insert_keys({bone}, {Eigen::Vector3d(10, 20, 0)}, 0.2));
    history.execute(doc.state, insert_keys({bone}, {Eigen::Vector3d(0, -15, 5)}, 0.6));
    for (Track& track : doc.state.clip().tracks) track.interpolation = interpolation;
    const std::vector<Keyframe> layer = find_track(doc.state, bone)->keys;
    const std::set<double> times = key_times(doc.rig->clips[1]);
    const std::vector<Eigen::MatrixXd> before = meshes_after(doc, times);
    doc.state.clip().tracks = bake_clip(doc, 1);
    const Track& track = *find_track(doc.state, bone);
    EXPECT_EQ(track.interpolation, interpolation);
    for (const Keyframe& key : layer)
      EXPECT_TRUE(std::any_of(track.keys.begin(), track.keys.end(), [&](const Keyframe& k) { return k == key; }));
    EXPECT_GE(track.keys.size(), layer.size() + 10);  // the Walk keys this leg 18 times
    double worst = 0.0;
    const std::vector<Eigen::MatrixXd> after = meshes_after(doc, times);
    for (std::size_t i = 0; i < after.size(); ++i) worst = std::max(worst, max_distance(after[i], before[i]));
    std::printf("a %s layer baked: playback moved by %.3g of the size\n", interpolation_name(interpolation), worst / size);
    EXPECT_LT(worst, (interpolation == Interpolation::CatmullRom ? 1e-3 : 1e-12) * size);
  }
}

TEST(BakeClip, ChangingOneBakedKeyMovesOnlyThatBoneAndOnlyNextToTheKey) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  Document doc = make_document(fox());
  doc.state.current = 2;  // Run
  doc.state.clip().tracks = bake_clip(doc, 2);
  const Document unedited = doc;
  Track* edited = nullptr;
  for (Track& track : doc.state.clip().tracks)
    if (track.keys.size() >= 5 && doc.state.skeleton[track.bone].parent >= 0) edited = &track;
  ASSERT_NE(edited, nullptr);
  const int bone = edited->bone;
  const double before = edited->keys[1].first, key = edited->keys[2].first, after = edited->keys[3].first;
  edited->keys[2].second += Eigen::Vector3d(5, 10, -5);

  // Each bone's motion as its parent sees it: T_parent⁻¹ · T_i.
  auto local = [](const Document& d, double t, int b) {
    Document at = d;
    at.time = t;
    Skeleton skeleton;
    Transforms T;
    shown_pose(at, skeleton, T);
    const int p = skeleton[b].parent;
    return Eigen::Affine3d(p < 0 ? T[b] : T[p].inverse() * T[b]);
  };
  for (const double t : {before + 0.25 * (key - before), key, key + 0.5 * (after - key)}) {
    EXPECT_GT((local(doc, t, bone).matrix() - local(unedited, t, bone).matrix()).norm(), 1e-3) << "t " << t;
    for (int b = 0; b < static_cast<int>(doc.state.skeleton.size()); ++b) {
      if (b == bone) continue;
      EXPECT_LT((local(doc, t, b).matrix() - local(unedited, t, b).matrix()).norm(), 1e-12) << "bone " << b << " t " << t;
    }
  }
  for (const double t : {before, after, after + 0.01})
    EXPECT_LT((local(doc, t, bone).matrix() - local(unedited, t, bone).matrix()).norm(), 1e-12) << "t " << t;
}

TEST(DocumentFile, ClipsAndTheirSourcesSurviveSavingAndOpening) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  Document doc = open_document(path);
  doc.state.clips[1].tracks = bake_clip(doc, 1);
  doc.state.clips.push_back({"wave", 2.5, {}, -1, {}, {}});
  Track wave;
  wave.bone = 5;
  wave.interpolation = Interpolation::Step;
  wave.keys = {{0.5, Eigen::Vector3d(0, 20, 0)}, {2.0, Eigen::Vector3d(10, -20, 0)}};
  doc.state.clips.back().tracks.push_back(wave);
  doc.state.current = 3;
  const std::string file = kinema_test::scratch_dir("document_clips_roundtrip") + "/fox.kinema";
  save_document(doc, file);
  const Document back = open_document(file);
  EXPECT_EQ(back.state, doc.state);
}

TEST(DocumentFile, AVersion1DocumentOpensWithItsKeysAsOneClip) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string file = kinema_test::scratch_dir("document_version_1") + "/arm.kinema";
  Document doc = open_document(rig);
  // Version 1 as the first editor wrote it: one clip of keys at the top level.
  nlohmann::json v1 = nlohmann::json::parse(document_to_json(doc, file));
  v1["version"] = 1;
  v1["clip_length"] = 6.5;
  v1["tracks"] = v1["clips"][0]["tracks"];
  v1["tracks"][0]["interpolation"] = "step";
  v1["playback"]["clip"] = -1;
  v1.erase("clips");
  v1.erase("clip");
  write_file_atomically(file, v1.dump());
  const Document back = open_document(file);
  ASSERT_EQ(back.state.clips.size(), 1u);
  EXPECT_EQ(back.state.clip().name, "keys");
  EXPECT_EQ(back.state.clip().length, 6.5);
  EXPECT_EQ(back.state.clip().tracks.size(), doc.state.clip().tracks.size());
  EXPECT_EQ(back.state.clip().tracks[0].interpolation, Interpolation::Step);
  EXPECT_EQ(back.state.clip().tracks[1].keys, doc.state.clip().tracks[1].keys);
}

namespace {

// A Fox document saved in `dir` next to a copy of the Fox, and its text.
std::string saved_fox_document(const std::string& dir) {
  std::filesystem::copy_file(kinema_test::shared_asset("gltf/Fox/Fox.glb"), dir + "/Fox.glb");
  Document doc = open_document(dir + "/Fox.glb");
  save_document(doc, dir + "/fox.kinema");
  return file_text_of(dir + "/fox.kinema");
}

}  // namespace

TEST(DocumentFile, AMissingRigIsAnErrorNamingTheDocumentAndTheRig) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("document_missing_rig");
  saved_fox_document(dir);
  std::filesystem::remove(dir + "/Fox.glb");
  try {
    open_document(dir + "/fox.kinema");
    ADD_FAILURE() << "opened a document whose rig is gone";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), dir + "/fox.kinema");
    EXPECT_NE(std::string(e.what()).find("Fox.glb"), std::string::npos) << e.what();
  }
}

TEST(DocumentFile, ARigWithOtherBonesIsAnErrorNamingBothFiles) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  REQUIRE_SHARED_ASSET(other, "gltf/RiggedFigure/RiggedFigure.gltf");
  const std::string dir = kinema_test::scratch_dir("document_changed_rig");
  saved_fox_document(dir);
  // The rig's file replaced by another rig under the same name.
  const Model figure = load_gltf(other);
  export_gltf(figure, {}, 60.0, dir + "/Fox.glb", "");
  try {
    open_document(dir + "/fox.kinema");
    ADD_FAILURE() << "opened a document whose rig has other bones";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), dir + "/fox.kinema");
    EXPECT_EQ(e.place(), "bones");
    EXPECT_NE(e.problem().find(dir + "/Fox.glb"), std::string::npos) << e.what();
  }
}

TEST(DocumentFile, AClipWhoseSourceTheRigNoLongerHasIsAnErrorNamingBothFiles) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("document_changed_clip");
  std::string text = saved_fox_document(dir);
  const std::string from = "\"name\": \"Walk\"";
  std::size_t at = text.find(from);
  at = text.find(from, at + 1);  // the source's name, after the clip's own
  ASSERT_NE(at, std::string::npos) << text.substr(0, 2000);
  write_file_atomically(dir + "/fox.kinema", text.replace(at, from.size(), "\"name\": \"Trot\""));
  try {
    open_document(dir + "/fox.kinema");
    ADD_FAILURE() << "opened a document whose source clip was renamed in the rig";
  } catch (const Error& e) {
    EXPECT_EQ(e.place(), "clips[1].source.name");
    EXPECT_NE(e.problem().find("Fox.glb"), std::string::npos) << e.what();
  }
}

TEST(DocumentFile, RejectsTwoClipsOfOneName) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("document_clip_names");
  std::string text = saved_fox_document(dir);
  const std::string from = "\"name\": \"Run\"";
  write_file_atomically(dir + "/fox.kinema", text.replace(text.find(from), from.size(), "\"name\": \"Walk\""));
  try {
    open_document(dir + "/fox.kinema");
    ADD_FAILURE() << "opened a document with two clips named Walk";
  } catch (const Error& e) {
    EXPECT_EQ(e.place(), "clips[2].name");
  }
}

TEST(ExportDocument, EveryFoxClipMadeEditableSavedAndExportedPlaysBackAsTheOriginal) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("export_fox_document");
  Document doc = open_document(path);
  for (int k = 0; k < 3; ++k) doc.state.clips[k].tracks = bake_clip(doc, k);
  save_document(doc, dir + "/fox.kinema");
  const Document reopened = open_document(dir + "/fox.kinema");
  export_gltf(document_model(reopened), {0, 1, 2}, 60.0, dir + "/fox.glb", "");
  const Model exported = load_gltf(dir + "/fox.glb");
  const Model& original = *doc.rig;
  const double size = model_size(original);
  ASSERT_EQ(exported.clips.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(exported.clips[k].name, original.clips[k].name);
    double worst = 0;
    for (const double t : key_times(original.clips[k]))
      worst = std::max(worst, max_distance(skinned(exported, k, t), skinned(original, k, t)));
    std::printf("%s: largest vertex deviation %.2e of the size at the source's key times\n",
                original.clips[k].name.c_str(), worst / size);
    EXPECT_LT(worst, 1e-6 * size) << original.clips[k].name;
  }
}

TEST(ExportDocument, JointLimitsIkTargetsAndClipLengthsComeBackFromTheExtras) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("export_document_extras");
  Document doc = open_document(path);
  doc.state.skeleton[3].xzx_min = Eigen::Vector3d(-30, -std::numeric_limits<double>::infinity(), -1.0 / 3.0);
  doc.state.skeleton[3].xzx_max = Eigen::Vector3d(30, 45.5, std::numeric_limits<double>::infinity());
  doc.state.targets.push_back({6, Eigen::Vector3d(1.5, 20.25, -3), true});
  doc.state.targets.push_back({9, Eigen::Vector3d(-1, 0, 1e-3), false});
  doc.state.clips.push_back({"hold", 4.25, {}, -1, {}, {}});
  export_gltf(document_model(doc), {0, 1, 2, 3}, 60.0, dir + "/fox.gltf", "");
  const Document back = open_document(dir + "/fox.gltf");
  for (std::size_t b = 0; b < doc.state.skeleton.size(); ++b) {
    EXPECT_EQ(back.state.skeleton[b].xzx_min, doc.state.skeleton[b].xzx_min) << "bone " << b;
    EXPECT_EQ(back.state.skeleton[b].xzx_max, doc.state.skeleton[b].xzx_max) << "bone " << b;
  }
  ASSERT_EQ(back.state.targets.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(back.state.targets[i].bone, doc.state.targets[i].bone);
    EXPECT_EQ(back.state.targets[i].position, doc.state.targets[i].position);
    EXPECT_EQ(back.state.targets[i].pinned, doc.state.targets[i].pinned);
  }
  ASSERT_EQ(back.state.clips.size(), 4u);
  EXPECT_EQ(back.state.clips[3].name, "hold");
  EXPECT_EQ(back.state.clips[3].length, 4.25);
}

TEST(ExportDocument, MalformedKinemaExtrasAreRejectedNamingThePlace) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("export_document_bad_extras");
  Document doc = open_document(path);
  doc.state.skeleton[3].xzx_min[0] = -30;
  doc.state.targets.push_back({6, Eigen::Vector3d(1, 2, 3), false});
  export_gltf(document_model(doc), {0}, 60.0, dir + "/good.gltf", "");
  const std::string good = file_text_of(dir + "/good.gltf");
  const std::pair<std::string, std::string> cases[] = {
      {"\"axis\": 0", "\"axis\": 3"}, {"\"min\": -30.0", "\"min\": \"low\""}, {"\"bone\": 6", "\"bone\": 99"},
      {"\"length\": ", "\"length\": -"}};
  for (const auto& [from, to] : cases) {
    std::string text = good;
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    write_file_atomically(dir + "/bad.gltf", text.replace(at, from.size(), to));
    try {
      load_gltf(dir + "/bad.gltf");
      ADD_FAILURE() << "accepted " << to;
    } catch (const Error& e) {
      EXPECT_NE(e.place().find("extras.kinema"), std::string::npos) << e.what();
    }
  }
}
