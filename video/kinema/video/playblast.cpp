#include "kinema/video/playblast.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/video/video_writer.h"

namespace kinema::video {
namespace {

namespace fs = std::filesystem;

bool names_folder(const std::string& out) {
  return fs::path(out).extension().empty() || out.back() == '/' || fs::is_directory(out);
}

}  // namespace

int frames_at(double duration, double fps) { return static_cast<int>(std::lround(duration * fps)) + 1; }

std::string playblast(const gpu::Context& context, const Model& model, int clip, double start, double end, int frames,
                      double fps,
                      std::uint32_t width, std::uint32_t height, gpu::RenderOptions options, const std::string& out,
                      const Progress& progress) {
  if (clip < 0 || clip >= static_cast<int>(model.clips.size())) throw Error(out, "", "no animation clip to play back");
  if (!(start <= end)) throw Error(out, "", "the span to play back ends before it starts");
  if (frames < 1 || frames > kMaxPlayblastFrames)
    throw Error(out, "", "a playblast takes 1 to " + std::to_string(kMaxPlayblastFrames) + " frames, not " +
                             std::to_string(frames));
  const std::optional<VideoFormat> format = video_format(out);
  if (!format && !names_folder(out))
    throw Error(out, "", "unknown output: give X.mp4, X.gif or a folder for PNG frames, not \"" +
                             fs::path(out).extension().string() + "\"");
  // The writer checks the size, the rate and the folder before any frame is drawn.
  std::optional<VideoWriter> writer;
  if (format) writer.emplace(out, int(width), int(height), fps);
  else {
    std::error_code error;
    fs::create_directories(out, error);
    if (!fs::is_directory(out)) throw Error(out, "", "not a folder and cannot be created");
  }

  gpu::ModelRenderer renderer(context, model, width, height);
  std::vector<Skeleton> posed(frames);
  std::vector<Transforms> T(frames);
  std::vector<MorphWeights> morphs(frames);
  auto set_morphs = [&](int k) {
    if (!model.morphs.empty()) renderer.skinner().update_morph_weights(morphs[k]);
  };
  for (int k = 0; k < frames; ++k) {
    const double t = start + (frames > 1 ? (end - start) * k / (frames - 1) : 0.0);
    pose_at(model, clip, t, posed[k], T[k]);
    morphs[k] = morph_weights_at(model, clip, t);
    set_morphs(k);
    // One camera for the whole clip: frame everything any frame shows.
    const gpu::Box box = renderer.skinned_box(posed[k], T[k], options.method);
    if (k == 0) options.framed = box;
    options.framed.extend(box);
  }
  char name[32];
  for (int k = 0; k < frames; ++k) {
    set_morphs(k);
    const gpu::Image image = renderer.render(posed[k], T[k], options);
    if (writer) writer->write(image.rgba.data());
    else {
      std::snprintf(name, sizeof name, "frame_%04d.png", k);
      gpu::write_png((fs::path(out) / name).string(), image);
    }
    if (progress) progress(k + 1, frames);
  }
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (!writer) {
    std::snprintf(name, sizeof name, "frame_%04d.png", frames - 1);
    return std::to_string(frames) + " frames to " + out + " (frame_0000.png .. " + name + ", " + size + ")";
  }
  writer->finish();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g fps", fps);
  return out + " (" + std::to_string(frames) + " frames, " + size + ", " + writer->codec() + ", " + rate + ")";
}

}  // namespace kinema::video
