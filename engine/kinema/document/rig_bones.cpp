#include "kinema/document/rig_bones.h"

#include "kinema/document/document.h"

namespace kinema {

int rig_bone_count(const DocumentState& state, const Model& rig) {
  if (!state.rig_bones) return static_cast<int>(rig.skeleton.size());
  int count = 0;
  for (const char gone : state.rig_bones->deleted) count += !gone;
  return count;
}

std::shared_ptr<const TransformAnimation> source_animation(const Document& doc, int clip) {
  const int source = doc.state.clips.at(clip).source;
  if (source < 0) return nullptr;
  if (doc.state.rig_bones) return doc.state.rig_bones->transforms.at(source);
  return doc.rig->clips.at(source).transforms;
}

int rig_bone_of(const DocumentState& state, const Model& rig, int bone) {
  if (!state.rig_bones) return bone < static_cast<int>(rig.skeleton.size()) ? bone : -1;
  for (std::size_t r = 0; r < state.rig_bones->document_bone.size(); ++r)
    if (!state.rig_bones->deleted[r] && state.rig_bones->document_bone[r] == bone) return static_cast<int>(r);
  return -1;
}

std::shared_ptr<const RigBones> rig_bones_from(const Model& rig, std::vector<char> deleted, std::vector<int> document_bone) {
  auto out = std::make_shared<RigBones>();
  out->deleted = std::move(deleted);
  out->document_bone = std::move(document_bone);
  for (const Clip& clip : rig.clips) {
    if (!clip.transforms) {
      out->transforms.push_back(nullptr);
      continue;
    }
    auto cut = std::make_shared<TransformAnimation>(*clip.transforms);
    cut->bone_node.clear();
    cut->inverse_bind.clear();
    cut->bind.clear();
    // The animation drives the rig's first bones; the rest (bones Kinema added to a rig read with them) it leaves be.
    for (std::size_t r = 0; r < clip.transforms->bone_node.size() && r < out->deleted.size(); ++r) {
      if (out->deleted[r]) continue;
      cut->bone_node.push_back(clip.transforms->bone_node[r]);
      cut->inverse_bind.push_back(clip.transforms->inverse_bind[r]);
      cut->bind.push_back(clip.transforms->bind[r]);
    }
    out->transforms.push_back(std::move(cut));
  }
  return out;
}

std::shared_ptr<const RigBones> rig_bones_without(const Model& rig, const RigBones* previous, int bone, int heir) {
  const std::size_t n = rig.skeleton.size();
  std::vector<char> deleted = previous ? previous->deleted : std::vector<char>(n, 0);
  std::vector<int> document_bone = previous ? previous->document_bone : std::vector<int>();
  if (!previous)
    for (std::size_t r = 0; r < n; ++r) document_bone.push_back(static_cast<int>(r));
  for (std::size_t r = 0; r < n; ++r) {
    int& d = document_bone[r];
    if (d == bone) {
      if (!deleted[r]) deleted[r] = 1;
      d = heir;
    }
    if (d > bone) --d;
  }
  // An added bone gone changes only whose weights a deleted bone's went to: the animations stay.
  if (previous && deleted == previous->deleted) {
    auto out = std::make_shared<RigBones>(*previous);
    out->document_bone = std::move(document_bone);
    return out;
  }
  return rig_bones_from(rig, std::move(deleted), std::move(document_bone));
}

}  // namespace kinema
