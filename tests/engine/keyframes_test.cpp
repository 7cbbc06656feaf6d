// Tracks sample with their own interpolation; names round-trip.
#include "kinema/runtime/keyframes.h"

#include <gtest/gtest.h>

using namespace kinema;

namespace {

// Keys 0 → 0 → 6 at t = 0, 1, 2 so the three interpolations differ at t = 1.5.
Track track_with(Interpolation interpolation) {
  Track track;
  track.bone = 0;
  track.interpolation = interpolation;
  track.keys = {{0.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d::Constant(6)}};
  return track;
}

}  // namespace

TEST(SampleTrack, StepHoldsThePreviousKey) {
  EXPECT_EQ(sample_track(track_with(Interpolation::Step), 1.5), Eigen::Vector3d::Zero());
}

TEST(SampleTrack, LinearGoesHalfway) {
  EXPECT_LT((sample_track(track_with(Interpolation::Linear), 1.5) - Eigen::Vector3d::Constant(3)).norm(), 1e-12);
}

TEST(SampleTrack, CatmullRomIsTheDefaultAndUsesTangents) {
  // [1, 2] at s = 1/2: m_1 = (6 − 0)/2 = 3, m_2 = (6 − 0)/1 = 6, h = 1:
  // p = 0 + 1/8·3 + 1/2·6 − 1/8·6 = 2.625.
  EXPECT_EQ(Track().interpolation, Interpolation::CatmullRom);
  EXPECT_LT((sample_track(track_with(Interpolation::CatmullRom), 1.5) - Eigen::Vector3d::Constant(2.625)).norm(),
            1e-12);
}

TEST(InterpolationName, UsesTheFileNames) {
  EXPECT_STREQ(interpolation_name(Interpolation::CatmullRom), "catmull-rom");
  EXPECT_STREQ(interpolation_name(Interpolation::Linear), "linear");
  EXPECT_STREQ(interpolation_name(Interpolation::Step), "step");
}

TEST(ParseInterpolation, ReadsEveryName) {
  for (const Interpolation expected : {Interpolation::CatmullRom, Interpolation::Linear, Interpolation::Step}) {
    Interpolation parsed = expected == Interpolation::Step ? Interpolation::Linear : Interpolation::Step;
    EXPECT_TRUE(parse_interpolation(interpolation_name(expected), parsed));
    EXPECT_EQ(parsed, expected);
  }
}

TEST(ParseInterpolation, RejectsUnknownNamesAndLeavesTheValue) {
  Interpolation value = Interpolation::Linear;
  EXPECT_FALSE(parse_interpolation("cubic", value));
  EXPECT_FALSE(parse_interpolation("Linear", value));
  EXPECT_EQ(value, Interpolation::Linear);
}

TEST(SortKeysByTime, SortsAndReportsNoDuplicate) {
  std::vector<kinema::Keyframe> keys = {{2.0, Eigen::Vector3d(2, 0, 0)}, {0.5, Eigen::Vector3d(1, 0, 0)}, {3.0, Eigen::Vector3d(3, 0, 0)}};
  EXPECT_EQ(kinema::sort_keys_by_time(keys), -1);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[0].first, 0.5);
  EXPECT_EQ(keys[1].first, 2.0);
  EXPECT_EQ(keys[2].first, 3.0);
  EXPECT_EQ(keys[0].second.x(), 1.0);
}

TEST(SortKeysByTime, ReportsTheSecondOfTwoKeysAtOneTime) {
  std::vector<kinema::Keyframe> keys = {{1.0, Eigen::Vector3d(1, 0, 0)}, {0.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d(2, 0, 0)}};
  EXPECT_EQ(kinema::sort_keys_by_time(keys), 2);
  EXPECT_EQ(keys[2].first, 1.0);
}
