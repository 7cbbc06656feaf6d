// kinema render FILE [--time T] [--clip K] [--angles A.json] [--morph M:T=W] [--size WxH] [--skinning lbs|dqs]
//                    [--yaw D] [--pitch D] [--distance D] [--weights] [--clay] [--wireframe]
//                    [--no-bones] [--no-grid] (--out F.png | [--frames N] [--fps F] --out X.mp4|X.gif|DIR/)
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/document/document.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/model_renderer.h"
#include "kinema/runtime/error.h"
#include "kinema/video/playblast.h"
#include "kinema/video/progress_bar.h"
#include "kinema/video/video_writer.h"

namespace kinema::cli {
namespace {

constexpr int kMaxSide = 8192;

int run_render(const std::vector<std::string>& args) {
  std::set<std::string> with_value = kMeshPoseOptions;
  with_value.insert({"--size", "--skinning", "--yaw", "--pitch", "--distance", "--frames", "--fps", "--out"});
  const Arguments arguments =
      parse_arguments(args, with_value, {"--weights", "--clay", "--wireframe", "--no-bones", "--no-grid"});
  const std::string input = single_input(arguments);
  const std::string output = required_output(arguments);
  int width = 800, height = 600;
  image_size(arguments, 1, kMaxSide, width, height);
  gpu::RenderOptions options;
  if (const auto name = arguments.value("--skinning"); name && !parse_skinning_method(*name, options.method))
    throw UsageError("--skinning expects lbs or dqs, got \"" + *name + "\"");
  options.orbit.yaw_degrees = float(arguments.number("--yaw", options.orbit.yaw_degrees));
  options.orbit.pitch_degrees = float(arguments.number("--pitch", options.orbit.pitch_degrees));
  if (options.orbit.pitch_degrees < -90.0f || options.orbit.pitch_degrees > 90.0f)
    throw UsageError("--pitch must lie in [-90, 90] degrees");
  options.orbit.distance = float(arguments.number("--distance", 0.0));
  if (arguments.has("--distance") && !(options.orbit.distance > 0.0f))
    throw UsageError("--distance must be positive");
  options.weight_colours = arguments.has("--weights");
  options.materials = !arguments.has("--clay");
  options.wireframe = arguments.has("--wireframe");
  options.show_bones = !arguments.has("--no-bones");
  options.show_grid = !arguments.has("--no-grid");
  const bool video = video::video_format(output).has_value();
  const bool animation = arguments.has("--frames") || video;
  if (animation) {
    if (arguments.has("--frames")) {
      const int frames = arguments.integer("--frames", 1);
      if (frames < 1 || frames > video::kMaxPlayblastFrames)
        throw UsageError("--frames must be 1 to " + std::to_string(video::kMaxPlayblastFrames));
    }
    if (arguments.has("--time") || arguments.has("--angles") || arguments.has("--morph"))
      throw UsageError("--frames spans the whole clip; it cannot be combined with --time, --angles or --morph");
  } else if (arguments.has("--fps")) {
    throw UsageError("--fps is the rate of a video (--out X.mp4 or X.gif)");
  }
  const double fps = arguments.number("--fps", kFrameRate);
  if (!(fps > 0.0 && fps <= 1000.0)) throw UsageError("--fps must lie in (0, 1000]");

  const OpenedFile loaded = open_rig_or_document(input);
  const Model& model = loaded.model;
  gpu::Context context;
  std::cerr << "kinema: rendering on " << context.device_name() << "\n";
  if (!animation) {
    gpu::ModelRenderer renderer(context, model, std::uint32_t(width), std::uint32_t(height));
    const ModelPose pose = pose_from_arguments(loaded, arguments);
    if (!model.morphs.empty()) renderer.skinner().update_morph_weights(pose.morphs);
    options.framed = renderer.skinned_box(pose.skeleton, pose.T, options.method);
    gpu::write_png(output, renderer.render(pose.skeleton, pose.T, options));
    std::cerr << "wrote " << output << " (" << width << "x" << height << ")\n";
    return 0;
  }

  const int clip = chosen_clip(loaded, arguments);
  if (clip < 0) throw Error(input, "--frames", "the file has no animation clip to render frames of");
  const Clip& chosen = model.clips[clip];
  const int frames = arguments.integer("--frames", video::frames_at(chosen.duration(), fps));
  const std::string wrote = video::playblast(context, model, clip, chosen.start(), chosen.end(), frames, fps,
                                             std::uint32_t(width), std::uint32_t(height), options, output,
                                             [](int done, int total) { video::progress_bar(std::cerr, done, total); });
  std::cerr << "wrote " << wrote << "\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("render", "render the posed model and skeleton to PNG, or a clip to MP4 or GIF (headless Vulkan)",
               "usage: kinema render FILE [--time T] [--clip K] [--angles A.json] [--morph MESH:TARGET=W ...]\n"
               "                     [--size WxH] [--skinning lbs|dqs] [--yaw D] [--pitch D] [--distance D]\n"
               "                     [--weights] [--clay] [--wireframe] [--no-bones] [--no-grid] --out F.png\n"
               "       kinema render FILE [--frames N] [--fps F] [--clip K] [options] --out X.mp4|X.gif|DIR/\n\n"
               "Skins the mesh in the Vulkan compute shader and draws it lit in its materials'\n"
               "base colours and textures (glTF; clay grey where there are none), with the skeleton\n"
               "as pointed bones and a ground grid, without a window. The device is named on\n"
               "stderr (KINEMA_DEVICE=<name part> picks one); no Vulkan device is an error.\n"
               "  --time T        seconds into the clip (default 0)\n"
               "  --clip K        clip index or name (default 0)\n"
               "  --angles A.json {\"angles\": [[t1,b,t2], ...]} per bone, degrees, in place of a clip\n"
               "  --morph MESH:TARGET=W  a morph target's weight on top of the clip's (names or\n"
               "                  indices, as kinema info lists them; repeat for more)\n"
               "  --size WxH      image size in pixels (default 800x600, at most 8192 a side)\n"
               "  --skinning M    lbs (default) or dqs\n"
               "  --yaw D         camera turn about the up axis, degrees (default 30)\n"
               "  --pitch D       camera height above the horizon, degrees in [-90, 90] (default 20)\n"
               "  --distance D    camera distance from the model's centre (default: frame it all)\n"
               "  --weights       colour the mesh by skinning weights (a colour per bone)\n"
               "  --clay          ignore the materials: the plain grey shading\n"
               "  --wireframe     draw the mesh's edges instead of its surface\n"
               "  --no-bones      hide the skeleton\n"
               "  --no-grid       hide the ground grid\n"
               "  --frames N      N frames evenly over the clip, first to last key, into\n"
               "                  DIR/frame_0000.png ... or a video; one camera frames every frame.\n"
               "                  A video's default: the clip's frames at F, duration * F + 1\n"
               "  --fps F         a video's frame rate (default 30, the editor's timeline rate)\n"
               "  --out X.mp4     H.264 (libx264; MPEG-4 Part 2 where FFmpeg lacks it), yuv420p:\n"
               "                  even sides\n"
               "  --out X.gif     GIF, one palette from the first frame, looping\n"
               "A progress bar goes to stderr. Each PNG and each video is written whole\n"
               "(temporary file + rename) or not at all.\n",
               run_render);

}  // namespace kinema::cli
