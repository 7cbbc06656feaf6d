#include "editor/viewport/onion_skin_pass.h"

#include <algorithm>

namespace kinema::editor {

glm::vec4 ghost_colour(const OnionSkins& settings, const OnionGhost& ghost) {
  const glm::vec3 before(1.0f, 0.45f, 0.3f), after(0.3f, 0.75f, 1.0f);
  const float fade = float(settings.count + 1 - ghost.distance) / float(settings.count);
  return glm::vec4(ghost.after ? after : before, float(settings.opacity) * fade);
}

void OnionSkinPass::set_mesh(std::shared_ptr<const Model> rig) {
  skinners_.clear();
  recorded_ = prepared_ = 0;
  rig_ = std::move(rig);
  skin_ = rig_ ? &rig_->skin : nullptr;
  skin_bones_ = rig_ ? rig_->skeleton.size() : 0;
}

void OnionSkinPass::upload_mesh(gpu::GpuSkinner& skinner) const {
  skinner.upload(*skin_, rig_->V, rig_->N, skin_bones_);
  if (!rig_->morphs.empty()) skinner.upload_morphs(rig_->morphs);
}

void OnionSkinPass::set_skin(const CompactSkin& skin, std::size_t bones) {
  skin_ = &skin;
  skin_bones_ = bones;
  for (const auto& skinner : skinners_) upload_mesh(*skinner);
}

void OnionSkinPass::prepare(const Session& s, gpu::SceneView& view) {
  prepared_ = 0;
  view.ghosts.clear();
  if (!rig_ || s.ghosts.empty()) return;
  ghost_poses(s.doc, s.ghosts, poses_, morphs_);
  while (skinners_.size() < s.ghosts.size()) {
    auto skinner = std::make_unique<gpu::GpuSkinner>(context_);
    upload_mesh(*skinner);
    skinners_.push_back(std::move(skinner));
  }
  for (std::size_t g = 0; g < s.ghosts.size(); ++g) {
    skinners_[g]->set_method(s.doc.display.skinning);
    if (!rig_->morphs.empty()) skinners_[g]->update_morph_weights(morphs_[g]);
    pose_for_skin(poses_[g], skin_bones_, skin_pose_);
    skinners_[g]->update_palette(skin_pose_);
    view.ghosts.push_back({skinners_[g].get(), ghost_colour(s.doc.display.onion, s.ghosts[g])});
  }
  prepared_ = s.ghosts.size();
}

void OnionSkinPass::record(VkCommandBuffer cmd) {
  for (std::size_t g = 0; g < prepared_; ++g) skinners_[g]->record_dispatch(cmd);
  recorded_ = prepared_;
}

double OnionSkinPass::last_dispatch_ms() const {
  if (recorded_ == 0) return -1;
  double sum = 0;
  for (std::size_t g = 0; g < recorded_; ++g) {
    const double ms = skinners_[g]->last_dispatch_ms();
    if (ms < 0) return -1;
    sum += ms;
  }
  return sum;
}

}  // namespace kinema::editor
