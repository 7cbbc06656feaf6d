// kinema bind MESH --skeleton SKEL --out RIG [--max-influences N]: automatic skin weights.
#include <chrono>
#include <filesystem>
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_model.h"
#include "kinema/offline/read_ply.h"
#include "kinema/offline/write_course_rig.h"
#include "kinema/rigging/bind_rig.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/error.h"

namespace kinema::cli {
namespace {

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

// The files an output writes: a course rig and a document on one are three and four.
std::vector<std::string> written_files(const std::string& out) {
  const std::string extension = lower_extension(out);
  if (extension == ".gltf" || extension == ".glb") return {out};
  const std::filesystem::path stem = std::filesystem::path(out).replace_extension();
  std::vector<std::string> files = {stem.string() + ".json", stem.string() + ".ply", stem.string() + ".dmat"};
  if (extension == ".kinema") files.push_back(out);
  return files;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  return std::filesystem::weakly_canonical(a, error) == std::filesystem::weakly_canonical(b, error);
}

int run_bind(const std::vector<std::string>& args) {
  const Arguments arguments = parse_arguments(args, {"--skeleton", "--out", "--max-influences"}, {});
  const std::string mesh_path = single_input(arguments);
  const std::string output = required_output(arguments);
  if (!arguments.has("--skeleton")) throw UsageError("--skeleton SKEL is required");
  const std::string skeleton_path = *arguments.value("--skeleton");
  const int max_influences = arguments.integer("--max-influences", 4);
  if (max_influences < 1 || max_influences > kMaxInfluences)
    throw UsageError("--max-influences expects an integer in [1, " + std::to_string(kMaxInfluences) + "], got " +
                     std::to_string(max_influences));
  const std::string extension = lower_extension(output);
  if (extension != ".gltf" && extension != ".glb" && extension != ".json" && extension != ".kinema")
    throw UsageError("--out expects a .gltf, .glb, .kinema or course rig .json, got " + output);
  for (const std::string& file : written_files(output))
    for (const std::string& input : {mesh_path, skeleton_path})
      if (same_file(file, input)) throw UsageError("writing " + output + " would overwrite the input " + input);

  // A PLY mesh is read as it is, vertex for vertex: through Assimp (load_model)
  // it would lose its unreferenced vertices and be joined, and a course rig's
  // weights follow the PLY's vertex order.
  Model mesh;
  if (lower_extension(mesh_path) == ".ply") {
    mesh.path = mesh_path;
    read_ply(mesh_path, mesh.V, mesh.F);
  } else {
    mesh = load_model(mesh_path);
  }
  const OpenedFile skeleton = open_rig_or_document(skeleton_path);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> notes;
  Model rig;
  try {
    rig = bind_rig(mesh, skeleton.model, max_influences, notes);
  } catch (const Error& e) {
    throw Error(mesh_path, "", e.problem() + " (binding to the skeleton of " + skeleton_path + ")");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const std::string& note : notes) std::cerr << "kinema: " << mesh_path << ": " << note << "\n";

  std::vector<std::string> left_out;
  if (extension == ".gltf" || extension == ".glb") {
    std::vector<int> clips(rig.clips.size());
    for (size_t k = 0; k < clips.size(); ++k) clips[k] = static_cast<int>(k);
    left_out = export_gltf(rig, clips, 60.0, output, "").left_out;
  } else {
    const std::string course_path = written_files(output)[0];
    left_out = write_course_rig(rig, course_path);
    if (extension == ".kinema") {
      Document document = open_document(course_path);
      save_document(document, output);
    }
  }
  if (!left_out.empty()) {
    std::cerr << "kinema: left out of " << output << ":\n";
    for (const std::string& line : left_out) std::cerr << "  " << line << "\n";
  }
  std::cerr << "wrote " << output << " (" << rig.skeleton.size() << " bones, " << rig.V.rows() << " vertices, at most "
            << max_influences << " weights each; bone heat took " << seconds << " s)\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("bind", "automatic skin weights: a rig from a mesh and a skeleton",
               "usage: kinema bind MESH --skeleton SKEL --out RIG [--max-influences N]\n\n"
               "Binds the rest mesh of MESH (OBJ, PLY, glTF, or any file Kinema reads) to\n"
               "the skeleton of SKEL (a course rig, glTF, .kinema, or any file Kinema\n"
               "reads), in the same space, with weights by bone heat, the method of\n"
               "Blender's \"With Automatic Weights\": each bone heats the surface it is\n"
               "nearest to and sees from inside, and the heat spreads over the surface.\n"
               "The bones with a weight column (a course rig's weight_id) are bound, or\n"
               "every bone when SKEL names none. Every vertex's weights lie in [0, 1] and\n"
               "sum to 1. Vertices at one position (split at UV seams) are joined for the\n"
               "solve. A part of the mesh that no bone sees from inside, and a vertex in\n"
               "no triangle, follow their nearest bone rigidly; degenerate triangles are\n"
               "left out; each of these is said on stderr. The skeleton's clips, limits\n"
               "and IK effectors come with it; the mesh's own skin, if any, is replaced.\n\n"
               "RIG by extension:\n"
               "  .gltf, .glb  glTF 2.0 as kinema export writes it (the mesh's materials too)\n"
               "  .json        a course rig: RIG.json, RIG.ply and RIG.dmat\n"
               "  .kinema      a document on a course rig written beside it as above\n"
               "  --skeleton SKEL      the skeleton (required)\n"
               "  --max-influences N   weights kept per vertex, the largest, 1..32 (default 4)\n"
               "Each file is written whole or not at all; RIG may not overwrite MESH or SKEL.\n",
               run_bind);

}  // namespace kinema::cli
