// The palette layout skinning reads: three rows per bone, then the identity.
#include "kinema/runtime/bone_palette.h"

#include <gtest/gtest.h>

using namespace kinema;

TEST(BonePalette, HoldsOneEntryPerBonePlusTheIdentity) {
  std::vector<float> palette;
  bone_palette(Transforms(3, Eigen::Affine3d::Identity()), palette);
  EXPECT_EQ(palette.size(), 4u * 12u);
}

TEST(BonePalette, StoresTheTopThreeRowsRowMajor) {
  Eigen::Affine3d T;
  T.matrix() << 1, 2, 3, 4,  //
      5, 6, 7, 8,  //
      9, 10, 11, 12,  //
      0, 0, 0, 1;
  std::vector<float> palette;
  bone_palette({Eigen::Affine3d::Identity(), T}, palette);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(palette[12 + k], static_cast<float>(k + 1)) << "entry " << k;
}

TEST(BonePalette, EndsWithTheIdentity) {
  Eigen::Affine3d T(Eigen::Translation3d(1, 2, 3));
  std::vector<float> palette;
  bone_palette({T, T}, palette);
  const std::vector<float> identity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  EXPECT_EQ(std::vector<float>(palette.end() - 12, palette.end()), identity);
}

TEST(BonePalette, EmptySkeletonGivesJustTheIdentity) {
  std::vector<float> palette(100, 7.0f);
  bone_palette({}, palette);
  ASSERT_EQ(palette.size(), 12u);
  EXPECT_EQ(palette[0], 1.0f);
  EXPECT_EQ(palette[3], 0.0f);
}
