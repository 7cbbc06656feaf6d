#pragma once
// Baking a glTF-sourced clip into keys, so that it can be edited key by key.
//
// The clip's source keeps playing exactly (its motion is each bone's
// Bone::motion); baking adds, for every bone the source moves and that has
// no track yet, a linear track with a key at each key time of the channels
// that move it (its node and the nodes between it and its parent joint),
// each holding the bone's own angles. A bone keyed before (a layer over the
// motion) keeps its keys and its interpolation and gets a key at each of
// those times too, holding its track's angles there. Playback is unchanged
// by baking (exactly for linear and step tracks; a Catmull-Rom track through
// the added keys moves a little between them), and changing one baked key
// then bends the motion only between its neighbours.
#include <vector>

#include "kinema/document/document.h"

namespace kinema {

// Inputs:
//   doc   a document
//   clip  index of one of its clips
// Outputs:
//   returns  the clip's tracks with the baked ones added, sorted by bone;
//            the clip's own tracks when it has no source
std::vector<Track> bake_clip(const Document& doc, int clip);

}  // namespace kinema
