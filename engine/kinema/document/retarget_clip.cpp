#include "kinema/document/retarget_clip.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "kinema/offline/file_io.h"
#include "kinema/offline/parse_json.h"
#include "kinema/retargeting/bone_map.h"
#include "kinema/retargeting/retarget_job.h"
#include "kinema/runtime/bone_named.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"

namespace kinema {
namespace {

using json = nlohmann::json;

// Where the source clip says something: its keys and channel times, and a
// kFrameRate grid over [0, end] between them.
std::vector<double> sample_times(const Clip& clip) {
  const double end = clip.end();
  std::vector<double> times;
  const double grid = std::ceil(end * kFrameRate - 1e-9);
  if (!(grid <= static_cast<double>(kMaxRetargetSamples)))  // NaN too
    return std::vector<double>(kMaxRetargetSamples + 1, 0.0);  // RetargetJob::Validate names the limit
  const auto frames = static_cast<std::size_t>(std::max(grid, 0.0));
  for (std::size_t k = 0; k <= frames; ++k) times.push_back(std::min(end, static_cast<double>(k) / kFrameRate));
  for (const std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks})
    for (const Track& track : *tracks)
      for (const Keyframe& key : track.keys) times.push_back(key.first);
  if (clip.transforms)
    for (const TransformChannel& channel : clip.transforms->channels)
      times.insert(times.end(), channel.times.begin(), channel.times.end());
  times.erase(std::remove_if(times.begin(), times.end(), [&](double t) { return !(t >= 0 && t <= end); }), times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace

RetargetedClip retarget_clip(const Model& source, int clip, const Document& target, const std::vector<int>& map,
                             const std::string& name) {
  if (clip < 0 || clip >= static_cast<int>(source.clips.size()))
    throw Error(source.path, "clips", "no clip " + std::to_string(clip) + " (the file has " +
                                          std::to_string(source.clips.size()) + ")");
  const Clip& from = source.clips[clip];
  RetargetedClip out;
  const double target_leg = leg_length(target.state.skeleton), source_leg = leg_length(source.skeleton);
  if (target_leg > 0 && source_leg > 0) {
    out.root_scale = target_leg / source_leg;
  } else {
    out.notes.push_back(std::string("no thigh and shin found on the ") + (source_leg > 0 ? "target" : "source") +
                        ": the root moves as far as the source's");
  }
  RetargetJob job;
  job.source = &source.skeleton;
  job.source_pose = [&](double t, Transforms& T) {
    thread_local Skeleton posed;
    pose_at(source, clip, t, posed, T);
  };
  // The target's rest: the rig's bones with the document's angles for the bones left unmapped.
  job.target = &target.state.skeleton;
  job.map = map;
  job.times = sample_times(from);
  job.root_scale = out.root_scale;
  job.interpolation = Interpolation::Linear;
  job.Run();
  out.clip.name = name;
  out.clip.length = std::max(from.end(), 1.0 / kFrameRate);
  out.clip.tracks = std::move(job.tracks);
  out.clip.translation_tracks = std::move(job.translation_tracks);
  RetargetRecord record{source.path, from.name, {}};
  std::vector<std::string> unmapped;
  for (std::size_t b = 0; b < map.size(); ++b) {
    if (map[b] < 0) unmapped.push_back(target.state.skeleton[b].name);
    else record.bones.push_back({target.state.skeleton[b].name, source.skeleton[map[b]].name});
  }
  out.clip.retargeted = std::move(record);
  if (!unmapped.empty()) {
    std::string line = std::to_string(unmapped.size()) + " target bones keep their angles (no source bone):";
    for (const std::string& bone : unmapped) line += " " + bone;
    out.notes.push_back(line);
  }
  return out;
}

std::vector<int> recorded_bone_map(const RetargetRecord& record, const Skeleton& target, const Skeleton& source) {
  std::vector<int> map(target.size(), -1);
  for (const auto& [target_name, source_name] : record.bones) {
    const int t = bone_named(target, target_name), s = bone_named(source, source_name);
    if (t >= 0 && s >= 0 && std::find(map.begin(), map.end(), s) == map.end()) map[t] = s;
  }
  return map;
}

void read_bone_map_file(const std::string& path, const Skeleton& target, const Skeleton& source,
                        std::vector<int>& map) {
  const std::string text = read_file(path);
  const json root = parse_json(path, text);
  if (!root.is_object() || !root.contains("bones") || !root["bones"].is_object())
    throw Error(path, "bones", "expected {\"bones\": {\"TARGET\": \"SOURCE\" or null, ...}}");
  map.resize(target.size(), -1);
  for (const auto& [target_name, source_name] : root["bones"].items()) {
    const std::string place = "bones." + target_name;
    const int t = bone_named(target, target_name);
    if (t < 0) throw Error(path, place, "the target has no bone named \"" + target_name + "\"");
    if (source_name.is_null()) {
      map[t] = -1;
      continue;
    }
    if (!source_name.is_string()) throw Error(path, place, "must be a source bone's name or null");
    const int s = bone_named(source, source_name.get<std::string>());
    if (s < 0) throw Error(path, place, "the source has no bone named \"" + source_name.get<std::string>() + "\"");
    // A source bone the names gave to another target bone goes to this one.
    std::replace(map.begin(), map.end(), s, -1);
    map[t] = s;
  }
}

}  // namespace kinema
