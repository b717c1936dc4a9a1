#include "localization/odometry_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "test_numbers.hpp"

namespace totalsim::localization {
namespace {

using totalsim::test::kNaN;
using totalsim::test::kPi;

// X_OB(t) = ((t, 2t), 0.3 t): linear in t, so the interpolation is exact up to rounding.
Pose2 LinearPose(double t_s) { return Pose2{{t_s, 2.0 * t_s}, 0.3 * t_s}; }

TEST(OdometryBuffer, CapacityBelowTwoIsRejected) {
  EXPECT_THROW(OdometryBuffer(0), std::invalid_argument);
  EXPECT_THROW(OdometryBuffer(1), std::invalid_argument);
  EXPECT_NO_THROW(OdometryBuffer(2));
}

TEST(OdometryBuffer, EmptyBufferAnswersNothing) {
  const OdometryBuffer buffer(4);
  EXPECT_TRUE(buffer.empty());
  EXPECT_EQ(buffer.size(), 0u);
  EXPECT_EQ(buffer.capacity(), 4u);
  EXPECT_FALSE(buffer.At(0.0).has_value());
  EXPECT_TRUE(std::isnan(buffer.oldest_t_s()));
  EXPECT_TRUE(std::isnan(buffer.newest_t_s()));
}

TEST(OdometryBuffer, AtASampleTimeGivesThatSampleExactly) {
  OdometryBuffer buffer(8);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(buffer.Push(k * 0.5, LinearPose(k * 0.5)));
  for (int k = 0; k < 5; ++k) {
    const std::optional<Pose2> pose = buffer.At(k * 0.5);
    ASSERT_TRUE(pose.has_value()) << k;
    EXPECT_EQ(pose->p, LinearPose(k * 0.5).p) << k;
    EXPECT_DOUBLE_EQ(pose->theta, LinearPose(k * 0.5).theta) << k;
  }
}

TEST(OdometryBuffer, BetweenSamplesInterpolatesLinearly) {
  OdometryBuffer buffer(8);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(buffer.Push(k * 0.5, LinearPose(k * 0.5)));
  for (double t : {0.1, 0.25, 0.7, 1.3, 1.99}) {
    const std::optional<Pose2> pose = buffer.At(t);
    ASSERT_TRUE(pose.has_value()) << t;
    EXPECT_NEAR(pose->p.x(), t, 1e-15) << t;
    EXPECT_NEAR(pose->p.y(), 2.0 * t, 1e-15) << t;
    EXPECT_NEAR(pose->theta, 0.3 * t, 1e-15) << t;
  }
}

TEST(OdometryBuffer, HeadingTakesTheShortestArcThroughPi) {
  OdometryBuffer buffer(4);
  ASSERT_TRUE(buffer.Push(0.0, Pose2{{0.0, 0.0}, kPi - 0.2}));
  ASSERT_TRUE(buffer.Push(1.0, Pose2{{0.0, 0.0}, -kPi + 0.2}));
  // A quarter of the 0.4 rad arc through pi: pi - 0.1, never through 0.
  EXPECT_NEAR(buffer.At(0.25)->theta, kPi - 0.1, 1e-12);
  // Three quarters: past pi, wrapped into (-pi, pi].
  EXPECT_NEAR(buffer.At(0.75)->theta, -kPi + 0.1, 1e-12);
}

TEST(OdometryBuffer, OutsideTheWindowNoExtrapolation) {
  OdometryBuffer buffer(4);
  ASSERT_TRUE(buffer.Push(1.0, LinearPose(1.0)));
  ASSERT_TRUE(buffer.Push(2.0, LinearPose(2.0)));
  EXPECT_FALSE(buffer.At(0.999).has_value());
  EXPECT_FALSE(buffer.At(kNaN).has_value());
  EXPECT_EQ(buffer.At(10.0)->p, LinearPose(2.0).p);  // the newest sample
}

TEST(OdometryBuffer, CapacityDropsTheOldestSamples) {
  OdometryBuffer buffer(3);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(buffer.Push(k, LinearPose(k)));
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_EQ(buffer.capacity(), 3u);
  EXPECT_DOUBLE_EQ(buffer.oldest_t_s(), 7.0);
  EXPECT_DOUBLE_EQ(buffer.newest_t_s(), 9.0);
  EXPECT_FALSE(buffer.At(6.5).has_value());
  EXPECT_NEAR(buffer.At(7.5)->p.y(), 15.0, 1e-12);  // across the ring's wrap-around
  EXPECT_NEAR(buffer.At(8.25)->p.x(), 8.25, 1e-12);
}

TEST(OdometryBuffer, OutOfOrderAndNonFiniteSamplesAreIgnored) {
  OdometryBuffer buffer(4);
  ASSERT_TRUE(buffer.Push(1.0, LinearPose(1.0)));
  ASSERT_TRUE(buffer.Push(2.0, LinearPose(2.0)));
  EXPECT_FALSE(buffer.Push(1.5, LinearPose(1.5)));
  EXPECT_FALSE(buffer.Push(kNaN, LinearPose(3.0)));
  EXPECT_FALSE(buffer.Push(3.0, Pose2{{kNaN, 0.0}, 0.0}));
  EXPECT_FALSE(buffer.Push(3.0, Pose2{{0.0, 0.0}, std::numeric_limits<double>::infinity()}));
  EXPECT_EQ(buffer.size(), 2u);
  EXPECT_DOUBLE_EQ(buffer.newest_t_s(), 2.0);
  // The interpolation is untouched by the refused samples.
  EXPECT_NEAR(buffer.At(1.5)->p.x(), 1.5, 1e-15);
}

TEST(OdometryBuffer, SameTimeAsTheNewestReplacesIt) {
  OdometryBuffer buffer(4);
  ASSERT_TRUE(buffer.Push(1.0, LinearPose(1.0)));
  ASSERT_TRUE(buffer.Push(2.0, LinearPose(2.0)));
  ASSERT_TRUE(buffer.Push(2.0, Pose2{{5.0, 5.0}, 0.0}));
  EXPECT_EQ(buffer.size(), 2u);
  EXPECT_DOUBLE_EQ(buffer.At(2.0)->p.x(), 5.0);
  EXPECT_NEAR(buffer.At(1.5)->p.x(), 3.0, 1e-15);
}

}  // namespace
}  // namespace totalsim::localization
