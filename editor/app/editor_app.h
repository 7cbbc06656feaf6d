#pragma once
// `kinema edit`: the interactive editor's window and frame loop.
//
// A frame reads top to bottom:
//   events -> panels (gestures become commands; scrubbing sets the playhead)
//   -> animation (sample the keys at the playhead unless posing)
//   -> IK (while a target is dragged) -> FK -> palette upload
//   -> dispatch skinning -> barrier -> draw scene -> draw ImGui -> present
// The mesh is skinned by GpuSkinner's compute pass every frame; the CPU never
// skins in the loop.
#include <string>

namespace kinema::editor {

// What to do with a recovery file found at start-up (recovery.h).
enum class RecoveryChoice { Ask, Recover, Discard };

struct EditorOptions {
  std::string file;              // .kinema document or rig; empty: the default scene
  std::string dump_state;        // write the state dump here on exit
  std::string script;            // run these actions (script.h)
  long quit_after_frames = -1;   // end after this many frames, without asking
  int dump_every = 0;            // also rewrite the dump every N frames (tests read it live)
  int width = 1280, height = 800;
  std::string screenshot;        // write the last presented frame as PNG on exit
  bool low_latency = false;      // MAILBOX/IMMEDIATE presentation where offered
  RecoveryChoice recovery = RecoveryChoice::Ask;  // Ask: a prompt in the window
  bool any_recovery = false;     // no FILE was named: offer the newest recovery file, whatever it recovers
};

// Runs the editor until the user quits; returns the process exit status.
// Throws kinema::Error for a file that cannot be opened at start-up, when no
// Vulkan device with a window surface exists, or for RecoveryChoice::Recover
// when there is no recovery file.
int run_editor(const EditorOptions& options);

}  // namespace kinema::editor
