#include "kinema/runtime/keyframes.h"

#include "kinema/runtime/catmull_rom_interpolation.h"

namespace kinema {

Eigen::Vector3d sample_track(const Track& track, double t) {
  switch (track.interpolation) {
    case Interpolation::Linear: return linear_interpolation(track.keys, t);
    case Interpolation::Step: return step_interpolation(track.keys, t);
    case Interpolation::CatmullRom: break;
  }
  return catmull_rom_interpolation(track.keys, t);
}

const char* interpolation_name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::Linear: return "linear";
    case Interpolation::Step: return "step";
    case Interpolation::CatmullRom: break;
  }
  return "catmull-rom";
}

bool parse_interpolation(const std::string& name, Interpolation& interpolation) {
  for (const Interpolation candidate : {Interpolation::CatmullRom, Interpolation::Linear, Interpolation::Step}) {
    if (name == interpolation_name(candidate)) {
      interpolation = candidate;
      return true;
    }
  }
  return false;
}

}  // namespace kinema
