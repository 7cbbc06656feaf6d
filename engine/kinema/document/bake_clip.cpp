#include "kinema/document/bake_clip.h"

#include <algorithm>

namespace kinema {

std::vector<Track> bake_clip(const Document& doc, int clip) {
  const DocumentClip& authored = doc.state.clips.at(clip);
  std::vector<Track> tracks = authored.tracks;
  if (authored.source < 0) return tracks;
  const std::shared_ptr<const TransformAnimation> played = source_animation(doc, clip);
  const TransformAnimation& animation = *played;
  const Skeleton& skeleton = doc.state.skeleton;
  std::vector<std::vector<int>> node_channels(animation.node_parent.size());
  for (std::size_t c = 0; c < animation.channels.size(); ++c) node_channels[animation.channels[c].node].push_back(static_cast<int>(c));

  const int file_bones = static_cast<int>(animation.bone_node.size());
  for (int b = 0; b < file_bones; ++b) {  // bones added in Kinema have no motion to bake
    const int parent = animated_parent(animation, skeleton, b);
    const int stop = parent < 0 ? -1 : animation.bone_node[parent];
    std::vector<double> times;
    const auto add_times_up_from = [&](int node, int until) {
      int n = node;
      for (; n >= 0 && n != until; n = animation.node_parent[n])
        for (const int c : node_channels[n])
          for (const double t : animation.channels[c].times)
            if (t >= 0 && t <= authored.length) times.push_back(t);
      return n == until;
    };
    // A reparented bone's parent may not be an ancestor node: then both chains to the root move it.
    if (!add_times_up_from(animation.bone_node[b], stop)) add_times_up_from(stop, -1);
    if (times.empty()) continue;
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    const auto keyed = std::find_if(tracks.begin(), tracks.end(), [&](const Track& t) { return t.bone == b; });
    if (keyed == tracks.end()) {
      Track track;
      track.bone = b;
      track.interpolation = Interpolation::Linear;
      for (const double t : times) track.keys.push_back({t, skeleton[b].xzx});
      tracks.push_back(std::move(track));
      continue;
    }
    // Keys set before baking stay; the source's times between them get keys on
    // the track as it plays there, so that an edit stays local here too.
    Track& track = *keyed;
    std::vector<Keyframe> keys = track.keys;
    for (const double t : times)
      if (std::none_of(track.keys.begin(), track.keys.end(), [&](const Keyframe& k) { return k.first == t; }))
        keys.push_back({t, sample_track(track, t)});
    sort_keys_by_time(keys);
    track.keys = std::move(keys);
  }
  std::sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) { return a.bone < b.bone; });
  return tracks;
}

}  // namespace kinema
