#pragma once
// Which bone of a source skeleton drives each bone of a target skeleton, found
// by names, for retargeting (retarget_job.h).
//
// Names are read as a rigger writes them: a namespace or path before the last
// ':' or '|' ("mixamorig:LeftArm", "Armature|hips") and a "Bip01" prefix are
// dropped; the name is split into words at separators (. _ - space) and at
// case changes ("LeftUpLeg" is left, up, leg; "LHipJoint" is L, hip, joint);
// a word l/left or r/right gives the side (Blender's ".L", Mixamo's "Left",
// CMU's "LHipJoint" and "lhumerus"); the other words, joined, name the body
// part, and synonyms name it the same way on every rig (pelvis = hips,
// clavicle = shoulder, upper arm = arm = humerus, lower arm = forearm, up leg
// = thigh = femur, leg = shin = calf = tibia, ...).
//
// A target bone takes the source bone with the same name (case and separators
// aside), else the one with the same side and body part; a source bone drives
// at most one target bone (the first, parents first).
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

// How a name reads: its side ('L', 'R' or 0) and its body part, the synonym's
// canonical word where it has one ("thigh" for "LeftUpLeg").
struct BoneNameParts {
  char side = 0;
  std::string part;
};
BoneNameParts read_bone_name(const std::string& name);

// Inputs:
//   target, source  skeletons (names and parents)
// Outputs:
//   returns  #target bones: the index of the source bone that drives each, or -1
std::vector<int> find_bone_map(const Skeleton& target, const Skeleton& source);

// The length of a skeleton's leg: the lengths of its thigh and shin (by
// read_bone_name), on the first side that has both; 0 when none has.
double leg_length(const Skeleton& skeleton);

}  // namespace kinema
