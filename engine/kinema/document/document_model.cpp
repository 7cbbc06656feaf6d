#include "kinema/document/document_model.h"

namespace kinema {

Model document_model(const Document& doc) {
  Model model = *doc.rig;
  if (!doc.path.empty()) model.path = doc.path;
  model.skeleton = doc.state.skeleton;
  const Skeleton& rig = doc.rig->skeleton;
  model.skeleton_edited = model.skeleton.size() != rig.size() || doc.state.rig_bones;
  for (std::size_t b = 0; b < rig.size() && !model.skeleton_edited; ++b)
    model.skeleton_edited = model.skeleton[b].name != rig[b].name || model.skeleton[b].parent != rig[b].parent ||
                            model.skeleton[b].rest_T.matrix() != rig[b].rest_T.matrix() ||
                            model.skeleton[b].length != rig[b].length;
  // The document's weights are what every clip's untouched targets show.
  for (std::size_t s = 0; s < model.morphs.size(); ++s) model.morphs[s].default_weights = doc.state.morph_weights[s];
  model.clips.clear();
  for (std::size_t k = 0; k < doc.state.clips.size(); ++k) model.clips.push_back(engine_clip(doc, static_cast<int>(k)));
  if (doc.state.weights) {
    model.skin = doc.state.weights->compact_skin(model.skeleton);
    if (model.W.rows() == model.V.rows()) model.W = doc.state.weights->dense(model.skeleton);
  }
  if (doc.state.rig_bones) {
    // The rig's own bone indices, where they are the document's.
    const std::vector<int>& document_bone = doc.state.rig_bones->document_bone;
    const std::vector<char>& deleted = doc.state.rig_bones->deleted;
    for (RigidPart& part : model.rigid_parts) part.bone = document_bone[part.bone];
    std::vector<int> effectors;
    for (const int e : model.ik_effectors)
      if (!deleted[e]) effectors.push_back(document_bone[e]);
    model.ik_effectors = effectors;
  }
  model.ik_targets = doc.state.targets;
  if (!doc.state.targets.empty()) {
    model.ik_effectors.clear();
    for (const IkTarget& target : doc.state.targets) model.ik_effectors.push_back(target.bone);
  }
  return model;
}

}  // namespace kinema
