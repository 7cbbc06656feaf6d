#pragma once
// The curve view's selection and how it relates to the dope sheet's.
//
// The dope sheet selects whole keys (Document::selected_keys, a KeyRef per
// key); the curve view selects single angles of keys (a CurveKeyRef: key and
// channel). One rule joins them: Document::selected_curve_keys only narrows
// selected_keys. A key in selected_keys with no entry there has all three
// angles selected (a key picked in the dope sheet shows its three points
// selected in the curves); a key with entries has only those angles selected;
// an entry whose key is not in selected_keys means nothing and is dropped.
// Selecting a curve point therefore also selects its key, so the dope sheet
// highlights it and Delete deletes it, as everywhere else.
#include <vector>

#include "kinema/document/document.h"

namespace kinema::editor {

// True when that angle of that key is selected (the rule above).
bool curve_point_selected(const Document& doc, const CurveKeyRef& point);

// The selected angles of a bone's keys among `channels` (a bit per channel:
// 1 twist 1, 2 bend, 4 twist 2), in key order then channel order.
std::vector<CurveKeyRef> selected_curve_points(const Document& doc, int bone, int channels);

// Selects `points`: with add, on top of the selection; without, instead of it.
void select_curve_points(Document& doc, const std::vector<CurveKeyRef>& points, bool add);

// Selects the point if it is not selected, else deselects it (and its key
// when it was the key's last selected angle).
void toggle_curve_point(Document& doc, const CurveKeyRef& point);

// Drops the entries whose key is no longer selected.
void prune_curve_selection(Document& doc);

}  // namespace kinema::editor
