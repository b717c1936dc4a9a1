#include "robot/wheel_encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/geometry.hpp"

namespace totalsim::robot {
namespace {

constexpr int kTicks = 2048;

TEST(WheelEncoderTest, QuantizesWithFloorExactly) {
  WheelEncoder encoder(kTicks, 0.0, 1);
  const double tick_rad = kTwoPi / kTicks;
  for (int k = -3000; k <= 3000; k += 37) {
    // Mid-tick angles leave half a tick of margin against rounding in angle / (2 pi) * N.
    EXPECT_EQ(encoder.Read((k + 0.5) * tick_rad), k);
    EXPECT_EQ(encoder.Read((k + 0.999) * tick_rad), k);
    EXPECT_EQ(WheelEncoder::Quantize((k + 0.001) * tick_rad, kTicks), k);
  }
  EXPECT_EQ(encoder.Read(0.0), 0);
  EXPECT_EQ(encoder.Read(-1e-9), -1);  // floor, not truncation towards zero
  EXPECT_EQ(encoder.Read(kTwoPi), kTicks);
  EXPECT_EQ(encoder.Read(-kTwoPi), -kTicks);
  EXPECT_EQ(encoder.Read(100.0 * kTwoPi + 0.5 * tick_rad), 100 * kTicks);
  EXPECT_DOUBLE_EQ(encoder.TicksToAngle(kTicks), kTwoPi);
}

TEST(WheelEncoderTest, NoiseIsSeededPerReadingAndDoesNotAccumulate) {
  constexpr double kNoiseStd = 2.0;
  WheelEncoder a(kTicks, kNoiseStd, 42);
  WheelEncoder b(kTicks, kNoiseStd, 42);
  WheelEncoder c(kTicks, kNoiseStd, 43);
  const double angle = 10.3;  // fixed wheel
  const double ideal = angle / kTwoPi * kTicks;
  constexpr int kReadings = 20000;
  double sum = 0.0;
  double sum_sq = 0.0;
  bool differs = false;
  std::int64_t last = 0;
  for (int i = 0; i < kReadings; ++i) {
    const std::int64_t ra = a.Read(angle);
    EXPECT_EQ(ra, b.Read(angle));
    differs |= ra != c.Read(angle);
    const double e = static_cast<double>(ra) - ideal;
    sum += e;
    sum_sq += e * e;
    last = ra;
  }
  EXPECT_TRUE(differs);
  const double mean = sum / kReadings;
  const double var = sum_sq / kReadings - mean * mean;
  // floor(x + e) - x has mean -1/2 and variance std^2 + 1/12; 20k samples: mean within 0.05.
  EXPECT_NEAR(mean, -0.5, 0.05);
  EXPECT_NEAR(var, kNoiseStd * kNoiseStd + 1.0 / 12.0, 0.2);
  // Still centred on the true angle after 20k readings: no random walk in the counter.
  EXPECT_LT(std::abs(static_cast<double>(last) - ideal), 6.0 * kNoiseStd + 1.0);
}

TEST(WheelEncoderTest, RejectsBadInput) {
  EXPECT_THROW(WheelEncoder(0, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(WheelEncoder(10, -1.0, 1), std::invalid_argument);
  WheelEncoder encoder(10, 0.0, 1);
  EXPECT_THROW(encoder.Read(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace totalsim::robot
