#pragma once
// A small BVH file written by hand, for the Assimp import tests and the
// editor's: five joints with three rotation orders, six frames of smooth
// motion; frame_channels gives the numbers the file holds.
#include <Eigen/Core>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace bvh_walk {

// A BVH skeleton and its motion, written out and evaluated by hand.
struct BvhJoint {
  std::string name;
  int parent;
  Eigen::Vector3d offset;
  std::string rotation_order;  // the rotation channels in the file's order, e.g. "ZXY"
};

inline const std::vector<BvhJoint> kJoints = {
    {"Hips", -1, {0, 0, 0}, "ZXY"},       {"LeftUpLeg", 0, {1, 0, 0}, "ZXY"},  {"LeftLeg", 1, {0, -4, 0}, "XYZ"},
    {"Spine", 0, {0, 3, 0}, "YXZ"},       {"Neck", 3, {0, 2.5, 0.2}, "ZYX"}};
// Per joint, its end site (offset), or none.
inline const std::map<int, Eigen::Vector3d> kEndSites = {{2, {0, -4, 0}}, {4, {0, 1, 0}}};
constexpr double kFrameTime = 0.0333333;

// Frame k's channels: the root's position, then each joint's three angles
// (degrees, in its rotation order).
inline std::vector<double> frame_channels(int k) {
  std::vector<double> out = {0.5 * k, 10.0 - 0.25 * k, -0.1 * k};
  for (std::size_t j = 0; j < kJoints.size(); ++j)
    for (int a = 0; a < 3; ++a) out.push_back(std::sin(0.7 * k + 1.3 * j + 2.1 * a) * (25.0 + 10.0 * a));
  return out;
}
constexpr int kFrames = 6;

inline std::string bvh_text() {
  std::ostringstream out;
  out << "HIERARCHY\n";
  std::function<void(int, int)> joint = [&](int j, int depth) {
    const std::string pad(2 * depth, ' ');
    const BvhJoint& b = kJoints[j];
    out << pad << (b.parent < 0 ? "ROOT " : "JOINT ") << b.name << "\n" << pad << "{\n";
    out << pad << "  OFFSET " << b.offset.x() << " " << b.offset.y() << " " << b.offset.z() << "\n";
    out << pad << "  CHANNELS " << (b.parent < 0 ? "6 Xposition Yposition Zposition" : "3");
    for (const char axis : b.rotation_order) out << " " << axis << "rotation";
    out << "\n";
    for (std::size_t c = 0; c < kJoints.size(); ++c)
      if (kJoints[c].parent == j) joint(static_cast<int>(c), depth + 1);
    if (kEndSites.count(j)) {
      const Eigen::Vector3d& e = kEndSites.at(j);
      out << pad << "  End Site\n" << pad << "  {\n" << pad << "    OFFSET " << e.x() << " " << e.y() << " " << e.z() << "\n"
          << pad << "  }\n";
    }
    out << pad << "}\n";
  };
  joint(0, 0);
  out << "MOTION\nFrames: " << kFrames << "\nFrame Time: " << kFrameTime << "\n";
  out.precision(17);
  for (int k = 0; k < kFrames; ++k) {
    const std::vector<double> channels = frame_channels(k);
    for (std::size_t c = 0; c < channels.size(); ++c) out << (c ? " " : "") << channels[c];
    out << "\n";
  }
  return out.str();
}

}  // namespace bvh_walk
