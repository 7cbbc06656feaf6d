#pragma once
// A clip of one rig (or document) retargeted onto a document's rig, as a new
// keyed clip of that document: what `kinema retarget` writes and the editor's
// Retarget panel adds (the motion itself: retargeting/retarget_job.h).
//
// The clip is sampled at every key and channel time of the source clip and
// on a kFrameRate grid over [0, its end], keyed at each sample with linear
// interpolation, and plays as long as the source clip. The root moves by the
// ratio of the legs (leg_length, bone_map.h) when both rigs have a thigh and
// a shin, else as far as the source's (a note says so). The clip records its
// source file, clip and map (RetargetRecord), so that it can be made again.
#include <string>
#include <vector>

#include "kinema/document/document.h"

namespace kinema {

struct RetargetedClip {
  DocumentClip clip;
  double root_scale = 1.0;
  std::vector<std::string> notes;  // what was assumed, one line each
};

// Inputs:
//   source  a loaded rig or document model (open_rig_or_document)
//   clip    index into source.clips
//   target  the document whose rig receives the clip
//   map     #target bones: the source bone driving each, or -1
//   name    the new clip's name
// Throws kinema::Error (RetargetJob's rules, and a clip out of range).
RetargetedClip retarget_clip(const Model& source, int clip, const Document& target, const std::vector<int>& map,
                             const std::string& name);

// The map a record saved (bone names), where both skeletons still have the
// bones; names gone from either are left unmapped.
std::vector<int> recorded_bone_map(const RetargetRecord& record, const Skeleton& target, const Skeleton& source);

// The map after the overrides of a bone map file, {"bones": {"TARGET": "SOURCE"
// or null}}: each names a target bone and the source bone that drives it, or
// null for none. Throws kinema::Error naming the file and the entry for
// JSON that is not such an object and for a name neither skeleton has.
void read_bone_map_file(const std::string& path, const Skeleton& target, const Skeleton& source,
                        std::vector<int>& map);

}  // namespace kinema
