// Replacing pose angles in a copy, and reading them back stacked.
#include "kinema/runtime/copy_skeleton_at.h"

#include <gtest/gtest.h>

using namespace kinema;

namespace {

Skeleton two_bones() {
  Skeleton s(2);
  s[0].name = "root";
  s[0].length = 3;
  s[0].xzx = Eigen::Vector3d(1, 2, 3);
  s[1].name = "child";
  s[1].parent = 0;
  s[1].weight_index = 4;
  s[1].xzx_min = Eigen::Vector3d::Constant(-10);
  return s;
}

}  // namespace

TEST(CopySkeletonAt, SetsEachBonesAnglesFromItsSegment) {
  Eigen::VectorXd A(6);
  A << 10, 20, 30, 40, 50, 60;
  const Skeleton copy = copy_skeleton_at(two_bones(), A);
  EXPECT_EQ(copy[0].xzx, Eigen::Vector3d(10, 20, 30));
  EXPECT_EQ(copy[1].xzx, Eigen::Vector3d(40, 50, 60));
}

TEST(CopySkeletonAt, KeepsEverythingButTheAngles) {
  const Skeleton original = two_bones();
  const Skeleton copy = copy_skeleton_at(original, Eigen::VectorXd::Zero(6));
  EXPECT_EQ(copy[0].name, "root");
  EXPECT_EQ(copy[0].length, 3);
  EXPECT_EQ(copy[1].parent, 0);
  EXPECT_EQ(copy[1].weight_index, 4);
  EXPECT_EQ(copy[1].xzx_min, Eigen::Vector3d::Constant(-10));
}

TEST(CopySkeletonAt, LeavesTheOriginalUntouched) {
  const Skeleton original = two_bones();
  copy_skeleton_at(original, Eigen::VectorXd::Constant(6, 99));
  EXPECT_EQ(original[0].xzx, Eigen::Vector3d(1, 2, 3));
}

TEST(SkeletonAngles, StacksAnglesBoneByBone) {
  Eigen::VectorXd expected(6);
  expected << 1, 2, 3, 0, 0, 0;
  EXPECT_EQ(skeleton_angles(two_bones()), expected);
}

TEST(SkeletonAngles, IsTheInverseOfCopySkeletonAt) {
  Eigen::VectorXd A(6);
  A << -5, 0.25, 7, 8, -9, 1e3;
  EXPECT_EQ(skeleton_angles(copy_skeleton_at(two_bones(), A)), A);
}
