#pragma once
// Scripted editor sessions (`kinema edit --script CMDS.txt`): one action per
// line, run in order at the start of frames, so a script exercises the same
// frame loop as a user. Blank lines and lines starting with # are skipped.
//
//   wait-frames N                 let N frames pass
//   scrub T | step N | play | pause | jump-start | jump-end
//   select BONE                   (-1 clears)
//   set-angles BONE a1 a2 a3      set-limits BONE lo1 lo2 lo3 hi1 hi2 hi3
//   lock BONE AXIS | free BONE AXIS | reset-bone BONE | reset-pose
//   key-selected | key-all | key-ik
//   select-key BONE T [add] | clear-keys | delete-keys | move-keys DT
//   interpolation BONE catmull-rom|linear|step | clip-length S
//   copy-pose | paste-pose
//   add-target BONE | remove-target I | pin-target I on|off
//   orient-target I on|off  (the goal frame: the bone's current one)
//   pole-target I on|off | chain-target I N | weight-target I P R
//   drag-target I x y z [FRAMES]  drags target I to (x, y, z) over FRAMES
//                                 frames (default 10), IK solving each frame
//   solver NAME [ITERATIONS]
//   undo | redo | save PATH | open PATH
//   camera YAW PITCH DISTANCE | frame-all | frame-selected
//   display mesh|wireframe|bones|weights|materials|dqs|paths|onion on|off
//   clip K|NAME                   edit clip K (an index or a name)
//   add-clip NAME [LENGTH] | rename-clip K NAME | duplicate-clip K NAME | delete-clip K
//   bake                          keys for every bone the clip's glTF motion moves
//   export PATH                   glTF (.gltf or .glb), as `kinema export` writes it
//   screenshot PATH               the next presented frame, as PNG (once the textures have decoded)
//   playblast PATH                the clip as a video (.mp4, .gif) or PNGs (playblast.h)
//   quit                          ends the session without asking
//   next-key | prev-key           the playhead to the next / previous key (Session::jump_to_key)
//   preview-range START END | clear-preview   the current clip's preview range
//   add-marker [NAME]             at the playhead (unnamed: F_<frame>)
//   rename-marker NAME NEW | move-marker NAME T | delete-marker NAME
//   autokey on|off                pose edits key their bones at the playhead
//   set-morph MESH TARGET W       a morph target's weight (autokey keys it too); MESH
//                                 and TARGET by name or index, as `kinema pose --morph`
//   key-morph MESH TARGET | unkey-morph MESH TARGET   key it at the playhead / delete that key
// parse_script() checks every line first: a kinema::Error names the file and line.
#include <functional>
#include <string>
#include <vector>

#include "editor/script/script_parse.h"
#include "editor/session/session.h"

namespace kinema::editor {

struct ScriptHost {
  std::function<void(const std::string&)> screenshot;
  std::function<void()> quit;
  std::function<void(const std::string&)> playblast;
  // True while the document's textures decode: a screenshot waits for them.
  std::function<bool()> textures_pending;
};

class ScriptRunner {
 public:
  ScriptRunner() = default;
  ScriptRunner(std::vector<ScriptStep> steps, std::string file) : steps_(std::move(steps)), file_(std::move(file)) {}

  // Runs the steps due this frame. Errors from the session become messages;
  // an error in the script itself (a bad bone) stops it with a message.
  void frame(Session& session, const ScriptHost& host);
  bool done() const { return next_ >= steps_.size() && wait_ == 0 && drag_frames_left_ == 0 && !scripted_drag_; }

 private:
  void run(const ScriptStep& step, Session& session, const ScriptHost& host);
  std::vector<ScriptStep> steps_;
  std::string file_;
  std::size_t next_ = 0;
  int wait_ = 0;
  int drag_frames_left_ = 0, drag_frames_total_ = 0;
  bool scripted_drag_ = false;  // a drag-target of this script is in progress (a mouse drag is not its to end)
  Eigen::Vector3d drag_from_ = Eigen::Vector3d::Zero(), drag_to_ = Eigen::Vector3d::Zero();
};

}  // namespace kinema::editor
