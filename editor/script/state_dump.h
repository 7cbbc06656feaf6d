#pragma once
// The machine-readable state of an editor session (`--dump-state OUT.json`),
// for tests and scripts: the document exactly as it would be saved, and what
// is derived from it this frame.
//
//   document             the .kinema content (document_file.h)
//   time, playing, selected_bone, selected_keys, undo_depth, redo_depth, dirty
//   angles, tips         #bones shown angles (degrees) and tip positions
//   targets              per IK target: bone, position, tip, gap (distance)
//   ik                   objective, iterations, converged of the last solve
//   timings              the status bar's numbers (ms, fps)
//   frames, device, vertices, bones, validation_messages, messages
//   recovery             file: the document's recovery file (recovery.h);
//                        offered: a recovery file awaiting Recover or Discard, or null
//   window, ui           window size; named widget rectangles, the timeline's
//                        time -> x mapping, dope sheet row centres, and the
//                        pixel positions of bone tips and IK targets
#include <string>

#include "editor/panels/panels.h"
#include "editor/session/session.h"

namespace kinema::editor {

struct DumpExtras {
  long frames = 0;
  int validation_messages = 0;
  float width = 0, height = 0;
  ViewRect rect;  // the 3D view's region, for pixel positions
  bool script_done = true;  // no --script, or its last step has run
};

std::string state_dump(const Session& session, const UiState& ui, const DumpExtras& extras);

}  // namespace kinema::editor
