// Files read through Assimp (load_assimp.h), written here by hand:
//   - an OBJ without a skin opens as one rigid part, its corners as written
//   - a BVH plays as the file says: every joint at every frame where forward
//     kinematics of the file's own channels puts it (a reference computed
//     here from the same numbers), within 1e-6 of the size, and the clip
//     keeps the frame time
//   - a file Assimp cannot read, and an OBJ whose material library lies
//     outside its folder (which is not read), are handled with errors or
//     defaults that name the file
// (FBX files from Blender are checked against Blender's own pose by
// scripts/fbx_blender_check.py; see docs/import.md.)
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "bvh_walk.h"
#include "kinema/document/opened_file.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"

using namespace bvh_walk;

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Joint positions at frame k by the BVH rules: local = T(offset [+ the root's
// position]) · R(first channel) · R(second) · R(third).
std::vector<Eigen::Vector3d> reference_joints(int k) {
  const std::vector<double> channels = frame_channels(k);
  std::vector<Eigen::Affine3d> global(kJoints.size());
  std::vector<Eigen::Vector3d> out;
  for (std::size_t j = 0; j < kJoints.size(); ++j) {
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    Eigen::Vector3d t = kJoints[j].offset;
    if (kJoints[j].parent < 0) t += Eigen::Vector3d(channels[0], channels[1], channels[2]);
    local.translate(t);
    for (int a = 0; a < 3; ++a) {
      const char axis = kJoints[j].rotation_order[a];
      const Eigen::Vector3d unit = axis == 'X' ? Eigen::Vector3d::UnitX() : axis == 'Y' ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      local.rotate(Eigen::AngleAxisd(channels[3 + 3 * j + a] * M_PI / 180.0, unit));
    }
    global[j] = kJoints[j].parent < 0 ? local : global[kJoints[j].parent] * local;
    out.push_back(global[j].translation());
  }
  return out;
}

}  // namespace

TEST(AssimpImport, ObjWithoutASkinOpensAsOneRigidPart) {
  const std::string dir = kinema_test::scratch_dir("assimp_obj");
  const std::string path = write(dir, "box.obj",
                                 "o box\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 0 0 3\nv 2 0 3\nv 2 1 3\nv 0 1 3\n"
                                 "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const kinema::Model model = kinema::load_model(path);
  EXPECT_EQ(model.format, "obj");
  ASSERT_EQ(model.skeleton.size(), 1u);
  EXPECT_EQ(model.skeleton[0].name, "box");
  ASSERT_EQ(model.rigid_parts.size(), 1u);
  EXPECT_EQ(model.V.rows(), 8);
  EXPECT_EQ(model.F.rows(), 12);  // each quad in two triangles
  std::set<std::array<double, 3>> corners;
  for (Eigen::Index v = 0; v < model.V.rows(); ++v) corners.insert({model.V(v, 0), model.V(v, 1), model.V(v, 2)});
  const std::set<std::array<double, 3>> written = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                                                   {0, 0, 3}, {2, 0, 3}, {2, 1, 3}, {0, 1, 3}};
  EXPECT_EQ(corners, written);
  EXPECT_FALSE(model.read_notes.empty());
}

TEST(AssimpImport, BvhPlaysAsTheFileSays) {
  const std::string path = write(kinema_test::scratch_dir("assimp_bvh"), "walk.bvh", bvh_text());
  const kinema::Model model = kinema::load_model(path);
  EXPECT_EQ(model.format, "bvh");
  ASSERT_EQ(model.clips.size(), 1u);
  // Key times pass through glTF's single precision.
  EXPECT_NEAR(model.clips[0].end() - model.clips[0].start(), (kFrames - 1) * kFrameTime, 1e-6);
  std::map<std::string, int> bone;
  for (std::size_t b = 0; b < model.skeleton.size(); ++b) bone[model.skeleton[b].name] = static_cast<int>(b);
  for (const BvhJoint& j : kJoints) ASSERT_TRUE(bone.count(j.name)) << j.name;
  double size = 0.0, worst = 0.0;
  for (int k = 0; k < kFrames; ++k) {
    const std::vector<Eigen::Vector3d> expected = reference_joints(k);
    kinema::Skeleton posed;
    kinema::Transforms T;
    kinema::pose_at(model, 0, model.clips[0].start() + k * kFrameTime, posed, T);
    for (std::size_t j = 0; j < kJoints.size(); ++j) {
      const int b = bone[kJoints[j].name];
      const Eigen::Vector3d joint = T[b] * model.skeleton[b].rest_T.translation();
      worst = std::max(worst, (joint - expected[j]).norm());
      size = std::max(size, expected[j].norm());
    }
  }
  std::cout << "BVH joints from the file's forward kinematics: " << worst << " (" << worst / size << " of the size)\n";
  EXPECT_LE(worst, 1e-6 * size);
}

TEST(AssimpImport, AFileAssimpCannotReadIsAnErrorNamingIt) {
  const std::string path = write(kinema_test::scratch_dir("assimp_garbage"), "rig.fbx", std::string(4096, '\x5a'));
  try {
    kinema::load_model(path);
    FAIL() << "garbage loaded";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("Assimp cannot read it"), std::string::npos) << e.what();
  }
}

TEST(AssimpImport, AMaterialLibraryOutsideTheFolderIsNotRead) {
  const std::string root = kinema_test::scratch_dir("assimp_outside");
  std::filesystem::create_directories(root + "/rig");
  write(root, "outside.mtl", "newmtl paint\nKd 1 0 0\n");
  write(root + "/rig", "inside.mtl", "newmtl paint\nKd 0 1 0\n");
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n";
  const kinema::Model inside = kinema::load_model(write(root + "/rig", "inside.obj", "mtllib inside.mtl\n" + triangle));
  // The triangle's material (an OBJ's materials start with Assimp's default one).
  auto colour = [](const kinema::Model& m) -> Eigen::Vector3d {
    return m.face_material.empty() || m.face_material[0] < 0 ? Eigen::Vector3d(-1, -1, -1)
                                                            : Eigen::Vector3d(m.materials[m.face_material[0]].base_colour.head<3>());
  };
  EXPECT_EQ(colour(inside), Eigen::Vector3d(0, 1, 0));
  const kinema::Model outside = kinema::load_model(write(root + "/rig", "outside.obj", "mtllib ../outside.mtl\n" + triangle));
  EXPECT_NE(colour(outside), Eigen::Vector3d(1, 0, 0)) << "read ../outside.mtl";
}
