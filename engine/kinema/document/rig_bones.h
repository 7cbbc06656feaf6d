#pragma once
// The rig's bones as a document has them once the user deleted one of them
// (skeleton editing, delete_bone in commands.h). The document's first bones
// are the rig's that remain, in the rig's order; bones added in Kinema follow.
// Until a rig bone is deleted DocumentState::rig_bones is null and document
// bone i is the rig's bone i.
//
// RigBones
//   document_bone  #rig bones: the document bone each rig bone is, or, for a
//                  deleted one, the document bone that took its weights (its
//                  parent, a root's first child), -1 when it held none
//   deleted        #rig bones, 1 for each one the user deleted
//   transforms     #rig clips: the clip's transform animation (glTF motion)
//                  for the document's bones, the deleted ones' entries taken
//                  out of bone_node, inverse_bind and bind; null where the
//                  clip has none. Copied once per deletion of a rig bone
//                  (each such undo step holds its copies), never per frame.
//
// rig_bone_count    how many of the document's bones are the rig's
// source_animation  the transform animation a document clip plays, for the
//                   document's bones (null for a clip without a source)
// rig_bone_of       document bone -> rig bone, -1 for a bone added in Kinema
// rig_bones_without the map once document bone `bone` is deleted and `heir`
//                   takes its weights (indices before the deletion; the ones
//                   after it shift down by one): the bone itself when it is
//                   the rig's, and any deleted bone whose weights it held
#include <memory>
#include <vector>

#include "kinema/runtime/model.h"

namespace kinema {

struct DocumentState;
struct Document;

struct RigBones {
  std::vector<int> document_bone;
  std::vector<char> deleted;
  std::vector<std::shared_ptr<const TransformAnimation>> transforms;
};

int rig_bone_count(const DocumentState& state, const Model& rig);
std::shared_ptr<const TransformAnimation> source_animation(const Document& doc, int clip);
int rig_bone_of(const DocumentState& state, const Model& rig, int bone);
std::shared_ptr<const RigBones> rig_bones_without(const Model& rig, const RigBones* previous, int bone, int heir);

// The map a file gives (document_file.cpp): `deleted` and `document_bone` as
// above, the transforms cut from the rig's.
std::shared_ptr<const RigBones> rig_bones_from(const Model& rig, std::vector<char> deleted, std::vector<int> document_bone);

}  // namespace kinema
