#pragma once
// The motion paths the viewport draws, sampled again only when what they
// depend on changed: the rig, the edited state (the current clip's tracks,
// its length and source, the bones' angles, limits and posed flags) and the
// bones asked for; a playhead move or a camera turn costs one comparison.
#include <memory>
#include <vector>

#include "kinema/document/motion_paths.h"

namespace kinema::editor {

class MotionPathCache {
 public:
  // The paths of `bones` at the timeline's frame rate; empty bones clear them.
  void update(const Document& doc, const std::vector<int>& bones);
  const std::vector<MotionPath>& paths() const { return paths_; }
  // How many times update() has sampled: the state dump shows it, so tests
  // see that scrubbing does not resample and a key edit does.
  long samplings() const { return samplings_; }

 private:
  std::shared_ptr<const Model> rig_;
  DocumentState state_;
  std::vector<int> bones_;
  std::vector<MotionPath> paths_;
  long samplings_ = 0;
};

// The bones whose paths the view shows: the selected bone while
// Display::motion_paths is on, else none.
std::vector<int> motion_path_bones(const Document& doc);

}  // namespace kinema::editor
