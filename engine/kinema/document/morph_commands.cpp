// The morph commands of commands.h: weights, keys, autokey.
#include <algorithm>
#include <cmath>

#include "kinema/document/commands.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

[[noreturn]] void reject(const std::string& command, const std::string& problem) {
  throw Error("edit", command, problem);
}

std::string morph_name(int set, int target) { return "morph " + std::to_string(set) + ":" + std::to_string(target); }

void check_morph(const DocumentState& s, int set, int target, const std::string& command) {
  if (set < 0 || set >= static_cast<int>(s.morph_weights.size()))
    reject(command, "morph set " + std::to_string(set) + " does not exist (the rig has " +
                        std::to_string(s.morph_weights.size()) + ")");
  if (target < 0 || target >= static_cast<int>(s.morph_weights[set].size()))
    reject(command, "morph set " + std::to_string(set) + " has no target " + std::to_string(target) + " (it has " +
                        std::to_string(s.morph_weights[set].size()) + ")");
}

void check_weight(double weight, const std::string& command) {
  if (!std::isfinite(weight)) reject(command, "the weight must be a finite number");
}

MorphTrack* morph_track_of(DocumentState& s, int set, int target) {
  for (MorphTrack& track : s.clip().morph_tracks)
    if (track.set == set && track.target == target) return &track;
  return nullptr;
}

MorphTrack& morph_track_for(DocumentState& s, int set, int target) {
  if (MorphTrack* track = morph_track_of(s, set, target)) return *track;
  MorphTrack track;
  track.set = set;
  track.target = target;
  std::vector<MorphTrack>& tracks = s.clip().morph_tracks;
  auto at = std::find_if(tracks.begin(), tracks.end(), [&](const MorphTrack& t) {
    return t.set > set || (t.set == set && t.target > target);
  });
  return *tracks.insert(at, track);
}

}  // namespace

Command set_morph_weight(int set, int target, double weight) {
  const std::string label = "Set weight of " + morph_name(set, target);
  return {label, "morph:" + std::to_string(set) + ":" + std::to_string(target), [=](DocumentState& s) {
            check_morph(s, set, target, label);
            check_weight(weight, label);
            s.morph_weights[set][target] = weight;
            s.morph_posed[set][target] = 1;
          }};
}

Command insert_morph_key(int set, int target, double weight, double time, const std::string& label) {
  return {label, "", [=](DocumentState& s) {
            check_morph(s, set, target, label);
            check_weight(weight, label);
            if (!std::isfinite(time) || time < 0 || time > s.clip().length)
              reject(label, "time " + std::to_string(time) + " s lies outside the clip [0, " +
                                std::to_string(s.clip().length) + "]");
            MorphTrack& track = morph_track_for(s, set, target);
            auto at = std::lower_bound(track.keys.begin(), track.keys.end(), time,
                                       [](const WeightKey& k, double t) { return k.first < t; });
            if (at != track.keys.end() && at->first == time)
              at->second = weight;
            else
              track.keys.insert(at, {time, weight});
            s.morph_weights[set][target] = weight;
            s.morph_posed[set][target] = 0;
          }};
}

Command delete_morph_keys(const std::vector<MorphKeyRef>& keys) {
  const std::string label = "Delete " + std::to_string(keys.size()) + " morph keys";
  return {label, "", [=](DocumentState& s) {
            for (const MorphKeyRef& key : keys) {
              check_morph(s, key.set, key.target, label);
              const MorphTrack* track = morph_track_of(s, key.set, key.target);
              if (!track || std::none_of(track->keys.begin(), track->keys.end(),
                                         [&](const WeightKey& k) { return k.first == key.time; }))
                reject(label, morph_name(key.set, key.target) + " has no key at " + std::to_string(key.time) + " s");
            }
            for (const MorphKeyRef& key : keys) {
              MorphTrack& track = *morph_track_of(s, key.set, key.target);
              auto at = std::find_if(track.keys.begin(), track.keys.end(),
                                     [&](const WeightKey& k) { return k.first == key.time; });
              if (at == track.keys.end()) continue;  // listed twice
              if (track.keys.size() == 1) s.morph_weights[key.set][key.target] = at->second;
              track.keys.erase(at);
            }
            std::vector<MorphTrack>& tracks = s.clip().morph_tracks;
            for (const MorphTrack& track : tracks)
              if (track.keys.empty()) s.morph_posed[track.set][track.target] = 0;
            tracks.erase(std::remove_if(tracks.begin(), tracks.end(), [](const MorphTrack& t) { return t.keys.empty(); }),
                         tracks.end());
          }};
}

Command edit_morph_keys(const std::vector<MorphKeyEdit>& edits, const std::string& label, const std::string& merge_key) {
  return {label, merge_key, [=](DocumentState& s) {
            // Every edit is checked against the keys as they are, then all are made at once.
            std::vector<std::pair<WeightKey*, WeightKey>> changes;
            for (const MorphKeyEdit& edit : edits) {
              check_morph(s, edit.key.set, edit.key.target, label);
              check_weight(edit.weight, label);
              if (!std::isfinite(edit.time) || edit.time < 0 || edit.time > s.clip().length)
                reject(label, "time " + std::to_string(edit.time) + " s lies outside the clip [0, " +
                                  std::to_string(s.clip().length) + "]");
              MorphTrack* track = morph_track_of(s, edit.key.set, edit.key.target);
              auto at = track ? std::find_if(track->keys.begin(), track->keys.end(),
                                             [&](const WeightKey& k) { return k.first == edit.key.time; })
                              : std::vector<WeightKey>::iterator();
              if (!track || at == track->keys.end())
                reject(label, morph_name(edit.key.set, edit.key.target) + " has no key at " +
                                  std::to_string(edit.key.time) + " s");
              changes.push_back({&*at, {edit.time, edit.weight}});
            }
            for (auto& [key, value] : changes) *key = value;
            for (MorphTrack& track : s.clip().morph_tracks) {
              std::sort(track.keys.begin(), track.keys.end(),
                        [](const WeightKey& a, const WeightKey& b) { return a.first < b.first; });
              for (std::size_t k = 1; k < track.keys.size(); ++k)
                if (track.keys[k].first == track.keys[k - 1].first)
                  reject(label, morph_name(track.set, track.target) + " would have two keys at " +
                                    std::to_string(track.keys[k].first) + " s");
            }
          }};
}

Command autokeyed_morph(const Command& weight_edit, int set, int target, double time) {
  const std::string label = weight_edit.label + " (autokey)";
  return {label, weight_edit.merge_key, [=](DocumentState& s) {
            weight_edit.apply(s);
            check_morph(s, set, target, label);
            insert_morph_key(set, target, s.morph_weights[set][target], time, label).apply(s);
          }};
}

}  // namespace kinema
