#pragma once
// Onion skins: the times of the mesh's ghosts around the playhead, as the
// document's display settings ask for them (Display::onion).
//
// Inputs:
//   doc     a document: its playhead, current clip and onion settings
//           (count 1..kMaxOnionCount, step 1..kMaxOnionStep; checked)
//   rate    frames per second, > 0 (the timeline's)
// Outputs:
//   ghosts  up to 2·count ghosts: for k = 1..count, the one k·step frames
//           before the playhead (t − k·step/rate) and the one after, each kept
//           only inside [0, clip length]; with by_keys, the k·step-th key time
//           of the clip (any track) strictly before, and after, the playhead.
//           Farthest first, so that the renderer blends the nearest last.
// Throws kinema::Error("onion skins", ...) for settings out of range.
#include <vector>

#include "kinema/document/document.h"

namespace kinema {

constexpr int kMaxOnionCount = 8, kMaxOnionStep = 100;

struct OnionGhost {
  double time = 0;
  bool after = false;  // after the playhead, else before
  int distance = 1;    // k: 1 is the nearest on its side
};

void onion_ghosts(const Document& doc, double rate, std::vector<OnionGhost>& ghosts);

// The pose of each ghost, as the document would show it at the ghost's time:
// animate_skeleton_at, then forward kinematics; and its morph weights
// (animate_morphs_at).
//
// Outputs:
//   T       #ghosts pose transforms, #bones each, rest space -> pose space
//   morphs  #ghosts morph weights, one list per morph set of the rig each
void ghost_poses(const Document& doc, const std::vector<OnionGhost>& ghosts, std::vector<Transforms>& T,
                 std::vector<MorphWeights>& morphs);

// Checks the settings (a file's, the editor's); the problem, or empty when they are valid.
std::string onion_settings_problem(const OnionSkins& onion);

}  // namespace kinema
