// Morph keys in a document: which weight is shown (the user's override, the
// clip's keys, the glTF channel, the document's weight), how keys
// interpolate, saving and reopening exactly, the reader's rejections, and
// the engine clip that `kinema pose` and export play. The rig is
// gltf_morph_rigs.h's morph_chain_rig: mesh "face" with targets "smile"
// (default 0.25) and "blink" (default 0), and a clip of 2 s whose LINEAR
// weights channel is (0, 0) at 0 s, (1, 0.5) at 1 s, (0.2, 1) at 2 s.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "engine/gltf_morph_rigs.h"
#include "kinema/document/document.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/document/morph_names.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"

using namespace kinema;

namespace {

constexpr int kFace = 0, kSmile = 0, kBlink = 1;

// A fresh folder holding the morph rig; returns the rig's path.
std::string morph_rig_file(const std::string& name) {
  const std::string path = kinema_test::scratch_dir("document_morphs_" + name) + "/rig.gltf";
  gltf_test::morph_chain_rig().write_gltf(path);
  return path;
}

Document morph_document(const std::string& name) {
  return make_document(std::make_shared<const Model>(load_gltf(morph_rig_file(name))));
}

MorphTrack track(int set, int target, Interpolation interpolation, std::vector<WeightKey> keys) {
  MorphTrack t;
  t.set = set;
  t.target = target;
  t.interpolation = interpolation;
  t.keys = std::move(keys);
  return t;
}

double shown_at(const Document& doc, double t, int target) {
  return animate_morphs_at(doc, engine_clip(doc, doc.state.current), t)[kFace][target];
}

void expect_rejected(const Document& doc, const std::string& text, const std::string& fragment) {
  Document copy = doc;
  try {
    document_from_json(text, "doc.kinema", copy);
    ADD_FAILURE() << "expected an error containing \"" << fragment << "\"";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("doc.kinema"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(DocumentMorphs, AFreshDocumentHoldsTheRigsDefaultWeightsAndNoOverrides) {
  const Document doc = morph_document("fresh");
  ASSERT_EQ(doc.state.morph_weights.size(), 1u);
  EXPECT_EQ(doc.state.morph_weights[kFace], (std::vector<double>{0.25, 0.0}));
  EXPECT_EQ(doc.state.morph_posed[kFace], (std::vector<char>{0, 0}));
  EXPECT_TRUE(doc.state.clip().morph_tracks.empty());
}

TEST(DocumentMorphs, UnkeyedTargetsFollowTheGltfChannel) {
  const Document doc = morph_document("channel");
  EXPECT_DOUBLE_EQ(shown_at(doc, 0.5, kSmile), 0.5);
  EXPECT_DOUBLE_EQ(shown_at(doc, 1.5, kBlink), 0.75);
}

TEST(DocumentMorphs, LinearKeysInterpolateAndOverrideTheChannelOnTheirTargetOnly) {
  Document doc = morph_document("linear");
  doc.state.clip().morph_tracks = {track(kFace, kBlink, Interpolation::Linear, {{0.0, 0.0}, {1.0, 0.8}, {2.0, 0.4}})};
  EXPECT_DOUBLE_EQ(shown_at(doc, 0.5, kBlink), 0.4);   // halfway from 0 to 0.8
  EXPECT_DOUBLE_EQ(shown_at(doc, 1.5, kBlink), 0.6);   // halfway from 0.8 to 0.4
  EXPECT_NEAR(shown_at(doc, 1.5, kSmile), 0.6, 1e-7);  // the channel's (float keys), halfway from 1 to 0.2
}

TEST(DocumentMorphs, CatmullRomKeysPassThroughEveryKeyAndCurveBetween) {
  Document doc = morph_document("catmull");
  doc.state.clip().morph_tracks = {track(kFace, kSmile, Interpolation::CatmullRom, {{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}})};
  EXPECT_DOUBLE_EQ(shown_at(doc, 1.0, kSmile), 1.0);
  // Segment [0, 1]: tangents 1 (one-sided) and 0 ((0 - 0) / 2); Hermite at s = 1/2:
  // 0.5·0 + 0.125·1 + 0.5·1 − 0.125·0 = 0.625.
  EXPECT_DOUBLE_EQ(shown_at(doc, 0.5, kSmile), 0.625);
  EXPECT_DOUBLE_EQ(shown_at(doc, 1.5, kSmile), 0.625);  // mirror image
}

TEST(DocumentMorphs, StepKeysHoldTheEarlierKey) {
  Document doc = morph_document("step");
  doc.state.clip().morph_tracks = {track(kFace, kSmile, Interpolation::Step, {{0.0, 0.3}, {1.0, 0.9}})};
  EXPECT_DOUBLE_EQ(shown_at(doc, 0.99, kSmile), 0.3);
  EXPECT_DOUBLE_EQ(shown_at(doc, 1.0, kSmile), 0.9);
}

TEST(DocumentMorphs, APosedWeightOverridesKeysAndChannelAtEveryTime) {
  Document doc = morph_document("posed");
  doc.state.clip().morph_tracks = {track(kFace, kBlink, Interpolation::Linear, {{0.0, 0.0}, {2.0, 1.0}})};
  doc.state.morph_weights[kFace] = {0.7, 0.9};
  doc.state.morph_posed[kFace] = {1, 1};
  for (const double t : {0.0, 0.5, 1.7}) {
    EXPECT_EQ(shown_at(doc, t, kSmile), 0.7);
    EXPECT_EQ(shown_at(doc, t, kBlink), 0.9);
  }
}

TEST(DocumentMorphs, AClipWithoutChannelOrKeysShowsTheDocumentsWeight) {
  Document doc = morph_document("still");
  doc.state.clips.push_back({"still", 1.0, {}, -1, {}, {}});
  doc.state.current = 1;
  doc.state.morph_weights[kFace] = {0.4, 0.1};
  EXPECT_EQ(shown_at(doc, 0.5, kSmile), 0.4);
  EXPECT_EQ(shown_at(doc, 0.5, kBlink), 0.1);
}

TEST(DocumentMorphs, ShownWeightsAreThoseAtThePlayhead) {
  Document doc = morph_document("playhead");
  doc.time = 0.5;
  EXPECT_EQ(shown_morph_weights(doc), animate_morphs_at(doc, engine_clip(doc, 0), 0.5));
}

TEST(DocumentMorphs, KeysRoundTripThroughSaveAndOpenBitForBit) {
  Document doc = morph_document("roundtrip");
  doc.state.clip().morph_tracks = {
      track(kFace, kSmile, Interpolation::Step, {{0.1 + 0.2, 1.0 / 3.0}, {1.9, -0.25}}),
      track(kFace, kBlink, Interpolation::CatmullRom, {{0.0, 1e-17}, {2.0, 1.5}})};
  doc.state.morph_weights[kFace] = {std::sqrt(0.5), 2.0 / 7.0};
  doc.state.morph_posed[kFace] = {1, 0};
  doc.state.clips.push_back({"extra", 1.0, {}, -1, {}, {}});
  doc.state.clips[1].morph_tracks = {track(kFace, kBlink, Interpolation::Linear, {{0.5, 0.125}})};
  const std::string path = std::filesystem::path(doc.rig->path).parent_path().string() + "/doc.kinema";
  save_document(doc, path);
  const Document back = open_document(path);
  EXPECT_EQ(back.state, doc.state);
  EXPECT_EQ(back.state.clips[0].morph_tracks[0].keys[0].first, 0.1 + 0.2);
  EXPECT_EQ(back.state.morph_weights[kFace][0], std::sqrt(0.5));
}

TEST(DocumentMorphs, StateComparisonSeesEveryMorphField) {
  const Document doc = morph_document("compare");
  Document other = doc;
  other.state.morph_weights[kFace][kBlink] = std::nextafter(0.0, 1.0);
  EXPECT_NE(other.state, doc.state);
  other = doc;
  other.state.morph_posed[kFace][kSmile] = 1;
  EXPECT_NE(other.state, doc.state);
  other = doc;
  other.state.clip().morph_tracks = {track(kFace, kSmile, Interpolation::Linear, {{0.0, 0.5}})};
  Document moved = other;
  EXPECT_NE(other.state, doc.state);
  moved.state.clip().morph_tracks[0].keys[0].second = 0.5000000000000001;
  EXPECT_NE(moved.state, other.state);
  moved.state.clip().morph_tracks[0].keys[0].second = 0.5;
  moved.state.clip().morph_tracks[0].interpolation = Interpolation::Step;
  EXPECT_NE(moved.state, other.state);
}

TEST(DocumentMorphs, DocumentsWithoutMorphFieldsOpenWithTheRigsWeights) {
  Document doc = morph_document("old");
  nlohmann::json saved = nlohmann::json::parse(document_to_json(doc, doc.rig->path + ".kinema"));
  saved.erase("morphs");
  for (nlohmann::json& clip : saved["clips"]) clip.erase("morph_tracks");
  doc.state.morph_weights[kFace] = {0.9, 0.9};  // to see the reader put the rig's back
  document_from_json(saved.dump(), "old.kinema", doc);
  EXPECT_EQ(doc.state.morph_weights[kFace], (std::vector<double>{0.25, 0.0}));
  EXPECT_EQ(doc.state.morph_posed[kFace], (std::vector<char>{0, 0}));
  EXPECT_TRUE(doc.state.clip().morph_tracks.empty());
}

TEST(DocumentMorphs, RejectsMorphKeysAndWeightsThatDoNotFitTheRig) {
  Document doc = morph_document("reject");
  doc.state.clip().morph_tracks = {track(kFace, kBlink, Interpolation::Linear, {{0.5, 0.5}})};
  const nlohmann::json good = nlohmann::json::parse(document_to_json(doc, doc.rig->path + ".kinema"));
  auto with = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = good;
    change(j);
    return j.dump();
  };
  auto key = [](nlohmann::json& j) -> nlohmann::json& { return j["clips"][0]["morph_tracks"][0]; };
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["set"] = 1; }), "clips[0].morph_tracks[0].set: no such morph set");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["target"] = 2; }), "clips[0].morph_tracks[0].target");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["target"] = -1; }), "no such target");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["interpolation"] = "cubic"; }), ".interpolation");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["keys"] = nlohmann::json::array(); }), "at least one key");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["keys"][0]["t"] = 2.5; }), "keys[0].t: lies outside the clip");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["keys"][0]["w"] = "half"; }), "keys[0].w: must be a number");
  expect_rejected(doc, with([&](nlohmann::json& j) { key(j)["keys"].push_back(key(j)["keys"][0]); }),
                  "two keys at the same time");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["clips"][0]["morph_tracks"].push_back(key(j)); }),
                  "a second track for the same morph target");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["morphs"].push_back(j["morphs"][0]); }), "morphs: lists 2 morph sets");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["morphs"][0]["name"] = "eyes"; }), "morphs[0].name: does not match");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["morphs"][0]["weights"] = {0.5}; }), "morphs[0].weights: needs one weight per target");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["morphs"][0]["weights"][1] = nullptr; }), "morphs[0].weights[1]: must be a number");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["morphs"][0]["posed"] = {true}; }), "morphs[0].posed");
  expect_rejected(doc, with([&](nlohmann::json& j) { j["morphs"][0]["posed"][0] = 1; }), "morphs[0].posed[0]: must be true or false");
}

TEST(DocumentMorphs, TheEngineClipAndDocumentModelPlayTheKeys) {
  Document doc = morph_document("model");
  doc.state.clip().morph_tracks = {track(kFace, kBlink, Interpolation::Linear, {{0.0, 0.2}, {2.0, 0.6}})};
  doc.state.morph_weights[kFace][kSmile] = 0.5;  // the document's weight: what the channel leaves alone (nothing here)
  const Model model = document_model(doc);
  EXPECT_EQ(model.morphs[kFace].default_weights, doc.state.morph_weights[kFace]);
  for (const double t : {0.0, 0.3, 1.0, 1.6, 2.0})
    EXPECT_EQ(morph_weights_at(model, 0, t), animate_morphs_at(doc, engine_clip(doc, 0), t)) << "t = " << t;
  EXPECT_DOUBLE_EQ(morph_weights_at(model, 0, 1.0)[kFace][kBlink], 0.4);
}

TEST(DocumentMorphs, AClipOfMorphKeysAloneSpansItsKeys) {
  Clip clip;
  clip.morph_tracks = {track(0, 0, Interpolation::Linear, {{0.5, 0.0}, {1.5, 1.0}})};
  EXPECT_EQ(clip.start(), 0.5);
  EXPECT_EQ(clip.end(), 1.5);
}

TEST(DocumentMorphs, ExportOfMorphKeysReimportsWithTheSameWeightsAtItsSamples) {
  Document doc = morph_document("export");
  doc.state.clip().morph_tracks = {track(kFace, kBlink, Interpolation::CatmullRom, {{0.0, 0.0}, {0.8, 0.9}, {2.0, 0.1}}),
                                   track(kFace, kSmile, Interpolation::Step, {{0.0, 0.2}, {1.0, 0.7}})};
  const Model model = document_model(doc);
  const std::string out = std::filesystem::path(doc.rig->path).parent_path().string() + "/out.gltf";
  const double fps = 60.0;
  export_gltf(model, {0}, fps, out, "");
  const Model back = load_gltf(out);
  ASSERT_EQ(back.morphs.size(), 1u);
  ASSERT_EQ(back.clips.size(), 1u);
  ASSERT_EQ(back.clips[0].morph_channels.size(), 1u);
  EXPECT_TRUE(back.clips[0].morph_tracks.empty());
  // Every frame is a sample (the Catmull-Rom track's), the step holds until its key.
  for (int k = 0; k <= 120; ++k) {
    const double t = static_cast<float>(k / fps);
    const MorphWeights expected = morph_weights_at(model, 0, t), got = morph_weights_at(back, 0, t);
    for (int target : {kSmile, kBlink})
      EXPECT_NEAR(got[kFace][target], expected[kFace][target], 1e-6) << "t = " << t << ", target " << target;
  }
  EXPECT_NEAR(morph_weights_at(back, 0, 0.999)[kFace][kSmile], 0.2, 1e-6);
}

TEST(DocumentMorphs, MorphSetsAndTargetsAreFoundByNameOrIndex) {
  const Document doc = morph_document("names");
  const std::vector<MorphSet>& sets = doc.rig->morphs;
  EXPECT_EQ(morph_set_index(sets, "face"), 0);
  EXPECT_EQ(morph_set_index(sets, "0"), 0);
  EXPECT_EQ(morph_set_index(sets, "1"), -1);
  EXPECT_EQ(morph_set_index(sets, "eyes"), -1);
  EXPECT_EQ(morph_target_index(sets[0], "blink"), 1);
  EXPECT_EQ(morph_target_index(sets[0], "1"), 1);
  EXPECT_EQ(morph_target_index(sets[0], "-1"), -1);
  EXPECT_EQ(morph_target_index(sets[0], ""), -1);
}
