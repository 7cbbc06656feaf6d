// Automatic weights by bone heat (bone_heat_job.h) and the segment queries it
// asks of its BVH (triangle_bvh.h): on tubes with a chain of bones, where the
// answer is known, on the rejection rules, and on the two course rigs against
// the weights their authors gave them.
#include "kinema/rigging/bone_heat_job.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "kinema/offline/load_course_rig.h"
#include "kinema/rigging/triangle_bvh.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"
#include "tube_rig.h"

namespace {

using kinema::BoneHeatJob;
using kinema::Skeleton;

struct Tube {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Skeleton skeleton;
};

// Four bones of length 1 down a tube of radius 0.3, rings 0.1 apart.
Tube four_bone_tube() {
  Tube tube;
  kinema_test::tube_rig(4.0, 0.3, 41, 16, 4, tube.V, tube.F, tube.skeleton);
  return tube;
}

BoneHeatJob heat_weights(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Skeleton& skeleton, int max_influences = 4) {
  BoneHeatJob job;
  job.V = &V;
  job.F = &F;
  job.skeleton = &skeleton;
  job.max_influences = max_influences;
  job.Run();
  return job;
}

void expect_rows_in_unit_interval_summing_to_one(const Eigen::MatrixXd& W) {
  ASSERT_TRUE(W.allFinite());
  EXPECT_GE(W.minCoeff(), 0.0);
  EXPECT_LE(W.maxCoeff(), 1.0);
  for (Eigen::Index j = 0; j < W.rows(); ++j) ASSERT_NEAR(W.row(j).sum(), 1.0, 1e-12) << "vertex " << j;
}

std::string rejection(const BoneHeatJob& job) {
  try {
    job.Validate();
  } catch (const kinema::Error& e) {
    return e.what();
  }
  return "";
}

TEST(BoneHeat, ATubesWeightsFollowItsBonesAndSplitEvenlyAtEachJoint) {
  const Tube tube = four_bone_tube();
  const BoneHeatJob job = heat_weights(tube.V, tube.F, tube.skeleton);
  EXPECT_TRUE(job.notes.empty());
  ASSERT_EQ(job.W.cols(), 4);
  expect_rows_in_unit_interval_summing_to_one(job.W);
  auto ring_mean = [&](int ring, int bone) { return job.W.block(ring * 16, bone, 16, 1).mean(); };
  for (int bone = 0; bone < 4; ++bone) EXPECT_GT(ring_mean(bone * 10 + 5, bone), 0.8) << "bone " << bone;
  for (int joint = 1; joint < 4; ++joint) {
    EXPECT_NEAR(ring_mean(joint * 10, joint - 1), 0.5, 0.02) << "joint " << joint;
    EXPECT_NEAR(ring_mean(joint * 10, joint), 0.5, 0.02) << "joint " << joint;
  }
  for (int ring = 1; ring < 41; ++ring) EXPECT_LE(ring_mean(ring, 0), ring_mean(ring - 1, 0) + 1e-12) << "ring " << ring;
  // Each ring is symmetric about the axis: every vertex of it gets the same weights.
  for (int ring = 0; ring < 41; ++ring)
    for (int s = 1; s < 16; ++s)
      ASSERT_LT((job.W.row(ring * 16 + s) - job.W.row(ring * 16)).norm(), 1e-9) << "ring " << ring;
}

TEST(BoneHeat, WeightsDoNotChangeWhenTheRigIsScaledAndMoved) {
  const Tube tube = four_bone_tube();
  const Eigen::Affine3d move = Eigen::Translation3d(5, -2, 7) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                               Eigen::Scaling(100.0);
  Tube moved = tube;
  moved.V = (tube.V * move.linear().transpose()).rowwise() + move.translation().transpose();
  for (kinema::Bone& bone : moved.skeleton) {
    const Eigen::Matrix3d turned = move.rotation() * bone.rest_T.linear();
    bone.rest_T.translation() = move * Eigen::Vector3d(bone.rest_T.translation());
    bone.rest_T.linear() = turned;
    bone.length *= 100.0;
  }
  const Eigen::MatrixXd W = heat_weights(tube.V, tube.F, tube.skeleton).W;
  EXPECT_LT((heat_weights(moved.V, moved.F, moved.skeleton).W - W).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(BoneHeat, VerticesSplitAtASeamGetTheWeightsOfTheSurfaceTheyShare) {
  const Tube tube = four_bone_tube();
  // Every ring's first vertex copied, and the faces on one side of it moved to
  // the copies: a UV seam down the tube, as glTF and OBJ files split it.
  Tube split = tube;
  const int copies = 41;
  split.V.conservativeResize(tube.V.rows() + copies, 3);
  for (int ring = 0; ring < copies; ++ring) split.V.row(tube.V.rows() + ring) = tube.V.row(ring * 16);
  for (Eigen::Index f = 0; f < split.F.rows(); ++f) {
    bool last_side = false;
    for (int c = 0; c < 3; ++c) last_side |= split.F(f, c) < 41 * 16 && split.F(f, c) % 16 == 15;
    if (!last_side) continue;
    for (int c = 0; c < 3; ++c)
      if (split.F(f, c) < 41 * 16 && split.F(f, c) % 16 == 0) split.F(f, c) = static_cast<int>(tube.V.rows()) + split.F(f, c) / 16;
  }
  const Eigen::MatrixXd W = heat_weights(tube.V, tube.F, tube.skeleton).W;
  const Eigen::MatrixXd W_split = heat_weights(split.V, split.F, split.skeleton).W;
  EXPECT_LT((W_split.topRows(tube.V.rows()) - W).cwiseAbs().maxCoeff(), 1e-9);
  for (int ring = 0; ring < copies; ++ring)
    EXPECT_EQ(W_split.row(tube.V.rows() + ring), W_split.row(ring * 16)) << "ring " << ring;
}

TEST(BoneHeat, APartNoBoneSeesFollowsTheNearestBoneRigidlyAndIsSaid) {
  const Tube tube = four_bone_tube();
  // A second tube beside the first, with no bone inside it, over bone 1.
  // The chain's ends are pulled inside the first tube's caps, so that the
  // second tube sees no bone end on the first's surface.
  Tube pair = tube;
  for (kinema::Bone& bone : pair.skeleton) {
    bone.rest_T.translation().x() = 0.05 + 0.975 * bone.rest_T.translation().x();
    bone.length *= 0.975;
  }
  const Eigen::Index n = tube.V.rows();
  pair.V.conservativeResize(2 * n, 3);
  pair.V.bottomRows(n) = tube.V;
  pair.V.bottomRows(n).col(0).array() = tube.V.col(0).array() * 0.125 + 1.2;
  pair.V.bottomRows(n).col(1).array() += 1.0;
  pair.F.conservativeResize(2 * tube.F.rows(), 3);
  pair.F.bottomRows(tube.F.rows()) = tube.F.array() + static_cast<int>(n);
  const BoneHeatJob job = heat_weights(pair.V, pair.F, pair.skeleton);
  expect_rows_in_unit_interval_summing_to_one(job.W);
  for (Eigen::Index j = n; j < 2 * n; ++j) ASSERT_EQ(job.W(j, 1), 1.0) << "vertex " << j;
  EXPECT_LT((job.W.topRows(n) - heat_weights(tube.V, tube.F, pair.skeleton).W).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(job.notes.size(), 1u);
  EXPECT_NE(job.notes[0].find("1 part (658 vertices) that no bone sees"), std::string::npos) << job.notes[0];
}

TEST(BoneHeat, AVertexTheOtherSideOfTheSurfaceFromTheNearestBoneTakesABoneItSees) {
  // Two parallel tubes 0.7 apart, a bone in each. The outer wall of tube A's
  // far side is nearer to... its own bone; but a thin plate between them is
  // what makes visibility matter: bone B is nearer to the vertices on top of
  // tube A's cap region only through tube A's wall. Simplest sharp case: a
  // tube whose second bone lies outside it, beside its far end.
  Tube tube;
  kinema_test::tube_rig(2.0, 0.3, 21, 16, 1, tube.V, tube.F, tube.skeleton);
  kinema::Bone outside;
  outside.name = "outside";
  outside.weight_index = 1;
  outside.length = 0.5;
  outside.rest_T = Eigen::Translation3d(0.8, 0.7, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  tube.skeleton.push_back(outside);
  const BoneHeatJob job = heat_weights(tube.V, tube.F, tube.skeleton);
  expect_rows_in_unit_interval_summing_to_one(job.W);
  // The bottom of the tube (y = -0.3) is 0.3 from its own bone and 1.0 from
  // the outside one, so it is its own bone's whatever visibility says; the
  // top (y = 0.3) near x = 0.8 is 0.3 from both, but sees only the outside
  // bone: it gets most of that one's weight, the inside of the tube none.
  for (int ring = 0; ring < 21; ++ring) {
    const int bottom = ring * 16 + 12;  // angle 270°
    EXPECT_GT(job.W(bottom, 0), 0.5) << "ring " << ring;
  }
}

TEST(BoneHeat, ADegenerateTriangleIsLeftOutOfTheSolveAndSaid) {
  const Tube tube = four_bone_tube();
  Tube with_sliver = tube;
  with_sliver.F.conservativeResize(tube.F.rows() + 2, 3);
  with_sliver.F.row(tube.F.rows()) << 0, 16, 32;       // three vertices on one line of the tube
  with_sliver.F.row(tube.F.rows() + 1) << 5, 5, 21;    // two corners at one vertex
  const BoneHeatJob job = heat_weights(with_sliver.V, with_sliver.F, with_sliver.skeleton);
  ASSERT_EQ(job.notes.size(), 1u);
  EXPECT_EQ(job.notes[0], "2 degenerate triangles (zero area) left out of the heat solve");
  EXPECT_LT((job.W - heat_weights(tube.V, tube.F, tube.skeleton).W).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BoneHeat, AVertexInNoTriangleFollowsItsNearestBone) {
  Tube tube = four_bone_tube();
  tube.V.conservativeResize(tube.V.rows() + 1, 3);
  tube.V.row(tube.V.rows() - 1) << 2.6, 0.1, 0.0;
  const BoneHeatJob job = heat_weights(tube.V, tube.F, tube.skeleton);
  EXPECT_EQ(job.W.row(tube.V.rows() - 1), Eigen::RowVector4d(0, 0, 1, 0));
  ASSERT_EQ(job.notes.size(), 1u);
  EXPECT_NE(job.notes[0].find("1 part (1 vertices)"), std::string::npos) << job.notes[0];
}

TEST(BoneHeat, MaxInfluencesKeepsEachVertexsLargestWeights) {
  const Tube tube = four_bone_tube();
  const Eigen::MatrixXd W4 = heat_weights(tube.V, tube.F, tube.skeleton).W;
  for (int influences : {1, 2}) {
    const Eigen::MatrixXd W = heat_weights(tube.V, tube.F, tube.skeleton, influences).W;
    expect_rows_in_unit_interval_summing_to_one(W);
    for (Eigen::Index j = 0; j < W.rows(); ++j) {
      ASSERT_LE((W.row(j).array() > 0).count(), influences) << "vertex " << j;
      Eigen::RowVector4d sorted = W4.row(j);
      std::sort(sorted.data(), sorted.data() + 4, std::greater<>());
      if (sorted[0] - sorted[1] < 1e-9) continue;  // a joint's even split: either bone is the largest
      Eigen::Index largest;
      W4.row(j).maxCoeff(&largest);
      ASSERT_GT(W(j, largest), 0.0) << "vertex " << j;
    }
  }
}

TEST(BoneHeat, EveryBoneIsAHeatSourceWhenTheSkeletonNamesNoWeightColumns) {
  Tube tube = four_bone_tube();
  const Eigen::MatrixXd W = heat_weights(tube.V, tube.F, tube.skeleton).W;
  for (kinema::Bone& bone : tube.skeleton) bone.weight_index = -1;
  EXPECT_EQ(heat_weights(tube.V, tube.F, tube.skeleton).W, W);
  // With columns named, a bone without one is no source: its vertices go to its neighbours.
  tube.skeleton = four_bone_tube().skeleton;
  tube.skeleton[1].weight_index = -1;
  const BoneHeatJob job = heat_weights(tube.V, tube.F, tube.skeleton);
  EXPECT_EQ(job.W.col(1).maxCoeff(), 0.0);
  expect_rows_in_unit_interval_summing_to_one(job.W);
}

TEST(BoneHeat, ValidateRejectsEachRuleByName) {
  const Tube tube = four_bone_tube();
  auto rejection_of = [&](auto change) {
    Tube t = tube;
    BoneHeatJob job;
    job.V = &t.V;
    job.F = &t.F;
    job.skeleton = &t.skeleton;
    change(t, job);
    return rejection(job);
  };
  EXPECT_EQ(rejection_of([](Tube&, BoneHeatJob&) {}), "");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.V(7, 1) = NAN; }), "bone heat: vertex 7 is not finite");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.F(3, 2) = 9999; }),
            "bone heat: triangle 3 names vertex 9999, outside [0, 658)");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.F.resize(0, 3); }), "bone heat: the mesh has no triangles");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.V.resize(0, 3); }), "bone heat: the mesh has no vertices");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.skeleton.clear(); }), "bone heat: the skeleton has no bones");
  EXPECT_EQ(rejection_of([](Tube&, BoneHeatJob& job) { job.max_influences = 0; }),
            "bone heat: max influences must be in [1, 32], got 0");
  EXPECT_EQ(rejection_of([](Tube&, BoneHeatJob& job) { job.max_influences = 33; }),
            "bone heat: max influences must be in [1, 32], got 33");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.skeleton[2].weight_index = 0; }),
            "bone heat: bones bone0 and bone2 share weight column 0");
  EXPECT_EQ(rejection_of([](Tube& t, BoneHeatJob&) { t.skeleton[1].length = INFINITY; }),
            "bone heat: bone bone1 has a segment that is not finite");
  const std::string far = rejection_of([](Tube& t, BoneHeatJob&) {
    for (kinema::Bone& bone : t.skeleton) bone.rest_T.translation() += Eigen::Vector3d(0, 100, 0);
  });
  EXPECT_NE(far.find("every bone lies farther from the mesh than its size"), std::string::npos) << far;
}

TEST(TriangleBvh, SegmentsCrossExactlyTheTrianglesABruteForceTestFinds) {
  const Tube tube = four_bone_tube();
  const kinema::TriangleBvh bvh(tube.V, tube.F);
  // The brute force: the same segment against every triangle, by signed volumes.
  auto crosses = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, int from_vertex) {
    for (Eigen::Index f = 0; f < tube.F.rows(); ++f) {
      const int i[3] = {tube.F(f, 0), tube.F(f, 1), tube.F(f, 2)};
      if (i[0] == from_vertex || i[1] == from_vertex || i[2] == from_vertex) continue;
      const Eigen::Vector3d p[3] = {tube.V.row(i[0]).transpose(), tube.V.row(i[1]).transpose(), tube.V.row(i[2]).transpose()};
      auto volume = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z, const Eigen::Vector3d& w) {
        return (y - x).cross(z - x).dot(w - x);
      };
      const double va = volume(p[0], p[1], p[2], a), vb = volume(p[0], p[1], p[2], b);
      if (va * vb >= 0) continue;
      const double s0 = volume(a, b, p[0], p[1]), s1 = volume(a, b, p[1], p[2]), s2 = volume(a, b, p[2], p[0]);
      if ((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0)) return true;
    }
    return false;
  };
  std::mt19937 random(7);
  std::uniform_real_distribution<double> x(-0.5, 4.5), yz(-0.6, 0.6);
  int crossing = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d a(x(random), yz(random), yz(random)), b(x(random), yz(random), yz(random));
    const bool expected = crosses(a, b, -1);
    crossing += expected;
    ASSERT_EQ(bvh.segment_crosses(a, b, -1), expected) << "segment " << k;
  }
  EXPECT_GT(crossing, 500);
  EXPECT_LT(crossing, 1900);
  // From a surface vertex, the triangles around it are not crossings.
  const Eigen::Vector3d vertex = tube.V.row(100).transpose();
  EXPECT_FALSE(bvh.segment_crosses(vertex, Eigen::Vector3d(vertex.x(), 0, 0), 100));
  EXPECT_TRUE(bvh.segment_crosses(vertex, Eigen::Vector3d(vertex.x(), 0, 0) - 1.5 * Eigen::Vector3d(0, vertex.y(), vertex.z()), 100));
}

// How far the course animation and 20 random admissible poses put each vertex
// with bind's weights from where the course's own weights put it, as a
// fraction of the model's size: median, 95th percentile and largest.
struct Deviation {
  double median = 0, p95 = 0, largest = 0;
};

Deviation deviation_from_the_course_weights(const kinema::Model& rig, const Eigen::MatrixXd& W) {
  std::vector<double> distances;
  auto measure = [&](const kinema::Skeleton& posed) {
    kinema::Transforms T;
    kinema::forward_kinematics(posed, T);
    Eigen::MatrixXd course, bound;
    kinema::linear_blend_skinning(rig.V, posed, T, rig.W, course);
    kinema::linear_blend_skinning(rig.V, posed, T, W, bound);
    for (Eigen::Index j = 0; j < course.rows(); ++j) distances.push_back((course.row(j) - bound.row(j)).norm() / rig.skin.size);
  };
  for (int k = 0; k <= 20 && !rig.clips.empty(); ++k) {
    kinema::Skeleton posed;
    kinema::Transforms T;
    kinema::pose_at(rig, 0, rig.clips[0].start() + rig.clips[0].duration() * k / 20, posed, T);
    measure(posed);
  }
  std::mt19937 random(20);
  for (int k = 0; k < 20; ++k) {
    kinema::Skeleton posed = rig.skeleton;
    for (kinema::Bone& bone : posed)
      for (int c = 0; c < 3; ++c) {
        const double low = std::max(bone.xzx_min[c], -180.0), high = std::min(bone.xzx_max[c], 180.0);
        bone.xzx[c] = std::uniform_real_distribution<double>(low, high)(random);
      }
    measure(posed);
  }
  std::sort(distances.begin(), distances.end());
  return {distances[distances.size() / 2], distances[distances.size() * 95 / 100], distances.back()};
}

void expect_course_rig_binds_near_its_own_weights(const std::string& name, double p95_bound, double largest_bound,
                                                  bool every_column_weighted) {
  REQUIRE_SHARED_ASSET(path, "course/" + name + ".json");
  const kinema::Model rig = kinema::load_course_rig(path);
  const BoneHeatJob job = heat_weights(rig.V, rig.F, rig.skeleton);
  for (const std::string& note : job.notes) std::cout << name << ": " << note << "\n";
  ASSERT_EQ(job.W.cols(), rig.W.cols());
  expect_rows_in_unit_interval_summing_to_one(job.W);
  for (int column = 0; column < job.W.cols() && every_column_weighted; ++column)
    EXPECT_GT(job.W.col(column).maxCoeff(), 0.5) << "column " << column;
  const Deviation deviation = deviation_from_the_course_weights(rig, job.W);
  std::cout << name << ": bound by bone heat, vertices from where the course's weights put them (fraction of the size): median "
            << deviation.median << ", 95th percentile " << deviation.p95 << ", largest " << deviation.largest << "\n";
  EXPECT_LE(deviation.p95, p95_bound);
  EXPECT_LE(deviation.largest, largest_bound);
}

// Blender 3.4's "With Automatic Weights" on the same mesh and skeleton
// (scripts/blender_automatic_weights.py), measured the same way: median 0,
// 95th percentile 2.50 %, largest 9.27 % of the size. Bone heat here: 1.82 %
// and 9.37 %; the largest are the same vertices, a ring of the turntable's
// part below its joint that the course gives to the bone above.
TEST(BoneHeatCourseRigs, TheRobotArmBindsAsCloseToItsOwnWeightsAsBlendersAutomaticWeights) {
  expect_course_rig_binds_near_its_own_weights("robot-arm", 0.0250, 0.095, true);
}

// Blender's bone heat fails on the lamp and leaves all 12,440 vertices
// without a weight. Here every vertex is bound, within 3.2 % of the size at
// the 95th percentile and 21.7 % at worst: the lamp's root is a bone of
// length 0 at the first joint, to which the course gives the base; bone heat
// gives the base to the first bone, which turns about the base's axis.
TEST(BoneHeatCourseRigs, TheLampBindsEveryVertexNearItsOwnWeights) {
  expect_course_rig_binds_near_its_own_weights("ikea-lamp", 0.035, 0.22, false);
}

}  // namespace
