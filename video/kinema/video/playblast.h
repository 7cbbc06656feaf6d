#pragma once
// A playblast: a clip's frames rendered headless (gpu::ModelRenderer, as
// `kinema render` draws one picture) and written as a video or as PNGs. The
// one path that `kinema render --frames` and the editor's File > Playblast
// and script `playblast` take.
//
// Inputs:
//   context, model  the device and the loaded model (a document's: document_model)
//   clip            index into model.clips
//   start, end      the span of the clip to play, seconds, start ≤ end
//   frames          N in [1, kMaxPlayblastFrames], evenly over [start, end]
//                   (the first at start, the last at end)
//   fps             the video's frame rate, > 0 (a folder of PNGs has none)
//   width, height   picture size in pixels (even sides for .mp4)
//   options         how to draw; options.framed is replaced by the box of
//                   every frame, so one camera shows the whole clip
//   out             where: X.mp4 or X.gif (video_writer.h), else a folder
//                   (a path with no extension, or one ending in '/', or an
//                   existing folder) of frame_0000.png ...
//   progress        called after each frame with (frames done, frames)
// Outputs:
//   returns         what was written, in words ("clip.mp4: 61 frames, 800x600,
//                   libx264, 30 fps")
// A bad `out` (another extension, a folder that cannot be made) is a
// kinema::Error naming it, before anything is rendered; a video is written
// whole or not at all, each PNG likewise.
#include <functional>
#include <string>

#include "kinema/gpu/context.h"
#include "kinema/gpu/model_renderer.h"
#include "kinema/runtime/model.h"

namespace kinema::video {

constexpr int kMaxPlayblastFrames = 100000;

// The clip's own frames at a rate: one at each 1/fps step and one at the end,
// round(duration · fps) + 1. Sampled that way, a video plays in real time.
int frames_at(double duration, double fps);

using Progress = std::function<void(int done, int total)>;

std::string playblast(const gpu::Context& context, const Model& model, int clip, double start, double end, int frames,
                      double fps,
                      std::uint32_t width, std::uint32_t height, gpu::RenderOptions options, const std::string& out,
                      const Progress& progress = {});

}  // namespace kinema::video
