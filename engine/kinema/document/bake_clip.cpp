#include "kinema/document/bake_clip.h"

#include <algorithm>

namespace kinema {

std::vector<Track> bake_clip(const Document& doc, int clip) {
  const DocumentClip& authored = doc.state.clips.at(clip);
  std::vector<Track> tracks = authored.tracks;
  if (authored.source < 0) return tracks;
  const TransformAnimation& animation = *source_animation(doc, clip);
  const Skeleton& skeleton = doc.state.skeleton;
  std::vector<std::vector<int>> node_channels(animation.node_parent.size());
  for (std::size_t c = 0; c < animation.channels.size(); ++c) node_channels[animation.channels[c].node].push_back(static_cast<int>(c));

  const int file_bones = static_cast<int>(animation.bone_node.size());
  for (int b = 0; b < file_bones; ++b) {  // bones added in Kinema have no motion to bake
    if (find_track(doc.state, b)) continue;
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
    Track track;
    track.bone = b;
    track.interpolation = Interpolation::Linear;
    for (const double t : times) track.keys.push_back({t, skeleton[b].xzx});
    tracks.push_back(std::move(track));
  }
  std::sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) { return a.bone < b.bone; });
  return tracks;
}

}  // namespace kinema
