// kinema render FILE [--time T] [--clip K] [--angles A.json] [--size WxH] [--skinning lbs|dqs]
//                    [--yaw D] [--pitch D] [--distance D] [--weights] [--clay] [--wireframe]
//                    [--no-bones] [--no-grid] (--out F.png | --frames N --out DIR/)
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/model_renderer.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"

namespace kinema::cli {
namespace {

constexpr int kMaxSide = 8192;
constexpr int kMaxFrames = 100000;

int run_render(const std::vector<std::string>& args) {
  std::set<std::string> with_value = kPoseOptions;
  with_value.insert({"--size", "--skinning", "--yaw", "--pitch", "--distance", "--frames", "--out"});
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
  const bool animation = arguments.has("--frames");
  const int frames = arguments.integer("--frames", 1);
  if (animation) {
    if (frames < 1 || frames > kMaxFrames) throw UsageError("--frames must be 1 to " + std::to_string(kMaxFrames));
    if (arguments.has("--time") || arguments.has("--angles"))
      throw UsageError("--frames spans the whole clip; it cannot be combined with --time or --angles");
  }

  const Input loaded = load_input(input);
  const Model& model = loaded.model;
  gpu::Context context;
  std::cerr << "kinema: rendering on " << context.device_name() << "\n";
  gpu::ModelRenderer renderer(context, model, std::uint32_t(width), std::uint32_t(height));

  if (!animation) {
    const Pose pose = pose_from_arguments(loaded, arguments);
    options.framed = renderer.skinned_box(pose.skeleton, pose.T, options.method);
    gpu::write_png(output, renderer.render(pose.skeleton, pose.T, options));
    std::cerr << "wrote " << output << " (" << width << "x" << height << ")\n";
    return 0;
  }

  const int clip = chosen_clip(loaded, arguments);
  if (clip < 0) throw Error(input, "--frames", "the file has no animation clip to render frames of");
  const Clip& chosen = model.clips[clip];
  std::vector<Skeleton> posed(frames);
  std::vector<Transforms> T(frames);
  for (int k = 0; k < frames; ++k) {
    const double t = chosen.start() + (frames > 1 ? chosen.duration() * k / (frames - 1) : 0.0);
    pose_at(model, clip, t, posed[k], T[k]);
    // One camera for the whole clip: frame everything any frame shows.
    const gpu::Box box = renderer.skinned_box(posed[k], T[k], options.method);
    if (k == 0) options.framed = box;
    options.framed.extend(box);
  }
  std::error_code error;
  std::filesystem::create_directories(output, error);
  if (!std::filesystem::is_directory(output)) throw Error(output, "--out", "not a folder and cannot be created");
  char name[32];
  for (int k = 0; k < frames; ++k) {
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    gpu::write_png((std::filesystem::path(output) / name).string(), renderer.render(posed[k], T[k], options));
    std::cerr << "\rframe " << (k + 1) << "/" << frames << std::flush;
  }
  std::snprintf(name, sizeof name, "frame_%04d.png", frames - 1);
  std::cerr << "\nwrote " << frames << " frames to " << output << " (frame_0000.png .. " << name << ", " << width
            << "x" << height << ")\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("render", "render the posed model and skeleton to PNG (headless Vulkan)",
               "usage: kinema render FILE [--time T] [--clip K] [--angles A.json] [--size WxH]\n"
               "                     [--skinning lbs|dqs] [--yaw D] [--pitch D] [--distance D]\n"
               "                     [--weights] [--clay] [--wireframe] [--no-bones] [--no-grid] --out F.png\n"
               "       kinema render FILE --frames N [--clip K] [options] --out DIR/\n\n"
               "Skins the mesh in the Vulkan compute shader and draws it lit in its materials'\n"
               "base colours and textures (glTF; clay grey where there are none), with the skeleton\n"
               "as pointed bones and a ground grid, without a window. The device is named on\n"
               "stderr (KINEMA_DEVICE=<name part> picks one); no Vulkan device is an error.\n"
               "  --time T        seconds into the clip (default 0)\n"
               "  --clip K        clip index or name (default 0)\n"
               "  --angles A.json {\"angles\": [[t1,b,t2], ...]} per bone, degrees, in place of a clip\n"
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
               "                  DIR/frame_0000.png ...; one camera frames every frame\n"
               "Each PNG is written whole (temporary file + rename) or not at all.\n",
               run_render);

}  // namespace kinema::cli
