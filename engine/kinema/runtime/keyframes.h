#pragma once
// Keyframe tracks of pose angles (SPEC §2).
//
// A track animates one bone's xzx angles (or, as a clip's translation track,
// the offset of its joint in model units, clip.h). Keys are sorted by time with no two
// at the same time (loaders reject duplicates). Outside the key range the value
// is the first/last key; a track with one key is constant.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace kinema {

enum class Interpolation { CatmullRom, Linear, Step };

// (time in seconds, xzx in degrees)
using Keyframe = std::pair<double, Eigen::Vector3d>;

struct Track {
  int bone = -1;
  Interpolation interpolation = Interpolation::CatmullRom;
  std::vector<Keyframe> keys;
};

// Value of a track at time t with its own interpolation.
// Requires at least one key.
Eigen::Vector3d sample_track(const Track& track, double t);

// (time in seconds, weight)
using WeightKey = std::pair<double, double>;

// A track of one morph target's weight (the editor's morph keys), with the
// same key rules and interpolations as a bone's track.
struct MorphTrack {
  int set = -1;     // index into Model::morphs
  int target = -1;  // index into that set's targets
  Interpolation interpolation = Interpolation::CatmullRom;
  std::vector<WeightKey> keys;
};

// Weight of a morph track at time t, interpolated exactly as sample_track
// interpolates each angle. Requires at least one key.
double sample_morph_track(const MorphTrack& track, double t);

// Sorts keys by time, as loaders must (SPEC §2). Returns the index of the
// first key whose time equals its predecessor's (a load error), or -1.
int sort_keys_by_time(std::vector<Keyframe>& keys);
int sort_keys_by_time(std::vector<WeightKey>& keys);

// "catmull-rom", "linear", "step": the names used in files and on the command line.
const char* interpolation_name(Interpolation interpolation);
// Returns false when the name is none of those.
bool parse_interpolation(const std::string& name, Interpolation& interpolation);

}  // namespace kinema
