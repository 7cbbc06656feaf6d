// kinema export FILE [--clip K] [--fps F] [--compress meshopt] --out OUT.gltf|OUT.glb: glTF 2.0 for other tools.
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/offline/export_gltf.h"

namespace kinema::cli {
namespace {

int run_export(const std::vector<std::string>& args) {
  const Arguments arguments = parse_arguments(args, {"--clip", "--fps", "--compress", "--out"}, {});
  const std::string input = single_input(arguments);
  const std::string output = required_output(arguments);
  const double fps = arguments.number("--fps", 60.0);
  if (fps < 1.0 || fps > 1000.0) throw UsageError("--fps expects a rate in [1, 1000], got " + std::to_string(fps));
  GltfCompression compression = GltfCompression::None;
  if (arguments.has("--compress")) {
    const std::string codec = *arguments.value("--compress");
    if (codec == "draco")
      throw UsageError("--compress draco is not written: Kinema writes meshopt, which is lossless (Draco quantizes the mesh)");
    if (codec != "meshopt") throw UsageError("--compress expects meshopt, got " + codec);
    compression = GltfCompression::Meshopt;
  }

  const OpenedFile loaded = open_rig_or_document(input);
  const Model& model = loaded.model;
  std::vector<int> clips;
  if (arguments.has("--clip")) {
    clips.push_back(chosen_clip(loaded, arguments));
  } else {
    for (size_t k = 0; k < model.clips.size(); ++k) clips.push_back(static_cast<int>(k));
  }
  const GltfExportJob job = export_gltf(model, clips, fps, output, gltf_export_source(model, loaded.rig), compression);
  const WeightClamp& clamp = job.clamp;
  if (!job.left_out.empty()) {
    std::cerr << "kinema: left out of " << output << (job.source.empty() ? ", which Kinema reads past (kinema info lists them)" : "")
              << ":\n";
    for (const std::string& line : job.left_out) std::cerr << "  " << line << "\n";
  }
  if (clamp.clamped)
    std::cerr << "clamped " << clamp.clamped << " negative weights (smallest " << clamp.smallest
              << ") to 0 and renormalised their vertices, as glTF wants weights >= 0: that moves the mesh by "
              << clamp.shift << " at most (" << clamp.shift / model.skin.size << " of its size), measured by LBS over "
              << clamp.probe_poses << " poses (each bone bent 90 degrees alone)\n";
  std::cerr << "wrote " << output << " (" << model.skeleton.size() << " joints, " << model.V.rows()
            << " vertices, " << clips.size() << " animation" << (clips.size() == 1 ? "" : "s")
            << (job.source.empty() ? "" : "; everything else as " + job.source + " holds it") << ")\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("export", "write the rig, its skin and its clips as glTF 2.0",
               "usage: kinema export FILE [--clip K] [--fps F] [--compress meshopt] --out OUT.gltf|OUT.glb\n\n"
               "A glTF FILE (or a document on a glTF rig) comes back as it came: its\n"
               "meshes with every vertex attribute and morph target, materials, textures\n"
               "(the same image bytes), cameras, lights, nodes, scenes, extensions and\n"
               "extras are kept, and only what Kinema owns is written: the clips as\n"
               "animations (a clip not edited in Kinema exactly as it came; an edited or\n"
               "authored one sampled as below on the nodes it keys, the source's other\n"
               "channels kept), morph default weights the user changed, and Kinema's\n"
               "extras. All buffers and images go into the one file, and data only a\n"
               "replaced animation used is dropped.\n\n"
               "Any other FILE is rebuilt as glTF 2.0: the rest mesh (positions, normals, triangles), a skin\n"
               "with one joint per bone (inverse bind matrix rest_T^-1), JOINTS_n/WEIGHTS_n\n"
               "from the compact influences (as many sets as needed; glTF wants weights\n"
               ">= 0, so negative weights are clamped to 0 and their vertices renormalised,\n"
               "and how far that moves the mesh is measured and printed), and each clip as\n"
               "an animation. A .glb\n"
               "extension writes binary glTF; anything else a .gltf with the buffer\n"
               "embedded as base64. Vertices without weights are bound to a root joint\n"
               "that never moves, so they stay at rest. FILE may be a .kinema document:\n"
               "its clips are exported under their names, and its joint limits, IK\n"
               "targets and clip lengths go into extras.kinema, which Kinema reads back.\n"
               "Morph targets go with their mesh, names and default weights, and each\n"
               "clip's weights channels with it. What is left out is named on stderr.\n"
               "  --clip K   export only clip K (index or name); default: every clip\n"
               "  --fps F    sampling rate in [1, 1000] (default 60)\n"
               "  --compress meshopt  store the buffers with EXT_meshopt_compression, losslessly\n"
               "             (a reader needs the extension); default: plain glTF. A Draco or\n"
               "             meshopt FILE is written decoded unless this is given.\n"
               "Clips are sampled at every key and at least F times a second, with more\n"
               "samples where needed, and written as LINEAR rotation channels (translation\n"
               "and scale where they move), since viewers slerp quaternions rather than\n"
               "interpolate Euler angles. Poses are exact at samples; between them the\n"
               "sampling keeps joints within 2e-5 of the model size (bounding box\n"
               "diagonal): vertices and tips measured within 7e-6 on the course robot arm.\n"
               "The file is written whole (temporary file + rename) or not at all.\n",
               run_export);

}  // namespace kinema::cli
