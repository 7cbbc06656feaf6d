// glTF loading: bones, mesh, influences and clips of the Khronos sample rigs
// and of tiny hand-made files, checked against an independent reading of the
// same files (gltf_test_file.h) or against values worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "gltf_test_file.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/forward_kinematics.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

struct Asset {
  const char* file;
  int bones, vertices, clips;
};

const Asset kAssets[] = {{"gltf/SimpleSkin/SimpleSkin.gltf", 2, 10, 1},
                         {"gltf/RiggedSimple/RiggedSimple.gltf", 2, 160, 1},
                         {"gltf/RiggedFigure/RiggedFigure.gltf", 19, 370, 1},
                         {"gltf/Fox/Fox.glb", 24, 1728, 3}};

// The (bone, weight) pairs of vertex j with non-zero weight, by bone.
std::map<int, double> influences(const kinema::CompactSkin& skin, int j) {
  std::map<int, double> out;
  for (int k = 0; k < skin.influences; ++k)
    if (skin.weights[j * skin.influences + k] > 0) out[skin.bones()[j * skin.influences + k]] += skin.weights[j * skin.influences + k];
  return out;
}

json& primitive_attributes(GltfFile& f) { return f.doc["meshes"][0]["primitives"][0]["attributes"]; }

kinema::Model load_written(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("gltf_loader_" + name) + "/rig.gltf";
  f.write_gltf(path);
  return kinema::load_gltf(path);
}

}  // namespace

TEST(GltfLoader, SampleRigsHaveTheirBoneVertexAndClipCounts) {
  for (const Asset& asset : kAssets) {
    REQUIRE_SHARED_ASSET(path, asset.file);
    const kinema::Model model = kinema::load_gltf(path);
    EXPECT_EQ(model.format, "gltf");
    EXPECT_EQ(static_cast<int>(model.skeleton.size()), asset.bones) << asset.file;
    EXPECT_EQ(model.V.rows(), asset.vertices) << asset.file;
    EXPECT_EQ(static_cast<int>(model.skin.vertex_count()), asset.vertices) << asset.file;
    EXPECT_EQ(model.N.rows(), asset.vertices) << asset.file;
    EXPECT_EQ(static_cast<int>(model.clips.size()), asset.clips) << asset.file;
    EXPECT_EQ(model.W.size(), 0) << asset.file;
  }
}

TEST(GltfLoader, SampleRigsKeepTheRawBindPositionsInFileOrder) {
  for (const Asset& asset : kAssets) {
    REQUIRE_SHARED_ASSET(path, asset.file);
    const kinema::Model model = kinema::load_gltf(path);
    const std::vector<double> raw = ReferenceGltf(path).skinned_positions();
    ASSERT_EQ(static_cast<std::size_t>(model.V.size()), raw.size()) << asset.file;
    for (Eigen::Index v = 0; v < model.V.rows(); ++v)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(model.V(v, c), raw[3 * v + c]) << asset.file << " vertex " << v;
  }
}

TEST(GltfLoader, RestFramesAreRigidAndSitAtTheBindPositions) {
  for (const Asset& asset : kAssets) {
    REQUIRE_SHARED_ASSET(path, asset.file);
    const kinema::Model model = kinema::load_gltf(path);
    const ReferenceGltf reference(path);
    for (std::size_t b = 0; b < model.skeleton.size(); ++b) {
      const Eigen::Affine3d& rest = model.skeleton[b].rest_T;
      EXPECT_LT((rest.linear().transpose() * rest.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(rest.linear().determinant(), 1.0, 1e-12);
      const Eigen::Vector3d bind = reference.inverse_bind(0, static_cast<int>(b)).inverse().topRightCorner<3, 1>();
      EXPECT_LT((rest.translation() - bind).norm(), 1e-9 * (1 + bind.norm())) << asset.file << " bone " << b;
      EXPECT_GT(model.skeleton[b].length, 0.0);
    }
  }
}

TEST(GltfLoader, BonesPointAtTheirFirstChildJoint) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedFigure/RiggedFigure.gltf");
  const kinema::Model model = kinema::load_gltf(path);
  const kinema::Skeleton& s = model.skeleton;
  for (std::size_t b = 0; b < s.size(); ++b) {
    const Eigen::Vector3d tip = s[b].rest_T * Eigen::Vector3d(s[b].length, 0, 0);
    bool child_at_tip = false, has_child = false;
    for (const kinema::Bone& child : s)
      if (child.parent == static_cast<int>(b)) {
        has_child = true;
        child_at_tip |= (child.rest_T.translation() - tip).norm() < 1e-9;
      }
    if (has_child) EXPECT_TRUE(child_at_tip) << s[b].name;
    else EXPECT_LT((s[b].rest_T.linear().col(0) - s[s[b].parent].rest_T.linear().col(0)).norm(), 1e-12) << s[b].name;
  }
}

TEST(GltfLoader, NamesBonesAfterTheirNodesAndFollowsTheJointTree) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedFigure/RiggedFigure.gltf");
  const kinema::Model model = kinema::load_gltf(path);
  const ReferenceGltf reference(path);
  const json& joints = reference.doc["skins"][0]["joints"];
  for (std::size_t b = 0; b < joints.size(); ++b) {
    const int node = joints[b];
    EXPECT_EQ(model.skeleton[b].name, reference.doc["nodes"][node].value("name", ""));
    int p = reference.parent(node);
    while (p >= 0 && std::find(joints.begin(), joints.end(), p) == joints.end()) p = reference.parent(p);
    const int expected = p < 0 ? -1 : static_cast<int>(std::find(joints.begin(), joints.end(), p) - joints.begin());
    EXPECT_EQ(model.skeleton[b].parent, expected) << model.skeleton[b].name;
  }
}

TEST(GltfLoader, ZeroAnglesLeaveEveryBoneAtTheBindPose) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const kinema::Model model = kinema::load_gltf(path);
  kinema::Transforms T;
  kinema::forward_kinematics(model.skeleton, T);
  for (const Eigen::Affine3d& t : T) EXPECT_LT((t.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST(GltfLoader, SampleRigsNeedNoRenormalisation) {
  // Every sample's weights sum to 1 within 1e-3 (checked with a script over the files).
  for (const Asset& asset : kAssets) {
    REQUIRE_SHARED_ASSET(path, asset.file);
    EXPECT_EQ(kinema::load_gltf(path).renormalised_vertices, 0) << asset.file;
  }
}

TEST(GltfLoader, FoxClipsHaveTheirNamesAndDurations) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const kinema::Model model = kinema::load_gltf(path);
  ASSERT_EQ(model.clips.size(), 3u);
  EXPECT_EQ(model.clips[0].name, "Survey");
  EXPECT_EQ(model.clips[1].name, "Walk");
  EXPECT_EQ(model.clips[2].name, "Run");
  EXPECT_NEAR(model.clips[0].duration(), 3.417, 1e-3);
  EXPECT_NEAR(model.clips[1].duration(), 0.708, 1e-3);
  EXPECT_NEAR(model.clips[2].duration(), 1.158, 1e-3);
}

TEST(GltfLoader, UnnamedClipsAreNumberedAndSpanTheirKeys) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedSimple/RiggedSimple.gltf");
  const kinema::Model model = kinema::load_gltf(path);
  ASSERT_EQ(model.clips.size(), 1u);
  EXPECT_EQ(model.clips[0].name, "animation0");
  EXPECT_NEAR(model.clips[0].start(), 0.0417, 1e-4);
  EXPECT_NEAR(model.clips[0].end(), 2.083, 1e-3);
}

TEST(GltfLoader, SecondInfluenceSetIsHonouredForEightInfluences) {
  ChainRig rig;
  rig.joints = 8;
  rig.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  rig.joint_sets = {{0, 1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0}, {4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0}};
  rig.weight_sets = {{1 / 36.f, 2 / 36.f, 3 / 36.f, 4 / 36.f, 1, 0, 0, 0, 1, 0, 0, 0},
                     {5 / 36.f, 6 / 36.f, 7 / 36.f, 8 / 36.f, 0, 0, 0, 0, 0, 0, 0, 0}};
  const kinema::Model model = load_written(chain_rig(rig), "eight");
  EXPECT_EQ(model.skin.influences, 8);
  const std::map<int, double> first = influences(model.skin, 0);
  ASSERT_EQ(first.size(), 8u);
  for (int b = 0; b < 8; ++b) EXPECT_NEAR(first.at(b), (b + 1) / 36.0, 1e-6);
  EXPECT_EQ(model.renormalised_vertices, 0);
}

TEST(GltfLoader, NormalizedByteWeightsAreReadAsFractionsOf255) {
  GltfFile f = two_joint_rig();
  const int weights = f.add_accessor(bytes_of(std::vector<std::uint8_t>{128, 127, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0}),
                                     kUnsignedByte, "VEC4", 3, true);
  const int joints = f.add_accessor(bytes_of(std::vector<std::uint8_t>{0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0}),
                                    kUnsignedByte, "VEC4", 3);
  f.doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = weights;
  f.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = joints;
  const kinema::Model model = load_written(f, "ubyte");
  const std::map<int, double> first = influences(model.skin, 0);
  EXPECT_NEAR(first.at(0), 128 / 255.0, 1e-6);
  EXPECT_NEAR(first.at(1), 127 / 255.0, 1e-6);
  EXPECT_NEAR(influences(model.skin, 2).at(1), 1.0, 1e-6);
  EXPECT_EQ(model.renormalised_vertices, 0);
}

TEST(GltfLoader, VertexWithAllWeightsZeroStaysAtItsBindPosition) {
  ChainRig rig;
  rig.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  rig.joint_sets = {{0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}};
  rig.weight_sets = {{0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  const kinema::Model model = load_written(chain_rig(rig), "zero");
  // The palette's trailing identity (bone index #bones) holds it at rest.
  const std::map<int, double> first = influences(model.skin, 0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first.begin()->first, 2);
  EXPECT_EQ(first.begin()->second, 1.0);
}

TEST(GltfLoader, WeightsNotSummingToOneAreRenormalisedAndCounted) {
  ChainRig rig;
  rig.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  rig.joint_sets = {{0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}};
  rig.weight_sets = {{0.5f, 0.25f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  const kinema::Model model = load_written(chain_rig(rig), "renormalise");
  EXPECT_EQ(model.renormalised_vertices, 1);
  const std::map<int, double> first = influences(model.skin, 0);
  EXPECT_NEAR(first.at(0), 2 / 3.0, 1e-6);
  EXPECT_NEAR(first.at(1), 1 / 3.0, 1e-6);
}

TEST(GltfLoader, TriangleStripsAlternateTheirWinding) {
  GltfFile f = two_joint_rig();
  f.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
  f.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] =
      f.add_accessor(std::string(16, '\0'), kUnsignedByte, "VEC4", 4);
  f.doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] =
      f.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
  f.doc["meshes"][0]["primitives"][0]["mode"] = 5;
  const kinema::Model model = load_written(f, "strip");
  ASSERT_EQ(model.F.rows(), 2);
  EXPECT_EQ(model.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(model.F.row(1), Eigen::RowVector3i(1, 3, 2));  // glTF: {v1, v3, v2}
}

TEST(GltfLoader, HonoursTheByteStrideOfInterleavedData) {
  GltfFile f = two_joint_rig();
  // Three positions, each followed by a padding float that must be skipped.
  const int view = f.add_view(bytes_of(std::vector<float>{0, 0, 0, 99, 2, 0, 0, 99, 0, 3, 0, 99}), 16);
  f.doc["accessors"].push_back({{"bufferView", view}, {"componentType", kFloat}, {"type", "VEC3"}, {"count", 3}});
  primitive_attributes(f)["POSITION"] = f.doc["accessors"].size() - 1;
  const kinema::Model model = load_written(f, "stride");
  EXPECT_EQ(model.V.row(1), Eigen::RowVector3d(2, 0, 0));
  EXPECT_EQ(model.V.row(2), Eigen::RowVector3d(0, 3, 0));
}

TEST(GltfLoader, AppliesSparseAccessorValuesOverTheirBase) {
  GltfFile f = two_joint_rig();
  json& position = f.doc["accessors"][primitive_attributes(f)["POSITION"].get<int>()];
  position["sparse"] = {{"count", 1},
                        {"indices", {{"bufferView", f.add_view(std::string(1, '\1'))}, {"componentType", kUnsignedByte}}},
                        {"values", {{"bufferView", f.add_view(bytes_of(std::vector<float>{5, 6, 7}))}}}};
  const kinema::Model model = load_written(f, "sparse");
  EXPECT_EQ(model.V.row(0), Eigen::RowVector3d(0, 0, 0));
  EXPECT_EQ(model.V.row(1), Eigen::RowVector3d(5, 6, 7));
  EXPECT_EQ(model.V.row(2), Eigen::RowVector3d(0, 1, 0));
}

TEST(GltfLoader, TakesNormalsFromTheFileWhenPresent) {
  GltfFile f = two_joint_rig();
  f.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = f.floats({0, 0, 2, 0, 0, 1, 1, 0, 0}, "VEC3", 3);
  const kinema::Model model = load_written(f, "normals");
  EXPECT_EQ(model.N.row(0), Eigen::RowVector3d(0, 0, 1));  // made unit
  EXPECT_EQ(model.N.row(2), Eigen::RowVector3d(1, 0, 0));
}

TEST(GltfLoader, ComputesNormalsWhenTheFileHasNone) {
  const kinema::Model model = load_written(two_joint_rig(), "no_normals");
  // The triangle (0,0,0), (1,0,0), (0,1,0) faces +z.
  for (int v = 0; v < 3; ++v) EXPECT_LT((model.N.row(v) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-12);
}

TEST(GltfLoader, ReadsAnExternalBufferBesideTheFile) {
  const GltfFile f = two_joint_rig();
  const std::string dir = kinema_test::scratch_dir("gltf_loader_external");
  std::ofstream(dir + "/rig.bin", std::ios::binary) << f.bin;
  f.write_gltf(dir + "/rig.gltf", "rig.bin");
  EXPECT_EQ(kinema::load_gltf(dir + "/rig.gltf").V.rows(), 3);
}

TEST(GltfLoader, ReadsABinaryGlb) {
  const std::string path = kinema_test::scratch_dir("gltf_loader_glb") + "/rig.glb";
  std::ofstream(path, std::ios::binary) << two_joint_rig().glb();
  const kinema::Model model = kinema::load_gltf(path);
  EXPECT_EQ(model.V.rows(), 3);
  EXPECT_EQ(model.skeleton.size(), 2u);
}

TEST(GltfLoader, LeafBonesAreTheDefaultIkEffectors) {
  EXPECT_EQ(load_written(two_joint_rig(), "effectors").ik_effectors, std::vector<int>{1});
}

TEST(GltfLoader, FileWithoutAnimationHasNoClips) {
  EXPECT_TRUE(load_written(two_joint_rig(), "no_clips").clips.empty());
}

TEST(GltfLoader, LoneRootJointTakesATenthOfTheMeshDiagonal) {
  ChainRig rig;
  rig.joints = 1;
  rig.positions = {0, 0, 0, 3, 0, 0, 0, 4, 0};  // bounding-box diagonal 5
  rig.joint_sets = {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  rig.weight_sets = {{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  const kinema::Model model = load_written(chain_rig(rig), "lone");
  ASSERT_EQ(model.skeleton.size(), 1u);
  EXPECT_NEAR(model.skeleton[0].length, 0.5, 1e-12);
  EXPECT_LT((model.skeleton[0].rest_T.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST(GltfLoader, ChildJointAtTheSamePlaceCountsAsNoChild) {
  // SimpleSkin's two joints share the bind position (0, 1, 0): the root is
  // then a lone root (bind +x, a tenth of the mesh diagonal), the leaf follows it.
  REQUIRE_SHARED_ASSET(path, "gltf/SimpleSkin/SimpleSkin.gltf");
  const kinema::Model model = kinema::load_gltf(path);
  const double tenth = 0.1 * (model.V.colwise().maxCoeff() - model.V.colwise().minCoeff()).norm();
  ASSERT_EQ(model.skeleton.size(), 2u);
  for (const kinema::Bone& bone : model.skeleton) {
    EXPECT_NEAR(bone.length, tenth, 1e-12);
    EXPECT_LT((bone.rest_T.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  }
}

TEST(GltfLoader, SkinsSharingJointNodesGetABoneEach) {
  GltfFile f = two_joint_rig();
  f.doc["skins"].push_back(f.doc["skins"][0]);
  f.doc["nodes"].push_back({{"mesh", 0}, {"skin", 1}});
  const kinema::Model model = load_written(f, "shared_joints");
  ASSERT_EQ(model.skeleton.size(), 4u);
  EXPECT_EQ(model.skeleton[2].name, "joint0");
  EXPECT_EQ(model.skeleton[3].parent, 2);
  EXPECT_EQ(model.V.rows(), 6);
  EXPECT_EQ(influences(model.skin, 3).begin()->first, 2);  // the second mesh node follows skin 1's bones
}
