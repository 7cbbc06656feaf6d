#pragma once
// File > Playblast and the script's `playblast PATH`: the current clip, from 0
// to its length as the timeline spans it, as the viewport shows it (the View
// toggles, the camera's yaw and pitch; framing every frame) at the viewport's
// size (rounded down to even sides, as MP4 needs), one frame per timeline
// frame (kFrameRate) and one at the end, through the same
// video::playblast as `kinema render`. Rendered offscreen on the editor's
// device while the window waits; a progress bar goes to stderr.
//
// Returns false with a message naming the file on failure (a bad extension,
// a folder that does not exist); true with a message saying what was written.
#include <string>

#include "editor/viewport/camera.h"
#include "editor/session/session.h"
#include "kinema/gpu/context.h"

namespace kinema::editor {

bool playblast(Session& s, const gpu::Context& context, const ViewRect& view, const std::string& path);

}  // namespace kinema::editor
