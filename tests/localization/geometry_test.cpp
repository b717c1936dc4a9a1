#include "core/geometry.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "test_numbers.hpp"
#include "test_tolerances.hpp"

namespace totalsim {
namespace {

using totalsim::test::kInf;
using totalsim::test::kNaN;

bool BitEqual(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

TEST(GeometryTest, WrapToPiKeepsPiAndMapsMinusPiToPi) {
  EXPECT_EQ(WrapToPi(kPi), kPi);
  EXPECT_EQ(WrapToPi(-kPi), kPi);
  EXPECT_EQ(WrapToPi(3.0 * kPi), kPi);
  EXPECT_EQ(WrapToPi(-3.0 * kPi), kPi);
  EXPECT_EQ(WrapToPi(kTwoPi), 0.0);
  EXPECT_EQ(WrapToPi(-kTwoPi), 0.0);
  // Just inside the interval stays put.
  const double below_pi = std::nextafter(kPi, 0.0);
  EXPECT_EQ(WrapToPi(below_pi), below_pi);
  EXPECT_EQ(WrapToPi(-below_pi), -below_pi);
}

TEST(GeometryTest, WrapToPiLeavesTinyValuesBitExact) {
  for (const double v : {0.0, -0.0, 1e-300, -1e-300, std::numeric_limits<double>::denorm_min(),
                         -std::numeric_limits<double>::denorm_min(), 1e-16, -1e-8, 1.0, -3.0}) {
    EXPECT_TRUE(BitEqual(WrapToPi(v), v)) << v;
  }
}

TEST(GeometryTest, WrapToPiResultIsInRangeAndDiffersByAMultipleOfTwoPi) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int n = 0; n < 100000; ++n) {
    const double a = n < 10 ? (n - 5) * 1e5 : u(rng);
    const double w = WrapToPi(a);
    ASSERT_GT(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
    // Reference in long double: a - round(a / 2pi) 2pi, with pi to 64 bits.
    const long double two_pi = 6.283185307179586476925286766559L;
    const long double ref = a - std::roundl(a / two_pi) * two_pi;
    // The difference to the true residue is the multiples of 2*pi times the rounding of kTwoPi
    // (2.4e-16 each): up to 1.6e5 * 2.4e-16 = 4e-11 rad in this range.
    ASSERT_NEAR(std::remainder(static_cast<double>(w - ref), kTwoPi), 0.0, 1e-10) << a;
  }
}

TEST(GeometryTest, WrapToPiPassesNonFiniteThrough) {
  EXPECT_TRUE(std::isnan(WrapToPi(kNaN)));
  EXPECT_EQ(WrapToPi(kInf), kInf);
  EXPECT_EQ(WrapToPi(-kInf), -kInf);
}

TEST(GeometryTest, DegreesAndRadiansRoundTrip) {
  static_assert(DegToRad(180.0) == kPi);
  static_assert(RadToDeg(kPi) == 180.0);
  EXPECT_DOUBLE_EQ(DegToRad(90.0), kPi / 2.0);
  EXPECT_DOUBLE_EQ(RadToDeg(-kPi / 4.0), -45.0);
  EXPECT_EQ(DegToRad(0.0), 0.0);
  for (double deg = -720.0; deg <= 720.0; deg += 0.37) {
    const double tol =
        test::kAngleRoundTripUlps * std::numeric_limits<double>::epsilon() * std::abs(deg);
    EXPECT_NEAR(RadToDeg(DegToRad(deg)), deg, tol) << deg;
    const double rad = deg / 100.0;
    EXPECT_NEAR(DegToRad(RadToDeg(rad)), rad,
                test::kAngleRoundTripUlps * std::numeric_limits<double>::epsilon() * std::abs(rad))
        << rad;
  }
}

}  // namespace
}  // namespace totalsim
