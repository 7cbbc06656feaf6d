// kinema tips FILE [--time T] [--clip K] [--angles A.json]: every bone's tip as JSON.
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/runtime/transformed_tips.h"

namespace kinema::cli {
namespace {

int run_tips(const std::vector<std::string>& args) {
  const Arguments arguments = parse_arguments(args, kPoseOptions, {});
  const OpenedFile input = open_rig_or_document(single_input(arguments));
  const Model& model = input.model;
  const ModelPose pose = pose_from_arguments(input, arguments);
  // One [x, y, z] per line: readable, and still one JSON document.
  std::cout << "[";
  for (size_t i = 0; i < model.skeleton.size(); ++i)
    std::cout << (i ? ",\n " : "\n ") << json_vector(pose.T[i] * rest_tip(model.skeleton[i])).dump();
  std::cout << "\n]\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("tips", "print every bone's tip position as JSON",
               "usage: kinema tips FILE [--time T] [--clip K] [--angles A.json]\n\n"
               "Prints a JSON list with one [x, y, z] per bone in file order: the tip\n"
               "T_i · rest_T_i · (length, 0, 0) in pose space (SPEC §1). Options as for pose.\n",
               run_tips);

}  // namespace kinema::cli
