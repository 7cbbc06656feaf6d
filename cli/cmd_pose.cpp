// kinema pose FILE [--time T] [--clip K] [--angles A.json] [--morph M:T=W] [--skinning lbs|dqs] [--gpu] --out OUT.obj
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/skin_job.h"

namespace kinema::cli {
namespace {

int run_pose(const std::vector<std::string>& args) {
  std::set<std::string> with_value = kMeshPoseOptions;
  with_value.insert({"--skinning", "--out"});
  const Arguments arguments = parse_arguments(args, with_value, {"--gpu"});
  const std::string input = single_input(arguments);
  const std::string output = required_output(arguments);
  SkinningMethod method = SkinningMethod::Lbs;
  if (const auto name = arguments.value("--skinning"); name && !parse_skinning_method(*name, method))
    throw UsageError("--skinning expects lbs or dqs, got \"" + *name + "\"");

  const OpenedFile loaded = open_rig_or_document(input);
  const Model& model = loaded.model;
  const ModelPose pose = pose_from_arguments(loaded, arguments);
  Eigen::MatrixXd U;
  if (arguments.has("--gpu")) {
    gpu::Context context;  // throws kinema::Error when no Vulkan device is usable: no CPU fallback
    std::cerr << "kinema: skinning on " << context.device_name() << "\n";
    gpu::GpuSkinner skinner(context);
    skinner.upload_model(model);
    if (!model.morphs.empty()) skinner.update_morph_weights(pose.morphs);
    skinner.set_method(method);
    skinner.skin(pose.T);
    std::vector<float> positions, normals;
    skinner.read_back(positions, normals);
    U = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(positions.data(), model.V.rows(), 3)
            .cast<double>();
  } else {
    posed_mesh(model, pose, method, U);
  }
  write_file_atomically(output, obj_text(U, model.F));
  std::cerr << "wrote " << output << " (" << U.rows() << " vertices, " << model.F.rows() << " faces)\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("pose", "write the skinned mesh at a time or pose as OBJ",
               "usage: kinema pose FILE [--time T] [--clip K] [--angles A.json]\n"
               "                   [--morph MESH:TARGET=W ...] [--skinning lbs|dqs] [--gpu] --out OUT.obj\n\n"
               "Writes the world-space skinned mesh: 'v x y z' lines (17 significant digits)\n"
               "in the file's vertex order, then 1-based 'f a b c' lines.\n"
               "FILE is a rig or a .kinema document; a document with neither --time nor\n"
               "--clip is posed as its editor showed it when it was saved.\n"
               "  --time T        seconds into the clip (default 0; clamped to its keys)\n"
               "  --clip K        clip index or name (default 0, or a document's current\n"
               "                  clip; a glTF file without animation is posed at its bind pose)\n"
               "  --angles A.json {\"angles\": [[t1,b,t2], ...]} per bone, degrees, in place of a clip\n"
               "  --morph MESH:TARGET=W  a morph target's weight on top of the clip's\n"
               "                  (MESH and TARGET: names or indices, as kinema info lists them;\n"
               "                  repeat for more targets)\n"
               "  --skinning M    lbs (default) or dqs (dual quaternions, rigid bones)\n"
               "  --gpu           skin in the Vulkan compute shader; the device is named on\n"
               "                  stderr; fails when no Vulkan device is usable\n"
               "The file is written whole (temporary file + rename) or not at all.\n",
               run_pose);

}  // namespace kinema::cli
