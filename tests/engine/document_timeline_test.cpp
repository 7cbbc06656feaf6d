// The timeline's habits in the document: each clip's preview range and
// markers, and the autokey toggle, survive the .kinema file exactly; files
// written before them read with the defaults; bad values are rejected naming
// the file and the place; playback loops inside the preview range.
#include "kinema/document/document.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "kinema/document/document_file.h"
#include "kinema/runtime/error.h"

using namespace kinema;
using nlohmann::json;

namespace {

// Two unit bones and no file: enough for a document of two clips.
Document two_clip_document() {
  auto model = std::make_shared<Model>();
  model->path = "two.json";
  model->format = "course";
  for (int i = 0; i < 2; ++i) {
    Bone bone;
    bone.name = "bone" + std::to_string(i);
    bone.parent = i - 1;
    bone.weight_index = i;
    bone.length = 1.0;
    model->skeleton.push_back(bone);
  }
  Document doc = make_document(model);
  doc.state.clip().length = 2.0;
  doc.state.clips.push_back({"jump", 3.0, {}, -1, {}, {}});
  return doc;
}

Document busy_timeline() {
  Document doc = two_clip_document();
  doc.state.clips[0].preview = {true, 0.5, 1.0 / 3.0 + 1.0};
  doc.state.clips[0].markers = {{"contact", 0.2}, {"passing pose", 1.0 / 7.0}, {"F_30", 2.0}};
  doc.state.clips[1].markers = {{"take-off", 0.0}};
  doc.autokey = true;
  return doc;
}

json busy_json() { return json::parse(document_to_json(busy_timeline(), "doc.kinema")); }

// Reading `text` fails naming doc.kinema and a place containing `place`, and leaves the document alone.
void expect_rejected(const json& text, const std::string& place) {
  Document doc = two_clip_document();
  const DocumentState before = doc.state;
  try {
    document_from_json(text.dump(), "doc.kinema", doc);
    ADD_FAILURE() << "accepted a document with a bad " << place;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "doc.kinema");
    EXPECT_NE(e.place().find(place), std::string::npos) << e.what();
  }
  EXPECT_EQ(doc.state, before);
  EXPECT_FALSE(doc.autokey);
}

}  // namespace

TEST(DocumentTimeline, PreviewRangesMarkersAndAutokeySurviveSavingAndReading) {
  const Document doc = busy_timeline();
  Document back = two_clip_document();
  document_from_json(document_to_json(doc, "doc.kinema"), "doc.kinema", back);
  EXPECT_EQ(back.state, doc.state);
  EXPECT_TRUE(back.state.clips[0].preview.on);
  EXPECT_EQ(back.state.clips[0].preview.end, 1.0 / 3.0 + 1.0);
  EXPECT_FALSE(back.state.clips[1].preview.on);
  ASSERT_EQ(back.state.clips[0].markers.size(), 3u);
  EXPECT_EQ(back.state.clips[0].markers[1].name, "passing pose");
  EXPECT_EQ(back.state.clips[0].markers[1].time, 1.0 / 7.0);
  EXPECT_EQ(back.state.clips[1].markers[0].name, "take-off");
  EXPECT_TRUE(back.autokey);
}

TEST(DocumentTimeline, DocumentStatesDifferingOnlyInARangeOrAMarkerAreNotEqual) {
  const Document doc = busy_timeline();
  DocumentState other = doc.state;
  other.clips[0].preview.start = 0.25;
  EXPECT_NE(other, doc.state);
  other = doc.state;
  other.clips[0].markers[2].time = 1.5;
  EXPECT_NE(other, doc.state);
  other = doc.state;
  other.clips[1].markers[0].name = "land";
  EXPECT_NE(other, doc.state);
}

TEST(DocumentTimeline, AFileWrittenBeforeThemReadsWithNoRangeNoMarkersAndAutokeyOff) {
  json old = busy_json();
  for (json& clip : old["clips"]) {
    clip.erase("preview");
    clip.erase("markers");
  }
  old["playback"].erase("autokey");
  Document back = busy_timeline();
  document_from_json(old.dump(), "doc.kinema", back);
  for (const DocumentClip& clip : back.state.clips) {
    EXPECT_FALSE(clip.preview.on);
    EXPECT_TRUE(clip.markers.empty());
  }
  EXPECT_FALSE(back.autokey);
}

TEST(DocumentTimeline, RejectsAPreviewRangeOutsideItsClip) {
  json bad = busy_json();
  bad["clips"][1]["preview"] = {1.0, 3.5};
  expect_rejected(bad, "clips[1].preview");
  bad["clips"][1]["preview"] = {-0.1, 1.0};
  expect_rejected(bad, "clips[1].preview");
}

TEST(DocumentTimeline, RejectsAPreviewRangeThatEndsBeforeItStarts) {
  json bad = busy_json();
  bad["clips"][0]["preview"] = {1.0, 1.0};
  expect_rejected(bad, "clips[0].preview");
  bad["clips"][0]["preview"] = {1.5, 0.5};
  expect_rejected(bad, "clips[0].preview");
}

TEST(DocumentTimeline, RejectsAPreviewRangeThatIsNotTwoNumbers) {
  json bad = busy_json();
  bad["clips"][0]["preview"] = {0.5};
  expect_rejected(bad, "clips[0].preview");
  bad["clips"][0]["preview"] = {0.5, "end"};
  expect_rejected(bad, "clips[0].preview[1]");
}

TEST(DocumentTimeline, RejectsAMarkerOutsideItsClip) {
  json bad = busy_json();
  bad["clips"][0]["markers"][2]["t"] = 2.5;
  expect_rejected(bad, "clips[0].markers[2].t");
}

TEST(DocumentTimeline, RejectsTwoMarkersOfOneNameInAClip) {
  json bad = busy_json();
  bad["clips"][0]["markers"][2]["name"] = "contact";
  expect_rejected(bad, "clips[0].markers[2].name");
}

TEST(DocumentTimeline, AcceptsMarkersOfOneNameInDifferentClips) {
  json two = busy_json();
  two["clips"][1]["markers"][0]["name"] = "contact";
  Document back = two_clip_document();
  document_from_json(two.dump(), "doc.kinema", back);
  EXPECT_EQ(back.state.clips[1].markers[0].name, "contact");
}

TEST(DocumentTimeline, RejectsAnUnnamedMarkerAndMarkersThatAreNotAList) {
  json bad = busy_json();
  bad["clips"][0]["markers"][0]["name"] = "";
  expect_rejected(bad, "clips[0].markers[0].name");
  bad = busy_json();
  bad["clips"][0]["markers"][0].erase("t");
  expect_rejected(bad, "clips[0].markers[0]");
  bad = busy_json();
  bad["clips"][0]["markers"] = "contact";
  expect_rejected(bad, "clips[0].markers");
}

TEST(DocumentTimeline, RejectsAnAutokeyThatIsNotTrueOrFalse) {
  json bad = busy_json();
  bad["playback"]["autokey"] = 1;
  expect_rejected(bad, "playback.autokey");
}

TEST(DocumentTimeline, PlaybackLoopsInsideThePreviewRange) {
  Document doc = two_clip_document();
  doc.state.clip().preview = {true, 0.5, 1.5};
  doc.time = 1.25;
  bool playing = true;
  EXPECT_DOUBLE_EQ(advance_playhead(doc, 0.5, playing), 0.75);
  EXPECT_TRUE(playing);
  // Backwards from the start wraps to the range's end.
  doc.time = 0.75;
  doc.speed = -1.0;
  EXPECT_DOUBLE_EQ(advance_playhead(doc, 0.5, playing), 1.25);
}

TEST(DocumentTimeline, APlayheadOutsideThePreviewRangeEntersItWherePlayEnters) {
  Document doc = two_clip_document();
  doc.state.clip().preview = {true, 0.5, 1.5};
  doc.time = 0.0;
  bool playing = true;
  EXPECT_EQ(advance_playhead(doc, 0.1, playing), 0.5);
  EXPECT_TRUE(playing);
  doc.time = 1.9;
  doc.speed = -1.0;
  EXPECT_EQ(advance_playhead(doc, 0.1, playing), 1.5);
}

TEST(DocumentTimeline, WithoutLoopPlaybackStopsAtThePreviewRangesEnd) {
  Document doc = two_clip_document();
  doc.state.clip().preview = {true, 0.5, 1.5};
  doc.loop = false;
  doc.time = 1.25;
  bool playing = true;
  EXPECT_DOUBLE_EQ(advance_playhead(doc, 0.5, playing), 1.5);
  EXPECT_FALSE(playing);
  double start = 0, end = 0;
  playback_range(doc, start, end);
  EXPECT_EQ(start, 0.5);
  EXPECT_EQ(end, 1.5);
  doc.state.clip().preview = {};
  playback_range(doc, start, end);
  EXPECT_EQ(start, 0.0);
  EXPECT_EQ(end, 2.0);
}
