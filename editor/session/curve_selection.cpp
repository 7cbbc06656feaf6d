#include "editor/session/curve_selection.h"

#include <algorithm>

namespace kinema::editor {

namespace {

bool key_selected(const Document& doc, const KeyRef& key) {
  return std::find(doc.selected_keys.begin(), doc.selected_keys.end(), key) != doc.selected_keys.end();
}

bool has_entries(const Document& doc, const KeyRef& key) {
  return std::any_of(doc.selected_curve_keys.begin(), doc.selected_curve_keys.end(),
                     [&](const CurveKeyRef& p) { return p.key == key; });
}

// A key selected whole gets its three entries, so that it can lose one.
void spell_out(Document& doc, const KeyRef& key) {
  if (!key_selected(doc, key) || has_entries(doc, key)) return;
  for (int c = 0; c < 3; ++c) doc.selected_curve_keys.push_back({key, c});
}

}  // namespace

bool curve_point_selected(const Document& doc, const CurveKeyRef& point) {
  if (!key_selected(doc, point.key)) return false;
  if (!has_entries(doc, point.key)) return true;
  return std::find(doc.selected_curve_keys.begin(), doc.selected_curve_keys.end(), point) !=
         doc.selected_curve_keys.end();
}

std::vector<CurveKeyRef> selected_curve_points(const Document& doc, int bone, int channels) {
  std::vector<CurveKeyRef> points;
  const Track* track = find_track(doc.state, bone);
  if (!track) return points;
  for (const Keyframe& k : track->keys)
    for (int c = 0; c < 3; ++c) {
      const CurveKeyRef point{{bone, k.first}, c};
      if ((channels >> c & 1) && curve_point_selected(doc, point)) points.push_back(point);
    }
  return points;
}

void select_curve_points(Document& doc, const std::vector<CurveKeyRef>& points, bool add) {
  if (!add) {
    doc.selected_keys.clear();
    doc.selected_curve_keys.clear();
  }
  for (const CurveKeyRef& p : points) {
    if (curve_point_selected(doc, p)) continue;
    spell_out(doc, p.key);
    doc.selected_curve_keys.push_back(p);
    if (!key_selected(doc, p.key)) doc.selected_keys.push_back(p.key);
  }
}

void toggle_curve_point(Document& doc, const CurveKeyRef& point) {
  if (!curve_point_selected(doc, point)) {
    select_curve_points(doc, {point}, true);
    return;
  }
  spell_out(doc, point.key);
  std::vector<CurveKeyRef>& entries = doc.selected_curve_keys;
  entries.erase(std::remove(entries.begin(), entries.end(), point), entries.end());
  if (!has_entries(doc, point.key))
    doc.selected_keys.erase(std::remove(doc.selected_keys.begin(), doc.selected_keys.end(), point.key),
                            doc.selected_keys.end());
}

void prune_curve_selection(Document& doc) {
  std::vector<CurveKeyRef>& entries = doc.selected_curve_keys;
  entries.erase(std::remove_if(entries.begin(), entries.end(), [&](const CurveKeyRef& p) { return !key_selected(doc, p.key); }),
                entries.end());
}

}  // namespace kinema::editor
