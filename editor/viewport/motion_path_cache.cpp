#include "editor/viewport/motion_path_cache.h"

#include "editor/session/session.h"

namespace kinema::editor {

void MotionPathCache::update(const Document& doc, const std::vector<int>& bones) {
  if (bones.empty()) {
    bones_.clear();
    paths_.clear();
    return;
  }
  if (doc.rig == rig_ && bones == bones_ && doc.state == state_) return;
  motion_paths(doc, bones, kFrameRate, paths_);
  rig_ = doc.rig;
  bones_ = bones;
  state_ = doc.state;
  ++samplings_;
}

std::vector<int> motion_path_bones(const Document& doc) {
  if (!doc.display.motion_paths || doc.selected_bone < 0 ||
      doc.selected_bone >= static_cast<int>(doc.state.skeleton.size()))
    return {};
  return {doc.selected_bone};
}

}  // namespace kinema::editor
