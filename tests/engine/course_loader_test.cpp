// The course rig loader (SPEC §6) on the two real course rigs and on tiny
// hand-written rigs, one per rejection rule.
#include "kinema/offline/load_course_rig.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"

namespace {

using kinema::load_course_rig;

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A triangle in the xy plane and a two-column weight matrix for it.
const char* kTriangle =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n";
const char* kWeights = "2 3\n1 0.5 0\n0 0.5 1\n";
const char* kIdentity = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
const char* kShifted = "[[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";

std::string two_bones() {
  return std::string(R"([{"parent_id":-1,"weight_id":0,"length":1,"rest_T":)") + kIdentity +
         R"(},{"parent_id":0,"weight_id":1,"length":1,"rest_T":)" + kShifted + "}]";
}

struct Rig {
  std::string bones = two_bones();
  std::string extra;  // more top-level fields, each followed by a comma
  std::string model = "m.ply";
  std::string weights = "w.dmat";
  std::string ply = kTriangle;
  std::string dmat = kWeights;
};

// Writes the rig into a fresh scratch folder and returns its json's path.
std::string write_rig(const std::string& name, const Rig& rig) {
  const std::string dir = kinema_test::scratch_dir("course_loader_" + name);
  write(dir + "/m.ply", rig.ply);
  write(dir + "/w.dmat", rig.dmat);
  const std::string path = dir + "/rig.json";
  write(path, "{" + rig.extra + R"("model":{"file":")" + rig.model + R"("},"weights":{"file":")" + rig.weights +
                  R"("},"bones":)" + rig.bones + "}");
  return path;
}

std::string error_of(const std::string& path) {
  try {
    load_course_rig(path);
  } catch (const kinema::Error& e) {
    return e.what();
  }
  return "";
}

std::string bones_with_second(const std::string& second) {
  return std::string(R"([{"parent_id":-1,"weight_id":0,"length":1,"rest_T":)") + kIdentity + "}," + second + "]";
}

// ---- the real course rigs ----

TEST(CourseLoader, LoadsTheRobotArmWithTheReadmeCounts) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const kinema::Model model = load_course_rig(path);
  EXPECT_EQ(model.format, "course");
  EXPECT_EQ(model.skeleton.size(), 7u);
  EXPECT_EQ(model.V.rows(), 4646);
  EXPECT_EQ(model.F.rows(), 9268);
  EXPECT_EQ(model.N.rows(), 4646);
  EXPECT_EQ(model.W.rows(), 4646);
  EXPECT_EQ(model.W.cols(), 6);
  EXPECT_EQ(model.skin.vertex_count(), 4646u);
  EXPECT_EQ(model.renormalised_vertices, 0);
  ASSERT_EQ(model.clips.size(), 1u);
  EXPECT_EQ(model.clips[0].name, "fk_animation");
  EXPECT_EQ(model.clips[0].tracks.size(), 5u);
  EXPECT_EQ(model.clips[0].duration(), 6.0);
  EXPECT_EQ(model.ik_effectors, std::vector<int>{6});  // no ik_constraints: the last bone
  EXPECT_EQ(model.skeleton[3].name, "bone3");
}

TEST(CourseLoader, KeepsFreeLimitsAsGiven) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const kinema::Model model = load_course_rig(path);
  EXPECT_EQ(model.skeleton[6].xzx_min, Eigen::Vector3d(0, 0, -1e10));
  EXPECT_EQ(model.skeleton[6].xzx_max, Eigen::Vector3d(0, 0, 1e10));
  EXPECT_EQ(model.skeleton[2].xzx_min, Eigen::Vector3d(-180, 0, 0));
  EXPECT_EQ(model.skeleton[2].parent, 1);
  EXPECT_DOUBLE_EQ(model.skeleton[3].length, 0.161533);
}

TEST(CourseLoader, LoadsTheIkeaLampWithTheReadmeCounts) {
  REQUIRE_SHARED_ASSET(path, "course/ikea-lamp.json");
  const kinema::Model model = load_course_rig(path);
  EXPECT_EQ(model.skeleton.size(), 5u);
  EXPECT_EQ(model.V.rows(), 12440);
  EXPECT_EQ(model.F.rows(), 23476);
  EXPECT_EQ(model.W.cols(), 5);
  EXPECT_EQ(model.skeleton[0].weight_index, 4);
  EXPECT_TRUE(model.clips.empty());  // its fk_animation is an empty list
  EXPECT_EQ(model.ik_effectors, std::vector<int>{4});
  EXPECT_EQ(model.renormalised_vertices, 0);
}

void expect_rest_pose_reproduces_the_mesh(const kinema::Model& model) {
  kinema::Transforms T;
  kinema::forward_kinematics(model.skeleton, T);
  Eigen::MatrixXd U;
  kinema::linear_blend_skinning(model.V, model.skeleton, T, model.W, U);
  EXPECT_LT((U - model.V).cwiseAbs().maxCoeff(), 1e-6 * model.V.cwiseAbs().maxCoeff());
}

TEST(CourseLoader, RobotArmRestPoseSkinsToItsMesh) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  expect_rest_pose_reproduces_the_mesh(load_course_rig(path));
}

TEST(CourseLoader, IkeaLampRestPoseSkinsToItsMesh) {
  REQUIRE_SHARED_ASSET(path, "course/ikea-lamp.json");
  expect_rest_pose_reproduces_the_mesh(load_course_rig(path));
}

TEST(CourseLoader, RobotArmAnimationPassesThroughTheFileKeys) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const kinema::Model model = load_course_rig(path);
  kinema::Skeleton posed;
  kinema::Transforms T;
  auto angles_at = [&](double t, int bone) {
    kinema::pose_at(model, 0, t, posed, T);
    return posed[bone].xzx;
  };
  // Read by hand from robot-arm.json.
  EXPECT_LT((angles_at(1, 2) - Eigen::Vector3d(-90, 0, 0)).norm(), 1e-9);
  EXPECT_LT((angles_at(1, 3) - Eigen::Vector3d(0, 60, 0)).norm(), 1e-9);
  EXPECT_LT((angles_at(3, 4) - Eigen::Vector3d(0, -20, 0)).norm(), 1e-9);
  EXPECT_LT((angles_at(1.5, 5) - Eigen::Vector3d(0, 20, 0)).norm(), 1e-9);
  EXPECT_LT((angles_at(0.5, 6) - Eigen::Vector3d(0, 0, -360)).norm(), 1e-9);
  EXPECT_LT(angles_at(7, 2).norm(), 1e-12);  // clamped to the last key
}

TEST(CourseLoader, RobotArmAnimationOvershootsBetweenEqualKeysAsCatmullRom) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const kinema::Model model = load_course_rig(path);
  // Bone 2 keys: 0 at t=0, -90 at t=1 and t=5, 0 at t=6. Tangents at t=1 and
  // t=5: (-90-0)/5 = -18 and (0+90)/5 = 18. At t=3 (s=1/2, h=4):
  // -90/2 + (1/8)·4·(-18) - 90/2 + (-1/8)·4·18 = -108.
  kinema::Skeleton posed;
  kinema::Transforms T;
  kinema::pose_at(model, 0, 3.0, posed, T);
  EXPECT_NEAR(posed[2].xzx[0], -108.0, 1e-9);
}

// ---- tiny rigs: what is read ----

TEST(CourseLoader, LoadsATinyRig) {
  const kinema::Model model = load_course_rig(write_rig("tiny", Rig{}));
  ASSERT_EQ(model.skeleton.size(), 2u);
  EXPECT_EQ(model.skeleton[1].rest_T.translation(), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(model.W(1, 0), 0.5);
  EXPECT_EQ(model.W(2, 1), 1.0);
  EXPECT_TRUE(model.clips.empty());
  EXPECT_EQ(model.ik_effectors, std::vector<int>{1});
  EXPECT_TRUE(std::isinf(model.skeleton[0].xzx_max[1]));
}

TEST(CourseLoader, ReadsNamesInitialAnglesAndLimits) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"name":"arm","parent_id":0,"weight_id":1,"length":1,"xzx":[1,2,3],)") +
                                R"("xzx_min":[-10,-20,-30],"xzx_max":[10,20,30],"rest_T":)" + kShifted + "}");
  const kinema::Model model = load_course_rig(write_rig("names", rig));
  EXPECT_EQ(model.skeleton[0].name, "bone0");
  EXPECT_EQ(model.skeleton[1].name, "arm");
  EXPECT_EQ(model.skeleton[1].xzx, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(model.skeleton[1].xzx_min, Eigen::Vector3d(-10, -20, -30));
}

TEST(CourseLoader, SortsKeysAndHonoursTheInterpolationExtension) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":1,"interpolation":"linear","keys":[)"
              R"({"t":2,"xzx":[0,20,0]},{"t":0,"xzx":[0,0,0]},{"t":1,"xzx":[0,40,0]}]}],)";
  const kinema::Model model = load_course_rig(write_rig("sorted", rig));
  ASSERT_EQ(model.clips.size(), 1u);
  const kinema::Track& track = model.clips[0].tracks.at(0);
  EXPECT_EQ(track.interpolation, kinema::Interpolation::Linear);
  ASSERT_EQ(track.keys.size(), 3u);
  EXPECT_EQ(track.keys[0].first, 0.0);
  EXPECT_EQ(track.keys[2].first, 2.0);
  EXPECT_EQ(kinema::sample_track(track, 1.5), Eigen::Vector3d(0, 30, 0));  // halfway from 40 to 20
}

TEST(CourseLoader, ReadsIkConstraintsAsAList) {
  Rig rig;
  rig.extra = R"("ik_constraints":[1,0],)";
  EXPECT_EQ(load_course_rig(write_rig("ik_list", rig)).ik_effectors, (std::vector<int>{1, 0}));
}

TEST(CourseLoader, HasNoClipWhenEveryTrackIsEmpty) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":1,"keys":[]}],)";
  EXPECT_TRUE(load_course_rig(write_rig("empty_track", rig)).clips.empty());
}

// ---- tiny rigs: one per rejection rule ----

TEST(CourseLoader, RejectsATruncatedPlyHeader) {
  Rig rig;
  rig.ply = "ply\nformat ascii 1.0\nelement vertex 3\nproper";
  EXPECT_NE(error_of(write_rig("ply_header", rig)).find("m.ply: header line 4: the header ends without an end_header"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAPlyLyingAboutItsVertexCount) {
  Rig rig;
  rig.ply.replace(rig.ply.find("vertex 3"), 8, "vertex 900");
  EXPECT_NE(error_of(write_rig("ply_count", rig)).find("m.ply: header line 3: element vertex claims 900 rows"),
            std::string::npos);
}

TEST(CourseLoader, RejectsWeightsWithADifferentVertexCount) {
  Rig rig;
  rig.dmat = "2 4\n1 0.5 0 0\n0 0.5 1 1\n";
  EXPECT_NE(error_of(write_rig("dmat_rows", rig)).find("w.dmat: header: 4 rows of weights for the 3 vertices"),
            std::string::npos);
}

TEST(CourseLoader, RejectsWeightsWithTooFewColumnsForTheBones) {
  Rig rig;
  rig.dmat = "1 3\n1 1 1\n";
  EXPECT_NE(error_of(write_rig("dmat_cols", rig))
                .find("rig.json: bones[1].weight_id: weight column 1 but "),
            std::string::npos);
  EXPECT_NE(error_of(write_rig("dmat_cols", rig)).find("w.dmat has only 1 columns"), std::string::npos);
}

TEST(CourseLoader, RejectsAWeightIndexBelowMinusOne) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"parent_id":0,"weight_id":-2,"length":1,"rest_T":)") + kShifted + "}");
  EXPECT_NE(error_of(write_rig("weight_id", rig)).find("bones[1].weight_id: must be -1 (no weights) or a column"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAParentCycle) {
  Rig rig;
  rig.bones = std::string(R"([{"parent_id":1,"weight_id":0,"length":1,"rest_T":)") + kIdentity +
              R"(},{"parent_id":0,"weight_id":1,"length":1,"rest_T":)" + kShifted + "}]";
  EXPECT_NE(error_of(write_rig("cycle", rig)).find("rig.json: bone 0: parent cycle"), std::string::npos);
}

TEST(CourseLoader, RejectsAnOutOfRangeParent) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"parent_id":2,"weight_id":1,"length":1,"rest_T":)") + kShifted + "}");
  EXPECT_NE(error_of(write_rig("parent_range", rig)).find("rig.json: bone 1: parent 2 out of range [-1, 2)"),
            std::string::npos);
}

TEST(CourseLoader, RejectsNaNInRestT) {
  // JSON has no NaN; files written by tools that emit one fail to parse, with the line.
  Rig rig;
  rig.bones = bones_with_second(
      R"({"parent_id":0,"weight_id":1,"length":1,"rest_T":[[1,0,0,NaN],[0,1,0,0],[0,0,1,0],[0,0,0,1]]})");
  EXPECT_NE(error_of(write_rig("nan", rig)).find("parse error at line 1"), std::string::npos);
}

TEST(CourseLoader, RejectsAnOverflowingNumberInRestT) {
  Rig rig;
  rig.bones = bones_with_second(
      "{\"parent_id\":0,\"weight_id\":1,\"length\":1,\n\"rest_T\":[[1,0,0,1e999],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}");
  EXPECT_NE(error_of(write_rig("overflow", rig)).find("rig.json: line 2: not valid JSON: number overflow"), std::string::npos);
}

TEST(CourseLoader, RejectsANonRigidRestT) {
  Rig rig;
  rig.bones = bones_with_second(
      R"({"parent_id":0,"weight_id":1,"length":1,"rest_T":[[2,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]})");
  EXPECT_NE(error_of(write_rig("scale", rig)).find("bones[1].rest_T: is not rigid"), std::string::npos);
}

TEST(CourseLoader, RejectsAReflectionInRestT) {
  Rig rig;
  rig.bones = bones_with_second(
      R"({"parent_id":0,"weight_id":1,"length":1,"rest_T":[[-1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]})");
  EXPECT_NE(error_of(write_rig("mirror", rig)).find("bones[1].rest_T: is not rigid"), std::string::npos);
}

TEST(CourseLoader, RejectsARestTWithAProjectiveLastRow) {
  Rig rig;
  rig.bones = bones_with_second(
      R"({"parent_id":0,"weight_id":1,"length":1,"rest_T":[[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,1,1]]})");
  EXPECT_NE(error_of(write_rig("projective", rig)).find("bones[1].rest_T: the last row must be 0 0 0 1"),
            std::string::npos);
}

TEST(CourseLoader, RejectsDuplicateKeyTimes) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":1,"keys":[{"t":0.5,"xzx":[0,0,0]},{"t":0,"xzx":[0,0,0]},)"
              R"({"t":0.5,"xzx":[0,9,0]}]}],)";
  EXPECT_NE(error_of(write_rig("duplicate_keys", rig)).find("fk_animation[0]: bone 1 has two keys at t = 0.5"),
            std::string::npos);
}

TEST(CourseLoader, RejectsTwoTracksForOneBone) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":1,"keys":[]},{"bone_id":1,"keys":[{"t":0,"xzx":[0,0,0]}]}],)";
  EXPECT_NE(error_of(write_rig("two_tracks", rig)).find("fk_animation[1]: a second track for bone 1"),
            std::string::npos);
}

TEST(CourseLoader, RejectsATrackForAMissingBone) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":2,"keys":[]}],)";
  EXPECT_NE(error_of(write_rig("track_bone", rig)).find("fk_animation[0].bone_id: bone 2 out of range [0, 2)"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAnUnknownInterpolation) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":1,"interpolation":"cubic","keys":[]}],)";
  EXPECT_NE(error_of(write_rig("interpolation", rig)).find("unknown interpolation \"cubic\""), std::string::npos);
}

TEST(CourseLoader, RejectsAKeyWithTwoAngles) {
  Rig rig;
  rig.extra = R"("fk_animation":[{"bone_id":1,"keys":[{"t":0,"xzx":[0,0]}]}],)";
  EXPECT_NE(error_of(write_rig("key_size", rig)).find("fk_animation[0].keys[0].xzx: must have 3 numbers, not 2"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAnOutOfRangeIkConstraint) {
  Rig rig;
  rig.extra = R"("ik_constraints":5,)";
  EXPECT_NE(error_of(write_rig("ik_range", rig)).find("ik_constraints: bone 5 out of range [0, 2)"),
            std::string::npos);
}

TEST(CourseLoader, RejectsLimitsWithMinAboveMax) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"parent_id":0,"weight_id":1,"length":1,"xzx_min":[0,50,0],)") +
                                R"("xzx_max":[0,40,0],"rest_T":)" + kShifted + "}");
  EXPECT_NE(error_of(write_rig("limits", rig)).find("bones[1]: xzx_min[1] = 50.000000 is above xzx_max[1]"),
            std::string::npos);
}

TEST(CourseLoader, RejectsInitialAnglesOutsideTheLimits) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"parent_id":0,"weight_id":1,"length":1,"xzx":[0,45,0],)") +
                                R"("xzx_min":[0,-40,0],"xzx_max":[0,40,0],"rest_T":)" + kShifted + "}");
  EXPECT_NE(error_of(write_rig("initial_angles", rig)).find("bones[1].xzx: angles lie outside [xzx_min, xzx_max]"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAnIkConstraintListedTwice) {
  Rig rig;
  rig.extra = R"("ik_constraints":[1,1],)";
  EXPECT_NE(error_of(write_rig("ik_twice", rig)).find("ik_constraints[1]: bone 1 is listed twice"),
            std::string::npos);
}

TEST(CourseLoader, RejectsARigWithoutBones) {
  Rig rig;
  rig.bones = "[]";
  EXPECT_NE(error_of(write_rig("no_bones", rig)).find("rig.json: bones: a rig needs at least one bone"),
            std::string::npos);
}

TEST(CourseLoader, RejectsABoneWithoutRestT) {
  Rig rig;
  rig.bones = bones_with_second(R"({"parent_id":0,"weight_id":1,"length":1})");
  EXPECT_NE(error_of(write_rig("no_rest", rig)).find("rig.json: bones[1]: missing field \"rest_T\""),
            std::string::npos);
}

TEST(CourseLoader, RejectsAFieldOfTheWrongType) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"parent_id":"0","weight_id":1,"length":1,"rest_T":)") + kShifted + "}");
  EXPECT_NE(error_of(write_rig("type", rig)).find("bones[1].parent_id: must be an integer, not string"),
            std::string::npos);
}

TEST(CourseLoader, RejectsANegativeLength) {
  Rig rig;
  rig.bones = bones_with_second(std::string(R"({"parent_id":0,"weight_id":1,"length":-1,"rest_T":)") + kShifted + "}");
  EXPECT_NE(error_of(write_rig("length", rig)).find("bones[1].length: must not be negative"), std::string::npos);
}

TEST(CourseLoader, RejectsBadJsonWithItsPosition) {
  const std::string dir = kinema_test::scratch_dir("course_loader_bad_json");
  write(dir + "/rig.json", "{\"bones\": [\n  {\"parent_id\": -1,,}\n]}");
  EXPECT_NE(error_of(dir + "/rig.json").find("rig.json: byte 32: not valid JSON: parse error at line 2, column 20"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAModelFileOutsideTheFolder) {
  Rig rig;
  rig.model = "../x.ply";
  EXPECT_NE(error_of(write_rig("outside", rig)).find("model.file: refers to \"../x.ply\", which lies outside"),
            std::string::npos);
}

TEST(CourseLoader, RejectsAnAbsoluteModelFile) {
  Rig rig;
  rig.model = "/etc/hostname";
  EXPECT_NE(error_of(write_rig("absolute", rig)).find("model.file: refers to an absolute path"), std::string::npos);
}

TEST(CourseLoader, RejectsAMissingWeightsFile) {
  Rig rig;
  rig.weights = "absent.dmat";
  EXPECT_NE(error_of(write_rig("missing", rig)).find("absent.dmat: cannot open"), std::string::npos);
}

TEST(CourseLoader, RejectsAMissingJsonFile) {
  const std::string path = kinema_test::scratch_dir("course_loader_no_json") + "/rig.json";
  EXPECT_NE(error_of(path).find("rig.json: cannot open"), std::string::npos);
}

}  // namespace
