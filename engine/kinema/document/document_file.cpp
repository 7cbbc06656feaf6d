#include "kinema/document/document_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <nlohmann/json.hpp>

#include "kinema/document/onion_skins.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/parse_json.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/bone_named.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/parents_first_order.h"

namespace kinema {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxDocumentBytes = std::size_t(256) << 20;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Far beyond any hand-made document; they bound what a damaged or hostile file costs.
constexpr std::size_t kMaxClips = 10000, kMaxKeys = 1000000, kMaxMarkers = 10000, kMaxAddedBones = 10000;

json vec(const Eigen::Vector3d& v) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back(std::isfinite(v[i]) ? json(v[i]) : json(nullptr));
  return a;
}

std::string extension_of(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// Reads the document's fields with the place of each problem.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& place, const std::string& problem) const {
    throw Error(file_, place, problem);
  }

  const json& member(const json& object, const char* key, const std::string& place) const {
    if (!object.is_object()) fail(place, "must be an object");
    auto it = object.find(key);
    if (it == object.end()) fail(place, std::string("missing \"") + key + "\"");
    return *it;
  }

  double number(const json& v, const std::string& place) const {
    if (!v.is_number()) fail(place, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(place, "must be finite");
    return d;
  }

  int integer(const json& v, const std::string& place) const {
    if (!v.is_number_integer()) fail(place, "must be an integer");
    const auto i = v.get<long long>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) fail(place, "out of range");
    return static_cast<int>(i);
  }

  bool boolean(const json& v, const std::string& place) const {
    if (!v.is_boolean()) fail(place, "must be true or false");
    return v.get<bool>();
  }

  const json& array(const json& v, const std::string& place) const {
    if (!v.is_array()) fail(place, "must be a list");
    return v;
  }

  // null stands for `missing` (an infinite limit); otherwise a finite number.
  Eigen::Vector3d vector(const json& v, const std::string& place, double null_value = std::nan("")) const {
    if (!v.is_array() || v.size() != 3) fail(place, "must be a list of 3 numbers");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      const std::string at = place + "[" + std::to_string(i) + "]";
      if (v[i].is_null() && !std::isnan(null_value))
        out[i] = null_value;
      else
        out[i] = number(v[i], at);
    }
    return out;
  }

 private:
  std::string file_;
};

// A target's optional goals (documents written before them have none of
// these members, and read as a plain tip target): orientation (null or a unit
// quaternion w, x, y, z), pole (null or a point), chain (0: every ancestor, or
// at most the bones from the target's bone up to its root), weights
// ([position, rotation], finite and not negative).
void read_target_goals(const json& target, const std::string& at, const Skeleton& skeleton, const Reader& r,
                       IkTarget& t) {
  if (target.contains("orientation") && !target["orientation"].is_null()) {
    const json& q = target["orientation"];
    if (!q.is_array() || q.size() != 4) r.fail(at + ".orientation", "must be null or a list of 4 numbers");
    for (int i = 0; i < 4; ++i) t.orientation(i) = r.number(q[i], at + ".orientation[" + std::to_string(i) + "]");
    if (std::abs(t.orientation.norm() - 1.0) > 1e-4) r.fail(at + ".orientation", "must be a unit quaternion");
    t.oriented = true;
  }
  if (target.contains("pole") && !target["pole"].is_null()) {
    t.pole = r.vector(target["pole"], at + ".pole");
    t.has_pole = true;
  }
  if (target.contains("chain")) {
    t.chain = r.integer(target["chain"], at + ".chain");
    int depth = 0;
    for (int b = t.bone; b >= 0; b = skeleton[b].parent) ++depth;
    if (t.chain < 0 || t.chain > depth)
      r.fail(at + ".chain", "must be 0 (every ancestor) or at most " + std::to_string(depth) + " bones");
  }
  if (target.contains("weights")) {
    const json& w = r.array(target["weights"], at + ".weights");
    if (w.size() != 2) r.fail(at + ".weights", "must be [position, rotation]");
    t.position_weight = r.number(w[0], at + ".weights[0]");
    t.rotation_weight = r.number(w[1], at + ".weights[1]");
    if (t.position_weight < 0 || t.rotation_weight < 0) r.fail(at + ".weights", "must not be negative");
  }
}

std::string rig_reference(const json& root, const Reader& r) {
  const json& rig = r.member(root, "rig", "");
  if (!rig.is_string() || rig.get<std::string>().empty()) r.fail("rig", "must name the rig file");
  const std::string reference = rig.get<std::string>();
  if (fs::path(reference).is_absolute()) r.fail("rig", "must be relative to the document, not \"" + reference + "\"");
  return reference;
}

// A clip's tracks: keys in [0, length], one track per bone, sorted by bone;
// each key's value is the member `value` ("xzx" angles, "offset" for a
// translation track).
std::vector<Track> read_tracks(const Reader& r, const json& list, const std::string& place, double length,
                               std::size_t bones, const char* value = "xzx") {
  std::vector<Track> tracks;
  const json& items = r.array(list, place);
  std::size_t key_count = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string at = place + "[" + std::to_string(i) + "]";
    Track track;
    track.bone = r.integer(r.member(items[i], "bone", at), at + ".bone");
    if (track.bone < 0 || track.bone >= static_cast<int>(bones)) r.fail(at + ".bone", "no such bone");
    const json& name = r.member(items[i], "interpolation", at);
    if (!name.is_string() || !parse_interpolation(name.get<std::string>(), track.interpolation))
      r.fail(at + ".interpolation", "must be \"catmull-rom\", \"linear\" or \"step\"");
    const json& keys = r.array(r.member(items[i], "keys", at), at + ".keys");
    if (keys.empty()) r.fail(at + ".keys", "a track needs at least one key");
    key_count += keys.size();
    if (key_count > kMaxKeys) r.fail(at + ".keys", "more than " + std::to_string(kMaxKeys) + " keys in one clip");
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const std::string kat = at + ".keys[" + std::to_string(k) + "]";
      const double t = r.number(r.member(keys[k], "t", kat), kat + ".t");
      if (t < 0 || t > length) r.fail(kat + ".t", "lies outside the clip [0, " + std::to_string(length) + "]");
      track.keys.push_back({t, r.vector(r.member(keys[k], value, kat), kat + "." + value)});
    }
    if (sort_keys_by_time(track.keys) >= 0) r.fail(at + ".keys", "two keys at the same time");
    for (const Track& other : tracks)
      if (other.bone == track.bone) r.fail(at + ".bone", "a second track for the same bone");
    tracks.push_back(std::move(track));
  }
  std::sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) { return a.bone < b.bone; });
  return tracks;
}

// A bone's rest when the skeleton was edited: {"parent", "length", "T": the
// top three rows of rest_T}. The parent is -1 or any bone (reparenting leaves
// the order as it was); cycles are checked once every bone is read. rest_T
// must be rigid (a rotation within 1e-9, finite) and the length finite, and
// above zero for an added bone.
void read_rest(const Reader& r, const json& rest, const std::string& at, std::size_t i, std::size_t bones, bool added,
               Bone& bone) {
  const int parent = r.integer(r.member(rest, "parent", at), at + ".parent");
  if (parent < -1 || parent >= static_cast<int>(bones) || parent == static_cast<int>(i))
    r.fail(at + ".parent", "must be -1 or another of the " + std::to_string(bones) + " bones");
  const double length = r.number(r.member(rest, "length", at), at + ".length");
  if (length < 0 || (added && length == 0)) r.fail(at + ".length", "must be positive");
  const json& T = r.array(r.member(rest, "T", at), at + ".T");
  if (T.size() != 12) r.fail(at + ".T", "must hold 12 numbers, the top three rows of a 4×4 matrix");
  Eigen::Affine3d rest_T = Eigen::Affine3d::Identity();
  for (int k = 0; k < 12; ++k) rest_T.matrix()(k / 4, k % 4) = r.number(T[k], at + ".T[" + std::to_string(k) + "]");
  const Eigen::Matrix3d R = rest_T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0)
    r.fail(at + ".T", "is not a rotation and a translation");
  bone.parent = parent;
  bone.length = length;
  bone.rest_T = rest_T;
}

// Where a retargeted clip came from: an optional member, "retargeted":
// {"source": path relative to the document, "clip": name, "bones": [[target,
// source], ...]}, each target bone one of the rig's, named once.
void write_retarget_record(const DocumentClip& clip, const fs::path& folder, json& entry) {
  if (!clip.retargeted) return;
  json bones = json::array();
  for (const auto& [target, source] : clip.retargeted->bones) bones.push_back({target, source});
  const std::string source =
      fs::absolute(clip.retargeted->source).lexically_normal().lexically_relative(folder.lexically_normal()).generic_string();
  entry["retargeted"] = {{"source", source}, {"clip", clip.retargeted->clip}, {"bones", bones}};
}

void read_retarget_record(const Reader& r, const json& entry, const std::string& place, const fs::path& folder,
                          const Skeleton& rig, DocumentClip& clip) {
  if (!entry.contains("retargeted")) return;
  const std::string at = place + ".retargeted";
  const json& record = entry["retargeted"];
  const json& source = r.member(record, "source", at);
  if (!source.is_string() || source.get<std::string>().empty()) r.fail(at + ".source", "must name the source file");
  if (fs::path(source.get<std::string>()).is_absolute()) r.fail(at + ".source", "must be relative to the document");
  const json& name = r.member(record, "clip", at);
  if (!name.is_string()) r.fail(at + ".clip", "must be the source clip's name");
  const json& bones = r.array(r.member(record, "bones", at), at + ".bones");
  if (bones.size() > rig.size()) r.fail(at + ".bones", "more pairs than the rig has bones");
  RetargetRecord out;
  // Sets, not scans: a record may pair every one of thousands of bones.
  std::set<std::string> bone_names, paired;
  for (const Bone& b : rig) bone_names.insert(b.name);
  out.source = (folder / source.get<std::string>()).lexically_normal().string();
  out.clip = name.get<std::string>();
  for (std::size_t i = 0; i < bones.size(); ++i) {
    const std::string pair_at = at + ".bones[" + std::to_string(i) + "]";
    const json& pair = bones[i];
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string())
      r.fail(pair_at, "must be [target bone, source bone] names");
    const std::string target = pair[0].get<std::string>();
    if (!bone_names.count(target))
      r.fail(pair_at, "the rig has no bone named \"" + target + "\" (was the rig changed?)");
    if (!paired.insert(target).second) r.fail(pair_at, "bone \"" + target + "\" is paired twice");
    out.bones.push_back({target, pair[1].get<std::string>()});
  }
  clip.retargeted = std::move(out);
}

// A clip's morph keys: an optional member (documents saved before morph keys
// have none), "morph_tracks": [{"set", "target", "interpolation", "keys":
// [{"t", "w"}]}]. Each set and target is one of the rig's, at most one track
// per (set, target), each with at least one key, keys in [0, length] at
// distinct times, weights finite. Sorted by set, then target.
void write_morph_tracks(const DocumentClip& clip, json& entry) {
  json tracks = json::array();
  for (const MorphTrack& track : clip.morph_tracks) {
    json keys = json::array();
    for (const WeightKey& k : track.keys) keys.push_back({{"t", k.first}, {"w", k.second}});
    tracks.push_back({{"set", track.set}, {"target", track.target},
                      {"interpolation", interpolation_name(track.interpolation)}, {"keys", keys}});
  }
  entry["morph_tracks"] = tracks;
}

void read_morph_tracks(const Reader& r, const json& entry, const std::string& place, const std::vector<MorphSet>& sets,
                       DocumentClip& clip) {
  if (!entry.contains("morph_tracks")) return;
  const std::string list = place + ".morph_tracks";
  const json& items = r.array(entry["morph_tracks"], list);
  std::size_t key_count = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string at = list + "[" + std::to_string(i) + "]";
    MorphTrack track;
    track.set = r.integer(r.member(items[i], "set", at), at + ".set");
    if (track.set < 0 || track.set >= static_cast<int>(sets.size()))
      r.fail(at + ".set", "no such morph set (the rig has " + std::to_string(sets.size()) + ")");
    track.target = r.integer(r.member(items[i], "target", at), at + ".target");
    if (track.target < 0 || track.target >= static_cast<int>(sets[track.set].targets.size()))
      r.fail(at + ".target", "morph set " + sets[track.set].name + " has no such target (it has " +
                                 std::to_string(sets[track.set].targets.size()) + ")");
    const json& name = r.member(items[i], "interpolation", at);
    if (!name.is_string() || !parse_interpolation(name.get<std::string>(), track.interpolation))
      r.fail(at + ".interpolation", "must be \"catmull-rom\", \"linear\" or \"step\"");
    const json& keys = r.array(r.member(items[i], "keys", at), at + ".keys");
    if (keys.empty()) r.fail(at + ".keys", "a track needs at least one key");
    key_count += keys.size();
    if (key_count > kMaxKeys) r.fail(at + ".keys", "more than " + std::to_string(kMaxKeys) + " morph keys in one clip");
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const std::string kat = at + ".keys[" + std::to_string(k) + "]";
      const double t = r.number(r.member(keys[k], "t", kat), kat + ".t");
      if (t < 0 || t > clip.length) r.fail(kat + ".t", "lies outside the clip [0, " + std::to_string(clip.length) + "]");
      track.keys.push_back({t, r.number(r.member(keys[k], "w", kat), kat + ".w")});
    }
    if (sort_keys_by_time(track.keys) >= 0) r.fail(at + ".keys", "two keys at the same time");
    for (const MorphTrack& other : clip.morph_tracks)
      if (other.set == track.set && other.target == track.target)
        r.fail(at, "a second track for the same morph target");
    clip.morph_tracks.push_back(std::move(track));
  }
  std::sort(clip.morph_tracks.begin(), clip.morph_tracks.end(), [](const MorphTrack& a, const MorphTrack& b) {
    return a.set != b.set ? a.set < b.set : a.target < b.target;
  });
}

// The document's morph weights and overrides: an optional member (absent: the
// rig's default weights, nothing posed), "morphs": [{"name", "weights",
// "posed"}], one entry per morph set of the rig in its order, named as the
// set is, with one finite weight and one true/false per target.
void write_morph_state(const Document& doc, json& root) {
  json sets = json::array();
  for (std::size_t s = 0; s < doc.rig->morphs.size(); ++s) {
    json posed = json::array();
    for (const char p : doc.state.morph_posed[s]) posed.push_back(p != 0);
    sets.push_back({{"name", doc.rig->morphs[s].name}, {"weights", doc.state.morph_weights[s]}, {"posed", posed}});
  }
  root["morphs"] = sets;
}

// Painted weights: the rows the user painted, each [vertex, [[bone, weight],
// ...]] with its bones in increasing order (weights are floats: written in
// their shortest round-trip form, read back as the same floats).
void write_weights(const Document& doc, json& root) {
  if (!doc.state.weights) return;
  json rows = json::array();
  for (int j = 0; j < doc.state.weights->vertex_count(); ++j) {
    if (!doc.state.weights->painted(j)) continue;
    json influences = json::array();
    for (const Influence& influence : doc.state.weights->row(j))
      influences.push_back({influence.bone, static_cast<float>(influence.weight)});
    rows.push_back({j, influences});
  }
  root["painted_weights"] = rows;
}

void read_weights(const Reader& r, const json& root, const Document& doc, DocumentState& s) {
  const std::vector<int> document_bone = s.rig_bones ? s.rig_bones->document_bone : std::vector<int>();
  // Deleted rig bones leave the rig's weights read through the bones that took them.
  s.weights = s.rig_bones ? PaintedWeights::from_rig(doc.rig, document_bone) : nullptr;
  if (!root.contains("painted_weights")) return;
  const json& rows = r.array(root["painted_weights"], "painted_weights");
  const int vertices = static_cast<int>(doc.rig->V.rows());
  const int bones = static_cast<int>(s.skeleton.size());
  std::vector<std::pair<int, InfluenceRow>> changed;
  std::vector<char> seen(vertices, 0);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::string at = "painted_weights[" + std::to_string(k) + "]";
    const json& row = r.array(rows[k], at);
    if (row.size() != 2) r.fail(at, "must be [vertex, [[bone, weight], ...]]");
    const int vertex = r.integer(row[0], at + "[0]");
    if (vertex < 0 || vertex >= vertices)
      r.fail(at + "[0]", "vertex " + std::to_string(vertex) + " is not in the rig " + doc.rig->path + " (was the rig changed?)");
    if (seen[vertex]) r.fail(at + "[0]", "a second row for vertex " + std::to_string(vertex));
    seen[vertex] = 1;
    const json& influences = r.array(row[1], at + "[1]");
    if (influences.size() > static_cast<std::size_t>(bones)) r.fail(at + "[1]", "more influences than bones");
    InfluenceRow out;
    for (std::size_t i = 0; i < influences.size(); ++i) {
      const std::string place = at + "[1][" + std::to_string(i) + "]";
      const json& influence = r.array(influences[i], place);
      if (influence.size() != 2) r.fail(place, "must be [bone, weight]");
      const int bone = r.integer(influence[0], place + "[0]");
      if (bone < 0 || bone >= bones) r.fail(place + "[0]", "no bone " + std::to_string(bone));
      if (!out.empty() && bone <= out.back().bone) r.fail(place + "[0]", "bones must be listed once each, in increasing order");
      out.push_back({bone, r.number(influence[1], place + "[1]")});
    }
    changed.emplace_back(vertex, std::move(out));
  }
  s.weights = PaintedWeights::from_rig(doc.rig, document_bone)->with_rows(changed);
}

void read_morph_state(const Reader& r, const json& root, const Document& doc, DocumentState& s) {
  const std::vector<MorphSet>& rig = doc.rig->morphs;
  s.morph_weights = default_morph_weights(rig);
  s.morph_posed.clear();
  for (const MorphSet& set : rig) s.morph_posed.emplace_back(set.targets.size(), 0);
  if (!root.contains("morphs")) return;
  const json& sets = r.array(root["morphs"], "morphs");
  if (sets.size() != rig.size())
    r.fail("morphs", "lists " + std::to_string(sets.size()) + " morph sets but the rig " + doc.rig->path + " has " +
                         std::to_string(rig.size()) + " (was the rig changed?)");
  for (std::size_t i = 0; i < rig.size(); ++i) {
    const std::string at = "morphs[" + std::to_string(i) + "]";
    if (r.member(sets[i], "name", at) != rig[i].name)
      r.fail(at + ".name", "does not match morph set \"" + rig[i].name + "\" of the rig " + doc.rig->path +
                               " (was the rig changed?)");
    const json& weights = r.array(r.member(sets[i], "weights", at), at + ".weights");
    const json& posed = r.array(r.member(sets[i], "posed", at), at + ".posed");
    const std::size_t targets = rig[i].targets.size();
    if (weights.size() != targets) r.fail(at + ".weights", "needs one weight per target (" + std::to_string(targets) + ")");
    if (posed.size() != targets) r.fail(at + ".posed", "needs one true or false per target (" + std::to_string(targets) + ")");
    for (std::size_t t = 0; t < targets; ++t) {
      s.morph_weights[i][t] = r.number(weights[t], at + ".weights[" + std::to_string(t) + "]");
      s.morph_posed[i][t] = r.boolean(posed[t], at + ".posed[" + std::to_string(t) + "]");
    }
  }
}

// A clip's preview range and markers: optional members (documents saved
// before they existed have neither), "preview": null or [start, end] and
// "markers": [{"name", "t"}].
void write_timeline(const DocumentClip& clip, json& entry) {
  entry["preview"] = clip.preview.on ? json::array({clip.preview.start, clip.preview.end}) : json();
  json markers = json::array();
  for (const Marker& m : clip.markers) markers.push_back({{"name", m.name}, {"t", m.time}});
  entry["markers"] = markers;
}

void read_timeline(const Reader& r, const json& entry, const std::string& at, DocumentClip& clip) {
  const std::string range = "[0, " + std::to_string(clip.length) + "]";
  if (entry.contains("preview") && !entry["preview"].is_null()) {
    const json& p = entry["preview"];
    if (!p.is_array() || p.size() != 2) r.fail(at + ".preview", "must be null or [start, end]");
    clip.preview.on = true;
    clip.preview.start = r.number(p[0], at + ".preview[0]");
    clip.preview.end = r.number(p[1], at + ".preview[1]");
    if (clip.preview.start < 0 || clip.preview.end > clip.length)
      r.fail(at + ".preview", "lies outside the clip " + range);
    if (clip.preview.start >= clip.preview.end) r.fail(at + ".preview", "must start before it ends");
  }
  if (!entry.contains("markers")) return;
  const json& markers = r.array(entry["markers"], at + ".markers");
  if (markers.size() > kMaxMarkers) r.fail(at + ".markers", "more than " + std::to_string(kMaxMarkers) + " markers");
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const std::string mat = at + ".markers[" + std::to_string(i) + "]";
    Marker m;
    const json& name = r.member(markers[i], "name", mat);
    if (!name.is_string() || name.get<std::string>().empty()) r.fail(mat + ".name", "must be a non-empty name");
    m.name = name.get<std::string>();
    for (const Marker& other : clip.markers)
      if (other.name == m.name) r.fail(mat + ".name", "a second marker named \"" + m.name + "\"");
    m.time = r.number(r.member(markers[i], "t", mat), mat + ".t");
    if (m.time < 0 || m.time > clip.length) r.fail(mat + ".t", "lies outside the clip " + range);
    clip.markers.push_back(std::move(m));
  }
}

// Motion paths and onion skins (issue 11): optional on read, absent = off
// with the defaults, so version 2 files from before them still open.
void write_animator_display(const Display& display, json& out) {
  out["motion_paths"] = display.motion_paths;
  const OnionSkins& o = display.onion;
  out["onion_skins"] = {{"on", o.on}, {"count", o.count}, {"step", o.step},
                        {"step_by", o.by_keys ? "keys" : "frames"}, {"opacity", o.opacity}};
}

void read_animator_display(const Reader& r, const json& display, Display& out) {
  out.motion_paths = false;
  out.onion = OnionSkins();
  if (display.contains("motion_paths")) out.motion_paths = r.boolean(display["motion_paths"], "display.motion_paths");
  if (!display.contains("onion_skins")) return;
  const json& o = display["onion_skins"];
  const std::string place = "display.onion_skins";
  out.onion.on = r.boolean(r.member(o, "on", place), place + ".on");
  out.onion.count = r.integer(r.member(o, "count", place), place + ".count");
  out.onion.step = r.integer(r.member(o, "step", place), place + ".step");
  const json& by = r.member(o, "step_by", place);
  if (by != "frames" && by != "keys") r.fail(place + ".step_by", "must be \"frames\" or \"keys\"");
  out.onion.by_keys = by == "keys";
  out.onion.opacity = r.number(r.member(o, "opacity", place), place + ".opacity");
  if (const std::string problem = onion_settings_problem(out.onion); !problem.empty()) r.fail(place, problem);
}

}  // namespace

std::string document_to_json(const Document& doc, const std::string& path) {
  const fs::path folder = fs::absolute(fs::path(path)).parent_path();
  json root;
  root["format"] = "kinema-document";
  root["version"] = 2;
  root["rig"] = fs::absolute(doc.rig->path).lexically_normal().lexically_relative(folder.lexically_normal()).generic_string();
  json bones = json::array();
  const Skeleton& rig_bones = doc.rig->skeleton;
  const RigBones* kept = doc.state.rig_bones.get();
  // Each rig bone's parent as the document numbers it: -2 for one deleted, which no bone's parent equals.
  const auto rig_parent = [&](int rig_bone) {
    const int p = rig_bones[rig_bone].parent;
    return p < 0 || !kept ? p : kept->deleted[p] ? -2 : kept->document_bone[p];
  };
  if (kept) {
    json deleted = json::array();
    for (std::size_t r = 0; r < rig_bones.size(); ++r)
      if (kept->deleted[r]) {
        const int heir = kept->document_bone[r];
        deleted.push_back({{"name", rig_bones[r].name}, {"heir", heir < 0 ? json(nullptr) : json(doc.state.skeleton[heir].name)}});
      }
    root["deleted_rig_bones"] = deleted;
  }
  for (std::size_t i = 0; i < doc.state.skeleton.size(); ++i) {
    const Bone& b = doc.state.skeleton[i];
    json entry = {{"name", b.name}, {"xzx", vec(b.xzx)}, {"xzx_min", vec(b.xzx_min)},
                  {"xzx_max", vec(b.xzx_max)}, {"posed", doc.state.posed[i] != 0}};
    // Skeleton edits: a bone added here, or one of the rig's moved, reparented or renamed.
    const int rig_bone = rig_bone_of(doc.state, *doc.rig, static_cast<int>(i));
    const bool added = rig_bone < 0;
    if (added || b.parent != rig_parent(rig_bone) || b.rest_T.matrix() != rig_bones[rig_bone].rest_T.matrix() ||
        b.length != rig_bones[rig_bone].length) {
      json rest = json::array();
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 4; ++col) rest.push_back(b.rest_T.matrix()(row, col));
      entry["rest"] = {{"parent", b.parent}, {"length", b.length}, {"T", rest}};
    }
    if (!added && b.name != rig_bones[rig_bone].name) entry["rig_name"] = rig_bones[rig_bone].name;
    bones.push_back(std::move(entry));
  }
  root["bones"] = bones;
  write_morph_state(doc, root);
  const auto tracks_json = [&](const std::vector<Track>& tracks, const char* value) {
    json list = json::array();
    for (const Track& track : tracks) {
      json keys = json::array();
      for (const Keyframe& k : track.keys) keys.push_back({{"t", k.first}, {value, vec(k.second)}});
      list.push_back({{"bone", track.bone}, {"interpolation", interpolation_name(track.interpolation)}, {"keys", keys}});
    }
    return list;
  };
  json clips = json::array();
  for (const DocumentClip& clip : doc.state.clips) {
    json source = nullptr;
    if (clip.source >= 0) source = {{"index", clip.source}, {"name", doc.rig->clips[clip.source].name}};
    json entry = {{"name", clip.name}, {"length", clip.length}, {"source", source},
                  {"tracks", tracks_json(clip.tracks, "xzx")}};
    // Written only where there are some, so documents without root motion
    // stay readable by earlier versions of Kinema.
    if (!clip.translation_tracks.empty()) entry["translation_tracks"] = tracks_json(clip.translation_tracks, "offset");
    write_retarget_record(clip, folder, entry);
    write_morph_tracks(clip, entry);
    write_timeline(clip, entry);
    clips.push_back(std::move(entry));
  }
  root["clips"] = clips;
  root["clip"] = doc.state.current;
  json targets = json::array();
  for (const IkTarget& t : doc.state.targets)
    targets.push_back({{"bone", t.bone},
                       {"position", vec(t.position)},
                       {"pinned", t.pinned},
                       {"orientation", t.oriented ? json::array({t.orientation(0), t.orientation(1), t.orientation(2),
                                                                 t.orientation(3)})
                                                  : json()},
                       {"pole", t.has_pole ? vec(t.pole) : json()},
                       {"chain", t.chain},
                       {"weights", json::array({t.position_weight, t.rotation_weight})}});
  root["ik_targets"] = targets;
  write_weights(doc, root);
  root["camera"] = {{"target", vec(doc.camera.target)}, {"yaw", doc.camera.yaw}, {"pitch", doc.camera.pitch},
                    {"distance", doc.camera.distance}, {"fov", doc.camera.fov}};
  root["display"] = {{"mesh", doc.display.mesh}, {"wireframe", doc.display.wireframe}, {"bones", doc.display.bones},
                     {"weight_colours", doc.display.weight_colours}, {"materials", doc.display.materials},
                     {"skinning", skinning_method_name(doc.display.skinning)}};
  write_animator_display(doc.display, root["display"]);
  root["playback"] = {{"time", doc.time}, {"loop", doc.loop}, {"speed", doc.speed}, {"autokey", doc.autokey}};
  root["ik"] = {{"solver", doc.ik_solver}, {"iterations", doc.ik_iterations}};
  return root.dump(1) + "\n";
}

void document_from_json(const std::string& text, const std::string& path, Document& doc) {
  const Reader r(path);
  const json root = parse_json(path, text);
  if (!root.is_object() || !root.contains("format") || root["format"] != "kinema-document")
    r.fail("format", "not a Kinema document (expected \"format\": \"kinema-document\")");
  const int version = r.integer(r.member(root, "version", ""), "version");
  if (version != 1 && version != 2) r.fail("version", "only versions 1 and 2 are known");

  Document out = doc;  // filled completely, then swapped in
  const Skeleton& rig = doc.rig->skeleton;
  DocumentState& s = out.state;
  // Rig bones the user deleted: [{"name": the rig's name, "heir": the bone that took its weights, or null}].
  std::vector<char> deleted(rig.size(), 0);
  std::vector<std::string> heirs(rig.size());
  std::vector<char> heir_given(rig.size(), 0);
  if (root.contains("deleted_rig_bones")) {
    const json& list = r.array(root["deleted_rig_bones"], "deleted_rig_bones");
    if (list.size() > rig.size()) r.fail("deleted_rig_bones", "more bones than the rig has");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string at = "deleted_rig_bones[" + std::to_string(k) + "]";
      const json& name = r.member(list[k], "name", at);
      const int bone = name.is_string() ? bone_named(rig, name.get<std::string>()) : -1;
      if (bone < 0) r.fail(at + ".name", "must name a bone of the rig " + doc.rig->path + " (was the rig changed?)");
      if (deleted[bone]++) r.fail(at + ".name", "names a bone twice");
      const json& heir = r.member(list[k], "heir", at);
      if (!heir.is_null() && !heir.is_string()) r.fail(at + ".heir", "must be a bone's name or null");
      heir_given[bone] = heir.is_string();
      if (heir.is_string()) heirs[bone] = heir.get<std::string>();
    }
  }
  std::vector<int> surviving, position(rig.size(), -1);  // document bone -> rig bone, and back
  for (std::size_t k = 0; k < rig.size(); ++k)
    if (!deleted[k]) {
      position[k] = static_cast<int>(surviving.size());
      surviving.push_back(static_cast<int>(k));
    }
  const json& bones = r.array(r.member(root, "bones", ""), "bones");
  // Bones past the rig's are ones added in Kinema, each with its rest; without
  // one, the rig lost bones since the document was saved.
  const std::size_t from_rig = surviving.size();
  if (bones.size() < from_rig || (bones.size() > from_rig && !bones[from_rig].contains("rest")))
    r.fail("bones", "lists " + std::to_string(bones.size()) + " bones but the rig " + doc.rig->path + " has " +
                        std::to_string(from_rig) + (from_rig == rig.size() ? "" : " that were not deleted") +
                        " (was the rig changed?)");
  if (bones.size() > from_rig + kMaxAddedBones)
    r.fail("bones", "more than " + std::to_string(kMaxAddedBones) + " bones added to the rig's");
  if (bones.empty()) r.fail("bones", "a document keeps at least one bone");
  s.skeleton.assign(bones.size(), Bone());
  for (std::size_t i = 0; i < from_rig; ++i) {
    s.skeleton[i] = rig[surviving[i]];
    const int p = rig[surviving[i]].parent;
    s.skeleton[i].parent = p < 0 ? -1 : position[p];
  }
  s.posed.assign(bones.size(), 0);
  std::set<std::string> names;
  for (std::size_t i = 0; i < bones.size(); ++i) {
    const std::string at = "bones[" + std::to_string(i) + "]";
    const json& b = bones[i];
    const json& name = r.member(b, "name", at);
    if (!name.is_string() || name.get<std::string>().empty()) r.fail(at + ".name", "must be a bone's name");
    if (i < from_rig) {
      const Bone& of_rig = rig[surviving[i]];
      const json& rig_name = b.contains("rig_name") ? b["rig_name"] : name;
      if (rig_name != of_rig.name)
        r.fail(at + (b.contains("rig_name") ? ".rig_name" : ".name"),
               "does not match bone \"" + of_rig.name + "\" of the rig " + doc.rig->path + " (was the rig changed?)");
      if (of_rig.parent >= 0 && deleted[of_rig.parent] && !b.contains("rest"))
        r.fail(at, "its parent in the rig, \"" + rig[of_rig.parent].name + "\", was deleted: it needs its \"rest\"");
    } else if (!b.contains("rest")) {
      r.fail(at, "a bone added to the rig's needs its \"rest\"");
    }
    Bone& bone = s.skeleton[i];
    bone.name = name.get<std::string>();
    if (!names.insert(bone.name).second) r.fail(at + ".name", "a second bone named \"" + bone.name + "\"");
    if (b.contains("rest")) read_rest(r, b["rest"], at + ".rest", i, bones.size(), i >= from_rig, bone);
    bone.xzx_min = r.vector(r.member(b, "xzx_min", at), at + ".xzx_min", -kInf);
    bone.xzx_max = r.vector(r.member(b, "xzx_max", at), at + ".xzx_max", kInf);
    bone.xzx = r.vector(r.member(b, "xzx", at), at + ".xzx");
    for (int a = 0; a < 3; ++a) {
      if (bone.xzx_min[a] > bone.xzx_max[a]) r.fail(at, "a minimum exceeds its maximum");
      if (bone.xzx[a] < bone.xzx_min[a] || bone.xzx[a] > bone.xzx_max[a])
        r.fail(at + ".xzx", "angle " + std::to_string(a + 1) + " lies outside its limits");
    }
    s.posed[i] = r.boolean(r.member(b, "posed", at), at + ".posed");
  }
  try {
    parents_first_order(s.skeleton);
  } catch (const Error& e) {
    r.fail("bones", e.place() + ": " + e.problem());
  }
  s.rig_bones = nullptr;
  if (from_rig < rig.size()) {
    std::vector<int> document_bone(position);
    for (std::size_t k = 0; k < rig.size(); ++k)
      if (deleted[k] && heir_given[k]) {
        document_bone[k] = bone_named(s.skeleton, heirs[k]);
        if (document_bone[k] < 0) r.fail("deleted_rig_bones", "the heir of \"" + rig[k].name + "\", \"" + heirs[k] + "\", is none of the bones");
      }
    s.rig_bones = rig_bones_from(*doc.rig, deleted, document_bone);
  }
  read_morph_state(r, root, doc, s);
  s.clips.clear();
  s.current = 0;
  if (version == 1) {
    // Version 1 had one clip of keys, and glTF clips that played read-only.
    DocumentClip keys;
    keys.name = "keys";
    keys.length = r.number(r.member(root, "clip_length", ""), "clip_length");
    if (keys.length <= 0) r.fail("clip_length", "must be positive");
    keys.tracks = read_tracks(r, r.member(root, "tracks", ""), "tracks", keys.length, rig.size());
    s.clips.push_back(std::move(keys));
    const int played = r.integer(r.member(r.member(root, "playback", ""), "clip", "playback"), "playback.clip");
    if (played < -1 || played >= static_cast<int>(doc.rig->clips.size()) ||
        (played >= 0 && !doc.rig->clips[played].transforms))
      r.fail("playback.clip", "must be -1 (the keys) or one of the rig's glTF clips");
    for (const DocumentClip& clip : doc.state.clips)
      if (clip.source >= 0) {
        if (clip.source == played) s.current = static_cast<int>(s.clips.size());
        s.clips.push_back(clip);
      }
  } else {
    const json& clips = r.array(r.member(root, "clips", ""), "clips");
    if (clips.empty()) r.fail("clips", "a document needs at least one clip");
    if (clips.size() > kMaxClips) r.fail("clips", "more than " + std::to_string(kMaxClips) + " clips");
    for (std::size_t c = 0; c < clips.size(); ++c) {
      const std::string at = "clips[" + std::to_string(c) + "]";
      DocumentClip clip;
      const json& name = r.member(clips[c], "name", at);
      if (!name.is_string() || name.get<std::string>().empty()) r.fail(at + ".name", "must be a non-empty name");
      clip.name = name.get<std::string>();
      for (const DocumentClip& other : s.clips)
        if (other.name == clip.name) r.fail(at + ".name", "a second clip named \"" + clip.name + "\"");
      clip.length = r.number(r.member(clips[c], "length", at), at + ".length");
      if (clip.length <= 0) r.fail(at + ".length", "must be positive");
      const json& source = r.member(clips[c], "source", at);
      if (!source.is_null()) {
        clip.source = r.integer(r.member(source, "index", at + ".source"), at + ".source.index");
        const json& source_name = r.member(source, "name", at + ".source");
        if (clip.source < 0 || clip.source >= static_cast<int>(doc.rig->clips.size()) ||
            !doc.rig->clips[clip.source].transforms)
          r.fail(at + ".source", "the rig " + doc.rig->path + " has no glTF clip " + std::to_string(clip.source) +
                                     " (was the rig changed?)");
        if (!source_name.is_string() || source_name.get<std::string>() != doc.rig->clips[clip.source].name)
          r.fail(at + ".source.name", "does not match clip " + std::to_string(clip.source) + " \"" +
                                          doc.rig->clips[clip.source].name + "\" of the rig " + doc.rig->path +
                                          " (was the rig changed?)");
      }
      clip.tracks = read_tracks(r, r.member(clips[c], "tracks", at), at + ".tracks", clip.length, s.skeleton.size());
      if (clips[c].contains("translation_tracks"))
        clip.translation_tracks = read_tracks(r, clips[c]["translation_tracks"], at + ".translation_tracks",
                                              clip.length, s.skeleton.size(), "offset");
      read_morph_tracks(r, clips[c], at, doc.rig->morphs, clip);
      read_retarget_record(r, clips[c], at, fs::path(path).parent_path(), s.skeleton, clip);
      read_timeline(r, clips[c], at, clip);
      s.clips.push_back(std::move(clip));
    }
    s.current = r.integer(r.member(root, "clip", ""), "clip");
    if (s.current < 0 || s.current >= static_cast<int>(s.clips.size()))
      r.fail("clip", "must be the index of one of the document's clips");
  }

  read_weights(r, root, doc, s);
  s.targets.clear();
  const json& targets = r.array(r.member(root, "ik_targets", ""), "ik_targets");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string at = "ik_targets[" + std::to_string(i) + "]";
    IkTarget t;
    t.bone = r.integer(r.member(targets[i], "bone", at), at + ".bone");
    if (t.bone < 0 || t.bone >= static_cast<int>(s.skeleton.size())) r.fail(at + ".bone", "no such bone");
    for (const IkTarget& other : s.targets)
      if (other.bone == t.bone) r.fail(at + ".bone", "a second target on the same bone");
    t.position = r.vector(r.member(targets[i], "position", at), at + ".position");
    t.pinned = r.boolean(r.member(targets[i], "pinned", at), at + ".pinned");
    read_target_goals(targets[i], at, s.skeleton, r, t);
    s.targets.push_back(t);
  }

  const json& camera = r.member(root, "camera", "");
  out.camera.target = r.vector(r.member(camera, "target", "camera"), "camera.target");
  out.camera.yaw = r.number(r.member(camera, "yaw", "camera"), "camera.yaw");
  out.camera.pitch = r.number(r.member(camera, "pitch", "camera"), "camera.pitch");
  out.camera.distance = r.number(r.member(camera, "distance", "camera"), "camera.distance");
  out.camera.fov = r.number(r.member(camera, "fov", "camera"), "camera.fov");
  if (out.camera.distance <= 0) r.fail("camera.distance", "must be positive");
  if (out.camera.fov <= 0 || out.camera.fov >= 180) r.fail("camera.fov", "must lie in (0, 180) degrees");

  const json& display = r.member(root, "display", "");
  out.display.mesh = r.boolean(r.member(display, "mesh", "display"), "display.mesh");
  out.display.wireframe = r.boolean(r.member(display, "wireframe", "display"), "display.wireframe");
  out.display.bones = r.boolean(r.member(display, "bones", "display"), "display.bones");
  out.display.weight_colours = r.boolean(r.member(display, "weight_colours", "display"), "display.weight_colours");
  // Documents saved before materials were drawn lack the toggle: they show materials.
  if (display.is_object() && display.contains("materials"))
    out.display.materials = r.boolean(display["materials"], "display.materials");
  const json& skinning = r.member(display, "skinning", "display");
  if (!skinning.is_string() || !parse_skinning_method(skinning.get<std::string>(), out.display.skinning))
    r.fail("display.skinning", "must be \"lbs\" or \"dqs\"");
  read_animator_display(r, display, out.display);

  const json& playback = r.member(root, "playback", "");
  out.time = r.number(r.member(playback, "time", "playback"), "playback.time");
  out.loop = r.boolean(r.member(playback, "loop", "playback"), "playback.loop");
  out.speed = r.number(r.member(playback, "speed", "playback"), "playback.speed");
  // Documents saved before autokey existed lack it: off.
  out.autokey = playback.contains("autokey") && r.boolean(playback["autokey"], "playback.autokey");

  const json& ik = r.member(root, "ik", "");
  const json& solver = r.member(ik, "solver", "ik");
  if (!solver.is_string()) r.fail("ik.solver", "must be a solver name");
  out.ik_solver = solver.get<std::string>();
  out.ik_iterations = r.integer(r.member(ik, "iterations", "ik"), "ik.iterations");
  if (out.ik_iterations < 1 || out.ik_iterations > 100000) r.fail("ik.iterations", "must lie in [1, 100000]");

  out.path = path;
  out.selected_bone = -1;
  out.selected_keys.clear();
  out.playing = false;
  doc = std::move(out);
}

void save_document(Document& doc, const std::string& path) {
  write_file_atomically(path, document_to_json(doc, path));
  doc.path = path;
}

bool is_document_path(const std::string& path) { return extension_of(path) == ".kinema"; }

Document open_document(const std::string& path) {
  if (!is_document_path(path)) return make_document(std::make_shared<const Model>(load_model(path)));
  const std::string text = read_file(path, kMaxDocumentBytes);
  const Reader r(path);
  const json root = parse_json(path, text);
  const std::string reference = rig_reference(root, r);
  const fs::path folder = fs::path(path).parent_path();
  const std::string rig_path = (folder / reference).lexically_normal().string();
  if (!fs::exists(rig_path)) r.fail("rig", "the rig " + rig_path + " does not exist (was it moved or renamed?)");
  Document doc = make_document(std::make_shared<const Model>(load_model(rig_path)));
  document_from_json(text, path, doc);
  return doc;
}

}  // namespace kinema
