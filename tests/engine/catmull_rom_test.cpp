// Non-uniform Catmull-Rom (SPEC §2) and the linear / step alternatives, on
// keys whose values at chosen times are worked out by hand.
#include "kinema/runtime/catmull_rom_interpolation.h"

#include <gtest/gtest.h>

using namespace kinema;

namespace {

// Unevenly spaced keys: x goes 0, 1, 5 at t = 0, 1, 3; y and z are other multiples.
std::vector<Keyframe> uneven_keys() {
  return {{0.0, Eigen::Vector3d(0, 0, 7)}, {1.0, Eigen::Vector3d(1, -2, 7)}, {3.0, Eigen::Vector3d(5, -10, 7)}};
}

std::vector<Keyframe> five_keys() {
  return {{0.0, Eigen::Vector3d(0, 10, -3)},
          {0.5, Eigen::Vector3d(4, 2, 8)},
          {2.0, Eigen::Vector3d(-1, 6, 1)},
          {2.2, Eigen::Vector3d(3, 3, 3)},
          {4.0, Eigen::Vector3d(0, -5, 2)}};
}

}  // namespace

TEST(CatmullRom, PassesThroughEveryKey) {
  for (const Keyframe& key : five_keys())
    EXPECT_LT((catmull_rom_interpolation(five_keys(), key.first) - key.second).norm(), 1e-12)
        << "t = " << key.first;
}

TEST(CatmullRom, MatchesHandComputedValueInUnevenInteriorSegment) {
  // Segment [1, 3] at t = 2: h = 2, s = 1/2, so h00 = h01 = 1/2, h10 = 1/8, h11 = −1/8.
  // x: m_1 = (5 − 0)/(3 − 0) = 5/3, m_2 (one-sided) = (5 − 1)/(3 − 1) = 2.
  // p = 1/2·1 + 1/8·2·5/3 + 1/2·5 − 1/8·2·2 = 35/12; y is −2x, z is constant.
  const Eigen::Vector3d p = catmull_rom_interpolation(uneven_keys(), 2.0);
  EXPECT_NEAR(p.x(), 35.0 / 12.0, 1e-12);
  EXPECT_NEAR(p.y(), -70.0 / 12.0, 1e-12);
  EXPECT_NEAR(p.z(), 7.0, 1e-12);
}

TEST(CatmullRom, UsesOneSidedTangentAtTheFirstKey) {
  // Segment [0, 1] at t = 1/2: h = 1, m_0 = (1 − 0)/1 = 1, m_1 = 5/3.
  // p = 0 + 1/8·1 + 1/2·1 − 1/8·5/3 = 5/12.
  EXPECT_NEAR(catmull_rom_interpolation(uneven_keys(), 0.5).x(), 5.0 / 12.0, 1e-12);
}

TEST(CatmullRom, IsC1AtInteriorKeys) {
  const std::vector<Keyframe> keys = five_keys();
  const double e = 1e-6;
  for (size_t k = 1; k + 1 < keys.size(); ++k) {
    const double t = keys[k].first;
    const Eigen::Vector3d p = catmull_rom_interpolation(keys, t);
    const Eigen::Vector3d left = (p - catmull_rom_interpolation(keys, t - e)) / e;
    const Eigen::Vector3d right = (catmull_rom_interpolation(keys, t + e) - p) / e;
    const Eigen::Vector3d m = (keys[k + 1].second - keys[k - 1].second) / (keys[k + 1].first - keys[k - 1].first);
    EXPECT_LT((left - right).norm(), 1e-3 * (1 + m.norm())) << "key " << k;
    EXPECT_LT((right - m).norm(), 1e-3 * (1 + m.norm())) << "key " << k;
  }
}

TEST(CatmullRom, ClampsBeforeTheFirstKey) {
  EXPECT_EQ(catmull_rom_interpolation(five_keys(), -10.0), five_keys().front().second);
}

TEST(CatmullRom, ClampsAfterTheLastKey) {
  EXPECT_EQ(catmull_rom_interpolation(five_keys(), 4.5), five_keys().back().second);
}

TEST(CatmullRom, OneKeyIsConstant) {
  const std::vector<Keyframe> one = {{2.0, Eigen::Vector3d(1, 2, 3)}};
  for (double t : {-1.0, 2.0, 2.5, 100.0}) EXPECT_EQ(catmull_rom_interpolation(one, t), Eigen::Vector3d(1, 2, 3));
}

TEST(CatmullRom, TwoKeysWithEqualTangentsAreLinear) {
  // Both one-sided tangents equal the chord's slope, so the Hermite cubic is the line.
  const std::vector<Keyframe> two = {{1.0, Eigen::Vector3d(0, 0, 0)}, {3.0, Eigen::Vector3d(4, -2, 6)}};
  EXPECT_LT((catmull_rom_interpolation(two, 1.5) - Eigen::Vector3d(1, -0.5, 1.5)).norm(), 1e-12);
}

TEST(LinearInterpolation, IsTheChordBetweenNeighbouringKeys) {
  // t = 2 lies halfway through [1, 3]: x = (1 + 5)/2.
  EXPECT_LT((linear_interpolation(uneven_keys(), 2.0) - Eigen::Vector3d(3, -6, 7)).norm(), 1e-12);
  EXPECT_LT((linear_interpolation(uneven_keys(), 0.25) - Eigen::Vector3d(0.25, -0.5, 7)).norm(), 1e-12);
}

TEST(LinearInterpolation, ClampsOutsideTheKeys) {
  EXPECT_EQ(linear_interpolation(uneven_keys(), -1.0), uneven_keys().front().second);
  EXPECT_EQ(linear_interpolation(uneven_keys(), 9.0), uneven_keys().back().second);
}

TEST(StepInterpolation, HoldsTheEarlierKey) {
  EXPECT_EQ(step_interpolation(uneven_keys(), 0.999), uneven_keys()[0].second);
  EXPECT_EQ(step_interpolation(uneven_keys(), 2.999), uneven_keys()[1].second);
}

TEST(StepInterpolation, ChangesExactlyAtAKey) {
  EXPECT_EQ(step_interpolation(uneven_keys(), 1.0), uneven_keys()[1].second);
  EXPECT_EQ(step_interpolation(uneven_keys(), 3.0), uneven_keys()[2].second);
}

TEST(StepInterpolation, ClampsBeforeTheFirstKey) {
  EXPECT_EQ(step_interpolation(uneven_keys(), -1.0), uneven_keys()[0].second);
}
