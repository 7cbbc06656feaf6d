// glTF rigid parts (mesh nodes without a skin): each becomes a bone, is posed
// by its node's global transform (SPEC §4), can be posed by hand like a
// joint, and survives export and re-import. Expected values come from the node
// transforms composed by hand (gltf_rigid_rigs.h), never from the loader.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/gltf_rigid_rigs.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

kinema::Model load_written(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("gltf_rigid_" + name) + "/rig.gltf";
  f.write_gltf(path);
  return kinema::load_gltf(path);
}

// Posed vertices at time t of clip 0, or at the skeleton's angles (clip -1).
Eigen::MatrixXd posed(const kinema::Model& model, int clip, double t) {
  kinema::Skeleton skeleton;
  kinema::Transforms T;
  kinema::pose_at(model, clip, t, skeleton, T);
  Eigen::MatrixXd U, NU;
  kinema::skin_reference(kinema::SkinningMethod::Lbs, model.skin, model.V, model.N, T, U, NU);
  return U;
}

// Expects rows first..first+2 of U to be the triangle mapped by G.
void expect_triangle(const Eigen::MatrixXd& U, int first, const Eigen::Affine3d& G, double tolerance,
                     const std::string& what) {
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d expected = G * triangle()[k];
    EXPECT_LT((U.row(first + k).transpose() - expected).norm(), tolerance) << what << " vertex " << k;
  }
}

void expect_vector(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance,
                   const std::string& what) {
  EXPECT_LT((actual - expected).norm(), tolerance) << what << ": " << actual.transpose() << " vs " << expected.transpose();
}

}  // namespace

TEST(GltfRigidParts, EveryMeshNodeWithoutASkinBecomesABone) {
  const kinema::Model model = load_written(mechanical_rig(), "bones");
  ASSERT_EQ(model.skeleton.size(), 3u);
  EXPECT_EQ(model.skeleton[0].name, "base");
  EXPECT_EQ(model.skeleton[1].name, "arm");
  EXPECT_EQ(model.skeleton[2].name, "wheel");
  EXPECT_EQ(model.skeleton[0].parent, -1);
  EXPECT_EQ(model.skeleton[1].parent, 0) << "the pivot node has no mesh, so the arm hangs from the base";
  EXPECT_EQ(model.skeleton[2].parent, -1);
  ASSERT_EQ(model.rigid_parts.size(), 3u);
  ASSERT_EQ(model.V.rows(), 9);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(model.rigid_parts[k].bone, k);
    EXPECT_EQ(model.rigid_parts[k].first_vertex, 3 * k);
    EXPECT_EQ(model.rigid_parts[k].vertex_count, 3);
    EXPECT_EQ(model.rigid_parts[k].first_face, k);
    EXPECT_EQ(model.rigid_parts[k].face_count, 1);
    for (int j = 3 * k; j < 3 * k + 3; ++j) {
      float on_bone = 0.0f;
      for (int s = 0; s < model.skin.influences; ++s)
        if (model.skin.bones()[j * model.skin.influences + s] == k) on_bone += model.skin.weights[j * model.skin.influences + s];
      EXPECT_EQ(on_bone, 1.0f) << "vertex " << j;
    }
  }
}

TEST(GltfRigidParts, RestPositionsAreTheNodesGlobalRestTransforms) {
  const kinema::Model model = load_written(mechanical_rig(), "rest");
  const MechanicalPose rest = mechanical_pose(0.0);
  expect_triangle(model.V, 0, rest.base, 1e-12, "base");
  expect_triangle(model.V, 3, rest.arm, 1e-12, "arm");
  expect_triangle(model.V, 6, rest.wheel, 1e-12, "wheel");
  expect_triangle(posed(model, -1, 0.0), 3, rest.arm, 1e-12, "arm at zero angles");
  // Normals follow the inverse transpose: the arm's scale keeps +z, the wheel's quarter turn about x sends it to -y.
  expect_vector(model.N.row(3).transpose(), Eigen::Vector3d(0, 0, 1), 1e-12, "arm normal");
  expect_vector(model.N.row(6).transpose(), Eigen::Vector3d(0, -1, 0), 1e-12, "wheel normal");
}

TEST(GltfRigidParts, AClipPosesEachPartByItsNodesGlobalTransform) {
  const kinema::Model model = load_written(mechanical_rig(), "clip");
  ASSERT_EQ(model.clips.size(), 1u);
  for (const double t : {0.0, 0.25, 0.5, 1.0}) {
    const Eigen::MatrixXd U = posed(model, 0, t);
    const MechanicalPose pose = mechanical_pose(t);
    const std::string when = " at t = " + std::to_string(t);
    expect_triangle(U, 0, pose.base, 1e-12, "base" + when);
    expect_triangle(U, 3, pose.arm, 1e-12, "arm" + when);
    expect_triangle(U, 6, pose.wheel, 1e-12, "wheel" + when);
  }
  // Halfway: the base at x = 2, the pivot at (2, 2, 0) turned 135°, the arm's origin one unit along that.
  const Eigen::MatrixXd U = posed(model, 0, 0.5);
  expect_vector(U.row(3).transpose(), Eigen::Vector3d(2 - std::sqrt(0.5), 2 + std::sqrt(0.5), 0), 1e-12, "arm origin");
}

TEST(GltfRigidParts, RestFramesFollowTheJointRules) {
  const kinema::Model model = load_written(mechanical_rig(), "frames");
  const kinema::Skeleton& s = model.skeleton;
  // The base points at its child part's origin, (1, 3, 0); the arm, a leaf, keeps that direction and length.
  expect_vector(s[0].rest_T.translation(), Eigen::Vector3d(1, 0, 0), 1e-12, "base origin");
  expect_vector(s[0].rest_T.linear().col(0), Eigen::Vector3d(0, 1, 0), 1e-12, "base +x");
  EXPECT_NEAR(s[0].length, 3.0, 1e-12);
  expect_vector(s[1].rest_T.translation(), Eigen::Vector3d(1, 3, 0), 1e-12, "arm origin");
  expect_vector(s[1].rest_T.linear().col(0), Eigen::Vector3d(0, 1, 0), 1e-12, "arm +x");
  EXPECT_NEAR(s[1].length, 3.0, 1e-12);
  // The wheel, a lone root: its bind +x, a tenth of the rest mesh's diagonal ((0,0,0)..(2,5,4)).
  expect_vector(s[2].rest_T.translation(), Eigen::Vector3d(0, 0, 3), 1e-12, "wheel origin");
  expect_vector(s[2].rest_T.linear().col(0), Eigen::Vector3d(1, 0, 0), 1e-12, "wheel +x");
  EXPECT_NEAR(s[2].length, 0.1 * std::sqrt(45.0), 1e-12);
}

TEST(GltfRigidParts, BendingAPartByHandCarriesItsChildPart) {
  kinema::Model model = load_written(mechanical_rig(), "by_hand");
  // The base's canonical z (the bend axis) is the bind frame's +x made orthogonal to its +y: world +x.
  model.skeleton[0].xzx = Eigen::Vector3d(0, 90, 0);
  const Eigen::MatrixXd U = posed(model, -1, 0.0);
  // A quarter turn about the world x axis through (1, 0, 0).
  expect_vector(U.row(2).transpose(), Eigen::Vector3d(1, 0, 1), 1e-12, "base corner (1,1,0)");
  expect_vector(U.row(3).transpose(), Eigen::Vector3d(1, 0, 3), 1e-12, "arm origin (1,3,0)");
  expect_vector(U.row(4).transpose(), Eigen::Vector3d(1, 0, 5), 1e-12, "arm corner (1,5,0)");
  expect_triangle(U, 6, mechanical_pose(0.0).wheel, 1e-12, "the wheel is not below the base");
}

TEST(GltfRigidParts, APropOnAHandIsABoneBelowItAndFollowsItsNode) {
  const kinema::Model model = load_written(character_with_prop(), "prop");
  ASSERT_EQ(model.skeleton.size(), 3u);
  EXPECT_EQ(model.skeleton[2].name, "sword");
  EXPECT_EQ(model.skeleton[2].parent, 1);
  ASSERT_EQ(model.rigid_parts.size(), 1u);
  EXPECT_EQ(model.rigid_parts[0].first_vertex, 6) << "vertices by node: the skinned arm (node 2), then the sword";
  for (const double t : {0.0, 0.5, 1.0}) {
    const Eigen::MatrixXd U = posed(model, 0, t);
    expect_triangle(U, 6, sword_pose(t), 1e-12, "sword at t = " + std::to_string(t));
    // The skinned vertex (2, 0, 0) on the hand: G(hand) · IBM(hand) · p.
    const Eigen::Vector3d hand = move(1, 0, 0) * rz(90 * t) * move(-1, 0, 0) * Eigen::Vector3d(2, 0, 0);
    expect_vector(U.row(4).transpose(), hand, 1e-12, "skinned hand vertex");
  }
}

TEST(GltfRigidParts, APropDoesNotTurnTheHandHoldingIt) {
  GltfFile without = character_with_prop();
  without.doc["nodes"][1].erase("children");
  without.doc["nodes"].erase(3);
  const kinema::Model plain = load_written(without, "no_prop");
  const kinema::Model model = load_written(character_with_prop(), "with_prop");
  for (int b = 0; b < 2; ++b) {
    EXPECT_LT((model.skeleton[b].rest_T.matrix() - plain.skeleton[b].rest_T.matrix()).norm(), 1e-15) << b;
    EXPECT_EQ(model.skeleton[b].length, plain.skeleton[b].length) << b;
  }
  // The sword, a leaf, keeps its parent's direction and length from its own bind origin.
  expect_vector(model.skeleton[2].rest_T.translation(), Eigen::Vector3d(1.5, 0, 0), 1e-12, "sword origin");
  expect_vector(model.skeleton[2].rest_T.linear().col(0), Eigen::Vector3d(1, 0, 0), 1e-12, "sword +x");
  EXPECT_EQ(model.skeleton[2].length, model.skeleton[1].length);
}

TEST(GltfRigidParts, AMirroringNodeKeepsItsTrianglesFacingOut) {
  GltfFile f = mechanical_rig();
  f.doc["nodes"][2]["scale"] = {-2, 1, 1};
  const kinema::Model model = load_written(f, "mirror");
  // The file's winding (0, 1, 2) is reversed for the mirrored arm, the others keep it.
  EXPECT_EQ(model.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(model.F.row(1), Eigen::RowVector3i(3, 5, 4));
}

TEST(GltfRigidParts, RejectsARigidMeshOnANodeScaledToZero) {
  GltfFile f = mechanical_rig();
  f.doc["nodes"][2]["scale"] = {0, 1, 1};
  try {
    load_written(f, "zero_scale");
    FAIL() << "loaded";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.place(), "nodes[2]");
    EXPECT_NE(e.problem().find("singular"), std::string::npos) << e.what();
  }
}

TEST(GltfRigidParts, RejectsAPropOnAJointWhoseNodeIsScaledToZero) {
  GltfFile f = character_with_prop();
  f.doc["nodes"][1]["scale"] = {1, 0, 1};  // the joint itself skins by its inverse bind matrix; the prop has no pose
  try {
    load_written(f, "zero_scale_above");
    FAIL() << "loaded";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.place(), "nodes[1]");
    EXPECT_NE(e.problem().find("singular"), std::string::npos) << e.what();
  }
}

// Export writes each part back as a mesh on its bone's node, without a skin;
// the re-import has the same bones, parts, rest frames and poses.
void expect_same_rig_after_export(const GltfFile& f, const std::string& name) {
  const kinema::Model original = load_written(f, name);
  const std::string out = kinema_test::scratch_dir("gltf_rigid_export_" + name) + "/out.gltf";
  kinema::export_gltf(original, {0}, 60.0, out, "");
  const kinema::Model back = kinema::load_gltf(out);

  const json document = ReferenceGltf(out).doc;
  for (const kinema::RigidPart& part : original.rigid_parts) {
    const json& node = document["nodes"][part.bone];
    EXPECT_TRUE(node.contains("mesh")) << "the part is a mesh on its bone's node";
    EXPECT_FALSE(node.contains("skin")) << "and moves with that node alone";
  }

  ASSERT_EQ(back.skeleton.size(), original.skeleton.size());
  for (std::size_t b = 0; b < back.skeleton.size(); ++b) {
    EXPECT_EQ(back.skeleton[b].name, original.skeleton[b].name);
    EXPECT_EQ(back.skeleton[b].parent, original.skeleton[b].parent);
    EXPECT_LT((back.skeleton[b].rest_T.matrix() - original.skeleton[b].rest_T.matrix()).norm(), 1e-6) << b;
    EXPECT_NEAR(back.skeleton[b].length, original.skeleton[b].length, 1e-6) << b;
  }
  ASSERT_EQ(back.rigid_parts.size(), original.rigid_parts.size());
  ASSERT_EQ(back.V.rows(), original.V.rows());
  // The re-import lists the parts first (by bone), then the skinned vertices.
  std::vector<int> order;
  for (const kinema::RigidPart& part : original.rigid_parts)
    for (int j = 0; j < part.vertex_count; ++j) order.push_back(part.first_vertex + j);
  std::vector<char> in_part(original.V.rows(), 0);
  for (const int j : order) in_part[j] = 1;
  for (int j = 0; j < original.V.rows(); ++j)
    if (!in_part[j]) order.push_back(j);
  for (std::size_t k = 0; k < original.rigid_parts.size(); ++k) {
    EXPECT_EQ(back.rigid_parts[k].bone, original.rigid_parts[k].bone);
    EXPECT_EQ(back.rigid_parts[k].vertex_count, original.rigid_parts[k].vertex_count);
  }

  auto expect_same_pose = [&](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tolerance, const std::string& when) {
    for (std::size_t k = 0; k < order.size(); ++k)
      EXPECT_LT((b.row(static_cast<Eigen::Index>(k)) - a.row(order[k])).norm(), tolerance) << when << " vertex " << order[k];
  };
  // Float storage bounds the difference: about 1e-7 of the model's size of 5 to 7 units.
  for (const double t : {0.0, 0.3, 0.5, 1.0})
    expect_same_pose(posed(original, 0, t), posed(back, 0, t), 5e-6, "t = " + std::to_string(t));
  // Posing by hand means the same on both: the rest frames came back.
  kinema::Model original_posed = original, back_posed = back;
  for (std::size_t b = 0; b < original.skeleton.size(); ++b) {
    const Eigen::Vector3d angles(10.0 * b + 5, 20.0 - 7 * b, 3.0 * b);
    original_posed.skeleton[b].xzx = back_posed.skeleton[b].xzx = angles;
  }
  expect_same_pose(posed(original_posed, -1, 0), posed(back_posed, -1, 0), 5e-6, "by hand");
}

TEST(GltfRigidParts, AMechanicalRigComesBackFromExportAsItWent) {
  expect_same_rig_after_export(mechanical_rig(), "mechanical");
}

TEST(GltfRigidParts, ACharacterWithAPropComesBackFromExportAsItWent) {
  expect_same_rig_after_export(character_with_prop(), "prop");
}
