// Skeleton editing commands (commands.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "kinema/document/command_checks.h"
#include "kinema/document/commands.h"
#include "kinema/rigging/mirror_names.h"
#include "kinema/runtime/bone_named.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/parents_first_order.h"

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

Command delete_bone(int bone, std::shared_ptr<const Model> rig) {
  const std::string label = "Delete bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (s.skeleton.size() == 1) reject(label, "a skeleton keeps at least one bone");
            const int parent = s.skeleton[bone].parent;
            // The bone's weights go where its children go; a root's to its first child.
            int heir = parent;
            for (std::size_t c = 0; c < s.skeleton.size() && heir < 0; ++c)
              if (s.skeleton[c].parent == bone) heir = static_cast<int>(c);
            const bool rig_bone = bone < rig_bone_count(s, *rig);
            if (s.weights || rig_bone) {
              try {
                s.weights = (s.weights ? s.weights : PaintedWeights::from_rig(rig))->with_bone_deleted(bone, heir);
              } catch (const Error& e) {
                reject(label, "bone \"" + s.skeleton[bone].name + "\" holds weights (" + e.problem() + ")");
              }
            }
            if (rig_bone || s.rig_bones) s.rig_bones = rig_bones_without(*rig, s.rig_bones.get(), bone, heir);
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
            for (DocumentClip& clip : s.clips) {
              for (std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks}) {
                tracks->erase(std::remove_if(tracks->begin(), tracks->end(), [&](const Track& t) { return t.bone == bone; }),
                              tracks->end());
                for (Track& t : *tracks) t.bone = moved(t.bone);
              }
              // A retargeted clip made again maps onto the bones there are.
              if (clip.retargeted) {
                auto& pairs = clip.retargeted->bones;
                pairs.erase(std::remove_if(pairs.begin(), pairs.end(), [&](const auto& p) { return p.first == s.skeleton[bone].name; }),
                            pairs.end());
              }
            }
            s.targets.erase(std::remove_if(s.targets.begin(), s.targets.end(),
                                           [&](const IkTarget& t) { return t.bone == bone; }),
                            s.targets.end());
            for (IkTarget& t : s.targets) t.bone = moved(t.bone);
            s.skeleton = std::move(bones);
            s.posed = std::move(posed);
          }};
}

Command reparent_bone(int bone, int parent) {
  const std::string label = "Reparent bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (parent != -1) check_bone(s, parent, label);
            for (int p = parent; p >= 0; p = s.skeleton[p].parent)
              if (p == bone)
                reject(label, "bone \"" + s.skeleton[parent].name + "\" hangs under \"" + s.skeleton[bone].name +
                                  "\": a bone cannot be its own ancestor");
            s.skeleton[bone].parent = parent;
          }};
}

namespace {

// Across the plane x = 0 of rest space. A frame's columns become (S·x, S·y,
// −S·z) with S = diag(−1, 1, 1), a rotation again, so that the bone's axis
// mirrors and the angles (a, b, c) of one side pose the other as (−a, b, −c):
// the bend keeps its limits and the twists' limits turn round.
Eigen::Affine3d mirrored_rest(const Eigen::Affine3d& rest) {
  const Eigen::Matrix3d S = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  Eigen::Affine3d out = Eigen::Affine3d::Identity();
  out.linear() = S * rest.linear() * Eigen::Vector3d(1, 1, -1).asDiagonal();
  out.translation() = S * rest.translation();
  return out;
}

}  // namespace

Command symmetrise_bones(const std::vector<int>& bones) {
  const std::string label = "Symmetrise " + std::to_string(bones.size()) + " bone" + (bones.size() == 1 ? "" : "s");
  return {label, "", [=](DocumentState& s) {
            std::vector<char> chosen(s.skeleton.size(), 0);
            for (const int b : bones) {
              check_bone(s, b, label);
              chosen[b] = 1;
            }
            // Both bones of a pair chosen: the right one is mirrored onto the left, as Blender does.
            for (const int b : bones) {
              const int other = bone_named(s.skeleton, mirrored_name(s.skeleton[b].name));
              if (other >= 0 && other != b && chosen[other] && side_of(s.skeleton[b].name) == Side::Left) chosen[b] = 0;
            }
            // Parents first, so that a chain's mirrored parent exists before its children.
            bool any = false;
            for (const int b : parents_first_order(s.skeleton)) {
              if (!chosen[b]) continue;  // the order is of the bones before any was added
              const Bone source = s.skeleton[b];
              const std::string name = mirrored_name(source.name);
              if (name == source.name) continue;  // on the plane: nothing to mirror onto
              any = true;
              int other = bone_named(s.skeleton, name);
              if (other < 0) {
                Bone added;
                added.name = name;
                s.skeleton.push_back(added);
                s.posed.push_back(0);
                other = static_cast<int>(s.skeleton.size()) - 1;
              }
              Bone& target = s.skeleton[other];
              target.rest_T = mirrored_rest(source.rest_T);
              target.length = source.length;
              if (source.parent >= 0) {
                const int mirrored_parent = bone_named(s.skeleton, mirrored_name(s.skeleton[source.parent].name));
                target.parent = mirrored_parent >= 0 ? mirrored_parent : source.parent;
              } else {
                target.parent = -1;
              }
              const Eigen::Vector3d flip(-1, 1, -1);
              Eigen::Vector3d lo = source.xzx_max.cwiseProduct(flip), hi = source.xzx_min.cwiseProduct(flip);
              lo[1] = source.xzx_min[1];
              hi[1] = source.xzx_max[1];
              set_limits(other, lo, hi).apply(s);
            }
            if (!any) reject(label, "no chosen bone has a side in its name (.L, _R, Left, Right...)");
            try {
              parents_first_order(s.skeleton);
            } catch (const Error&) {
              reject(label, "the mirrored parents would make a bone its own ancestor");
            }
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
