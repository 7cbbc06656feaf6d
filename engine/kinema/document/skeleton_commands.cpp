// Skeleton editing commands (commands.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "kinema/document/command_checks.h"
#include "kinema/document/commands.h"

namespace kinema {
namespace {

using command_checks::check_bone;
using command_checks::reject;

void check_point(const Eigen::Vector3d& p, const std::string& command) {
  if (!p.allFinite()) reject(command, "positions must be finite numbers");
}

Eigen::Vector3d joint_of(const Bone& b) { return b.rest_T.translation(); }
Eigen::Vector3d tip_of(const Bone& b) { return b.rest_T * Eigen::Vector3d(b.length, 0, 0); }

// Puts a bone between two points, turning its frame by the shortest arc.
void place(Bone& bone, const Eigen::Vector3d& joint, const Eigen::Vector3d& tip, const std::string& command) {
  const Eigen::Vector3d along = tip - joint;
  if (!(along.norm() > 0)) reject(command, "bone \"" + bone.name + "\" would have no length");
  const Eigen::Matrix3d turn =
      Eigen::Quaterniond::FromTwoVectors(bone.rest_T.linear().col(0), along).toRotationMatrix();
  Eigen::Affine3d rest = Eigen::Affine3d::Identity();
  rest.linear() = turn * bone.rest_T.linear();
  rest.translation() = joint;
  bone.rest_T = rest;
  bone.length = along.norm();
}

// The bones whose joints lie at bone b's tip (connected children).
std::vector<int> connected_children(const Skeleton& skeleton, int b) {
  std::vector<int> out;
  const double tolerance = 1e-6 * std::max(skeleton[b].length, 1e-12);
  for (std::size_t c = 0; c < skeleton.size(); ++c)
    if (skeleton[c].parent == b && (joint_of(skeleton[c]) - tip_of(skeleton[b])).norm() <= tolerance)
      out.push_back(static_cast<int>(c));
  return out;
}

bool connected_to_parent(const Skeleton& skeleton, int b) {
  const int p = skeleton[b].parent;
  if (p < 0) return false;
  const std::vector<int> children = connected_children(skeleton, p);
  return std::find(children.begin(), children.end(), b) != children.end();
}

}  // namespace

Command move_joint(int bone, const Eigen::Vector3d& position, const std::string& merge_key) {
  const std::string label = "Move the joint of bone " + std::to_string(bone);
  return {label, merge_key, [=](DocumentState& s) {
            check_bone(s, bone, label);
            check_point(position, label);
            Skeleton& k = s.skeleton;
            // The parent's tip follows when it lay at this joint (a connected chain).
            if (connected_to_parent(k, bone)) {
              const int p = k[bone].parent;
              const std::vector<int> siblings = connected_children(k, p);
              place(k[p], joint_of(k[p]), position, label);
              for (const int c : siblings)
                if (c != bone) place(k[c], position, tip_of(k[c]), label);
            }
            place(k[bone], position, tip_of(k[bone]), label);
          }};
}

Command move_tip(int bone, const Eigen::Vector3d& position, const std::string& merge_key) {
  const std::string label = "Move the tip of bone " + std::to_string(bone);
  return {label, merge_key, [=](DocumentState& s) {
            check_bone(s, bone, label);
            check_point(position, label);
            Skeleton& k = s.skeleton;
            const std::vector<int> children = connected_children(k, bone);
            place(k[bone], joint_of(k[bone]), position, label);
            for (const int c : children) place(k[c], position, tip_of(k[c]), label);
          }};
}

Command rename_bone(int bone, const std::string& name) {
  const std::string label = "Rename bone " + std::to_string(bone) + " to \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (name.empty()) reject(label, "a bone needs a name");
            for (std::size_t b = 0; b < s.skeleton.size(); ++b)
              if (static_cast<int>(b) != bone && s.skeleton[b].name == name)
                reject(label, "bone " + std::to_string(b) + " is named \"" + name + "\" already");
            s.skeleton[bone].name = name;
          }};
}

Command add_bone(int parent, const Eigen::Vector3d& joint, const Eigen::Vector3d& tip, const std::string& name) {
  const std::string label = "Add bone \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            if (parent != -1) check_bone(s, parent, label);
            check_point(joint, label);
            check_point(tip, label);
            if (name.empty()) reject(label, "a bone needs a name");
            for (const Bone& b : s.skeleton)
              if (b.name == name) reject(label, "a bone named \"" + name + "\" exists already");
            Bone bone;
            bone.name = name;
            bone.parent = parent;
            // Start from the parent's frame, so that a chain keeps one roll.
            if (parent >= 0) bone.rest_T.linear() = s.skeleton[parent].rest_T.linear();
            place(bone, joint, tip, label);
            s.skeleton.push_back(bone);
            s.posed.push_back(0);
          }};
}

Command delete_bone(int bone, int rig_bones) {
  const std::string label = "Delete bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (bone < rig_bones)
              reject(label, "bone \"" + s.skeleton[bone].name +
                                "\" is one of the rig's: its weights and clips refer to it (only bones added here can go)");
            const int parent = s.skeleton[bone].parent;
            // Indices above the deleted bone shift down by one.
            const auto moved = [&](int b) { return b > bone ? b - 1 : b; };
            Skeleton bones;
            std::vector<char> posed;
            for (std::size_t b = 0; b < s.skeleton.size(); ++b) {
              if (static_cast<int>(b) == bone) continue;
              Bone kept = s.skeleton[b];
              if (kept.parent == bone) kept.parent = parent;
              if (kept.parent >= 0) kept.parent = moved(kept.parent);
              bones.push_back(kept);
              posed.push_back(s.posed[b]);
            }
            for (DocumentClip& clip : s.clips)
              for (std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks}) {
                tracks->erase(std::remove_if(tracks->begin(), tracks->end(), [&](const Track& t) { return t.bone == bone; }),
                              tracks->end());
                for (Track& t : *tracks) t.bone = moved(t.bone);
              }
            s.targets.erase(std::remove_if(s.targets.begin(), s.targets.end(),
                                           [&](const IkTarget& t) { return t.bone == bone; }),
                            s.targets.end());
            for (IkTarget& t : s.targets) t.bone = moved(t.bone);
            s.skeleton = std::move(bones);
            s.posed = std::move(posed);
          }};
}

std::string unused_bone_name(const Skeleton& skeleton, const std::string& wanted) {
  const std::string base = wanted.empty() ? "bone" : wanted;
  const auto taken = [&](const std::string& name) {
    return std::any_of(skeleton.begin(), skeleton.end(), [&](const Bone& b) { return b.name == name; });
  };
  std::string name = base;
  for (int k = 1; taken(name); ++k) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, ".%03d", k);
    name = base + suffix;
  }
  return name;
}

}  // namespace kinema
