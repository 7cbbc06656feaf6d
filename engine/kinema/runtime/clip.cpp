#include "kinema/runtime/clip.h"

#include <algorithm>
#include <limits>

namespace kinema {

double Clip::start() const {
  if (length > 0) return 0.0;
  double t = transforms ? transforms->start : std::numeric_limits<double>::infinity();
  for (const Track& track : tracks)
    if (!track.keys.empty()) t = std::min(t, track.keys.front().first);
  for (const MorphChannel& channel : morph_channels) t = std::min(t, channel.times.front());
  for (const MorphTrack& track : morph_tracks)
    if (!track.keys.empty()) t = std::min(t, track.keys.front().first);
  for (const Track& track : translation_tracks)
    if (!track.keys.empty()) t = std::min(t, track.keys.front().first);
  return t == std::numeric_limits<double>::infinity() ? 0.0 : t;
}

double Clip::end() const {
  if (length > 0) return length;
  double t = transforms ? transforms->end : -std::numeric_limits<double>::infinity();
  for (const Track& track : tracks)
    if (!track.keys.empty()) t = std::max(t, track.keys.back().first);
  for (const MorphChannel& channel : morph_channels) t = std::max(t, channel.times.back());
  for (const MorphTrack& track : morph_tracks)
    if (!track.keys.empty()) t = std::max(t, track.keys.back().first);
  for (const Track& track : translation_tracks)
    if (!track.keys.empty()) t = std::max(t, track.keys.back().first);
  return t == -std::numeric_limits<double>::infinity() ? 0.0 : t;
}

void apply_clip(const Clip& clip, double t, Skeleton& skeleton) {
  if (clip.transforms) {
    thread_local Transforms motion;
    sample_bone_motion(*clip.transforms, skeleton, t, motion);
    for (std::size_t i = 0; i < skeleton.size(); ++i) skeleton[i].motion = motion[i];
  } else {
    for (Bone& bone : skeleton) bone.motion = Eigen::Affine3d::Identity();
  }
  for (const Track& track : clip.translation_tracks)
    if (!track.keys.empty())
      skeleton[track.bone].motion.pretranslate(sample_track(track, t));
  for (const Track& track : clip.tracks)
    if (!track.keys.empty()) skeleton[track.bone].xzx = sample_track(track, t);
}

void apply_clip_morphs(const Clip& clip, double t, MorphWeights& weights) {
  for (const MorphChannel& channel : clip.morph_channels) sample_morph_channel(channel, t, weights[channel.set].data());
  for (const MorphTrack& track : clip.morph_tracks)
    if (!track.keys.empty()) weights[track.set][track.target] = sample_morph_track(track, t);
}

}  // namespace kinema
