#include "kinema/runtime/keyframes.h"

#include <algorithm>

#include "kinema/runtime/catmull_rom_interpolation.h"

namespace kinema {

Eigen::Vector3d sample_track(const Track& track, double t) {
  switch (track.interpolation) {
    case Interpolation::Linear: return linear_interpolation(track.keys, t);
    case Interpolation::Step: return step_interpolation(track.keys, t);
    case Interpolation::CatmullRom: break;
  }
  return catmull_rom_interpolation(track.keys, t);
}

double sample_morph_track(const MorphTrack& track, double t) {
  // The weight rides in the first angle, so every interpolation is the bones' own.
  thread_local Track angles;
  angles.interpolation = track.interpolation;
  angles.keys.resize(track.keys.size());
  for (std::size_t k = 0; k < track.keys.size(); ++k)
    angles.keys[k] = {track.keys[k].first, Eigen::Vector3d(track.keys[k].second, 0, 0)};
  return sample_track(angles, t).x();
}

int sort_keys_by_time(std::vector<WeightKey>& keys) {
  std::stable_sort(keys.begin(), keys.end(), [](const WeightKey& a, const WeightKey& b) { return a.first < b.first; });
  for (size_t k = 1; k < keys.size(); ++k)
    if (keys[k].first == keys[k - 1].first) return static_cast<int>(k);
  return -1;
}

int sort_keys_by_time(std::vector<Keyframe>& keys) {
  std::stable_sort(keys.begin(), keys.end(), [](const Keyframe& a, const Keyframe& b) { return a.first < b.first; });
  for (size_t k = 1; k < keys.size(); ++k)
    if (keys[k].first == keys[k - 1].first) return static_cast<int>(k);
  return -1;
}

const char* interpolation_name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::Linear: return "linear";
    case Interpolation::Step: return "step";
    case Interpolation::CatmullRom: break;
  }
  return "catmull-rom";
}

bool parse_interpolation(const std::string& name, Interpolation& interpolation) {
  for (const Interpolation candidate : {Interpolation::CatmullRom, Interpolation::Linear, Interpolation::Step}) {
    if (name == interpolation_name(candidate)) {
      interpolation = candidate;
      return true;
    }
  }
  return false;
}

}  // namespace kinema
