// The curve view's selection narrows the dope sheet's key selection (curve_selection.h).
#include "editor/session/curve_selection.h"

#include <gtest/gtest.h>

#include "kinema/document/commands.h"
#include "editor_test_rig.h"

using namespace kinema;
using namespace kinema::editor;

namespace {

// Bone 1 keyed at 0 and 0.5 s.
Document keyed_document() {
  Document doc = make_document(kinema_test::chain_rig());
  History history;
  history.execute(doc.state, insert_keys({1}, {Eigen::Vector3d(1, 2, 3)}, 0.0));
  history.execute(doc.state, insert_keys({1}, {Eigen::Vector3d(4, 5, 6)}, 0.5));
  return doc;
}

}  // namespace

TEST(CurveSelection, AKeySelectedInTheDopeSheetHasAllThreeAnglesSelected) {
  Document doc = keyed_document();
  doc.selected_keys = {{1, 0.5}};
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(curve_point_selected(doc, {{1, 0.5}, c}));
  EXPECT_FALSE(curve_point_selected(doc, {{1, 0.0}, 0}));
  EXPECT_EQ(selected_curve_points(doc, 1, 7).size(), 3u);
  EXPECT_EQ(selected_curve_points(doc, 1, 2).size(), 1u);  // bend only
}

TEST(CurveSelection, SelectingAPointSelectsItsKeyAndOnlyThatAngle) {
  Document doc = keyed_document();
  doc.selected_keys = {{1, 0.0}};
  select_curve_points(doc, {{{1, 0.5}, 2}}, false);
  ASSERT_EQ(doc.selected_keys.size(), 1u);
  EXPECT_EQ(doc.selected_keys[0], (KeyRef{1, 0.5}));
  EXPECT_TRUE(curve_point_selected(doc, {{1, 0.5}, 2}));
  EXPECT_FALSE(curve_point_selected(doc, {{1, 0.5}, 1}));
}

TEST(CurveSelection, AddingKeepsTheSelectionAndAWholeKeyStaysWhole) {
  Document doc = keyed_document();
  doc.selected_keys = {{1, 0.0}};  // whole, from the dope sheet
  select_curve_points(doc, {{{1, 0.5}, 0}, {{1, 0.0}, 1}}, true);
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(curve_point_selected(doc, {{1, 0.0}, c}));
  EXPECT_TRUE(curve_point_selected(doc, {{1, 0.5}, 0}));
  EXPECT_FALSE(curve_point_selected(doc, {{1, 0.5}, 1}));
  EXPECT_EQ(doc.selected_keys.size(), 2u);
}

TEST(CurveSelection, TogglingTheLastAngleOfAKeyDeselectsTheKey) {
  Document doc = keyed_document();
  select_curve_points(doc, {{{1, 0.5}, 1}}, false);
  toggle_curve_point(doc, {{1, 0.5}, 1});
  EXPECT_TRUE(doc.selected_keys.empty());
  EXPECT_TRUE(doc.selected_curve_keys.empty());
  toggle_curve_point(doc, {{1, 0.0}, 0});
  EXPECT_TRUE(curve_point_selected(doc, {{1, 0.0}, 0}));
  // Toggling one angle off a whole key leaves the other two.
  doc.selected_keys = {{1, 0.5}};
  doc.selected_curve_keys.clear();
  toggle_curve_point(doc, {{1, 0.5}, 0});
  EXPECT_FALSE(curve_point_selected(doc, {{1, 0.5}, 0}));
  EXPECT_TRUE(curve_point_selected(doc, {{1, 0.5}, 1}));
  EXPECT_TRUE(curve_point_selected(doc, {{1, 0.5}, 2}));
}

TEST(CurveSelection, EntriesOfKeysTheDopeSheetDeselectedArePruned) {
  Document doc = keyed_document();
  select_curve_points(doc, {{{1, 0.5}, 1}, {{1, 0.0}, 2}}, false);
  doc.selected_keys = {{1, 0.0}};  // the dope sheet kept one key
  prune_curve_selection(doc);
  ASSERT_EQ(doc.selected_curve_keys.size(), 1u);
  EXPECT_EQ(doc.selected_curve_keys[0].key, (KeyRef{1, 0.0}));
}
