// Loads a rig with the installed engine and prints its bone count and the
// first bone's tip at the rest pose: "bones N tip x y z".
#include <cstdio>
#include <exception>

#include "kinema/offline/load_model.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/transformed_tips.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const kinema::Model model = kinema::load_model(argv[1]);
    kinema::Transforms T;
    kinema::forward_kinematics(model.skeleton, T);
    const Eigen::Vector3d tip = T[0] * kinema::rest_tip(model.skeleton[0]);
    std::printf("bones %zu tip %.9g %.9g %.9g\n", model.skeleton.size(), tip.x(), tip.y(), tip.z());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
