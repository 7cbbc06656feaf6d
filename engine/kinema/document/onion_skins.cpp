#include "kinema/document/onion_skins.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

std::string onion_settings_problem(const OnionSkins& onion) {
  if (onion.count < 1 || onion.count > kMaxOnionCount)
    return "count must be 1.." + std::to_string(kMaxOnionCount) + ", got " + std::to_string(onion.count);
  if (onion.step < 1 || onion.step > kMaxOnionStep)
    return "step must be 1.." + std::to_string(kMaxOnionStep) + ", got " + std::to_string(onion.step);
  if (!(onion.opacity > 0 && onion.opacity <= 1)) return "opacity must be in (0, 1], got " + std::to_string(onion.opacity);
  return "";
}

void onion_ghosts(const Document& doc, double rate, std::vector<OnionGhost>& ghosts) {
  const OnionSkins& onion = doc.display.onion;
  if (const std::string problem = onion_settings_problem(onion); !problem.empty())
    throw Error("onion skins", "settings", problem);
  if (!(rate > 0) || !std::isfinite(rate))
    throw Error("onion skins", "rate", "must be a positive number of frames per second, got " + std::to_string(rate));
  ghosts.clear();
  const double length = timeline_length(doc), now = doc.time;
  // Times nearest first, per side; a tolerance of a millionth of a frame keeps
  // a playhead on a key or on the clip's ends from losing or doubling a ghost.
  const double eps = 1e-6 / rate;
  std::vector<double> before, after;
  if (onion.by_keys) {
    std::vector<double> keys;
    for (const Track& track : doc.state.clip().tracks)
      for (const Keyframe& key : track.keys) keys.push_back(key.first);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (auto it = keys.rbegin(); it != keys.rend(); ++it)
      if (*it < now - eps) before.push_back(*it);
    for (double t : keys)
      if (t > now + eps) after.push_back(t);
    auto every_step = [&](std::vector<double>& side) {
      std::vector<double> kept;
      for (int k = 1; k <= onion.count && std::size_t(k * onion.step) <= side.size(); ++k)
        kept.push_back(side[k * onion.step - 1]);
      side = kept;
    };
    every_step(before);
    every_step(after);
  } else {
    for (int k = 1; k <= onion.count; ++k) {
      const double offset = k * onion.step / rate;
      if (now - offset >= -eps) before.push_back(std::max(0.0, now - offset));
      if (now + offset <= length + eps) after.push_back(std::min(length, now + offset));
    }
  }
  for (int k = int(std::max(before.size(), after.size())); k >= 1; --k) {
    if (std::size_t(k) <= before.size()) ghosts.push_back({before[k - 1], false, k});
    if (std::size_t(k) <= after.size()) ghosts.push_back({after[k - 1], true, k});
  }
}

void ghost_poses(const Document& doc, const std::vector<OnionGhost>& ghosts, std::vector<Transforms>& T,
                 std::vector<MorphWeights>& morphs) {
  T.resize(ghosts.size());
  morphs.resize(ghosts.size());
  if (ghosts.empty()) return;
  const Clip clip = engine_clip(doc, doc.state.current);
  Skeleton skeleton;
  for (std::size_t g = 0; g < ghosts.size(); ++g) {
    animate_skeleton_at(doc, clip, ghosts[g].time, skeleton);
    forward_kinematics(skeleton, T[g]);
    morphs[g] = animate_morphs_at(doc, clip, ghosts[g].time);
  }
}

}  // namespace kinema
