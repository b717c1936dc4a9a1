// Tests of render/plot_geometry.cpp against closed forms: breaks of a path, clipping of a ray
// and of a ring to a box, the circle through three points.
#include "render/detail/plot_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace totalsim::render::detail {
namespace {

TEST(SplitAtTest, CutsAtEachBreakAndIgnoresBadOnes) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 6; ++i) p.push_back({i, 0});
  auto pieces = SplitAt(p, {4, 2, 2, 0, 99});
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_EQ(pieces[0].size(), 2u);  // 0, 1
  EXPECT_EQ(pieces[1].size(), 2u);  // 2, 3
  EXPECT_EQ(pieces[2].size(), 2u);  // 4, 5
  EXPECT_DOUBLE_EQ(pieces[1][0].x(), 2.0);
  EXPECT_DOUBLE_EQ(pieces[2][0].x(), 4.0);
  EXPECT_EQ(SplitAt(p, {}).size(), 1u);
}

TEST(ClipToBoxTest, StopsAtTheBoxEdge) {
  double t0 = 0.0;
  double t1 = 10.0;
  // From (-1, 0.5) along +x in the box |x| <= 2, |y| <= 2: leaves at x = 2, t = 3.
  ASSERT_TRUE(ClipToBox({-1.0, 0.5}, {1.0, 0.0}, {2.0, 2.0}, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.0);
  EXPECT_DOUBLE_EQ(t1, 3.0);
  // Diagonal from the centre: leaves through the corner at t = 2 sqrt(2).
  t0 = 0.0;
  t1 = 10.0;
  const double s = std::sqrt(0.5);
  ASSERT_TRUE(ClipToBox({0.0, 0.0}, {s, s}, {2.0, 2.0}, &t0, &t1));
  EXPECT_NEAR(t1, 2.0 * std::sqrt(2.0), 1e-12);
  // Shorter than the way to the wall: unchanged.
  t0 = 0.1;
  t1 = 0.5;
  ASSERT_TRUE(ClipToBox({0.0, 0.0}, {1.0, 0.0}, {2.0, 2.0}, &t0, &t1));
  EXPECT_DOUBLE_EQ(t1, 0.5);
  // Wholly outside.
  t0 = 0.0;
  t1 = 1.0;
  EXPECT_FALSE(ClipToBox({3.0, 3.0}, {1.0, 0.0}, {2.0, 2.0}, &t0, &t1));
}

TEST(InsideRunsTest, KeepsOnlyTheArcsInsideTheBox) {
  // A circle of radius 2.5 about the origin and the box |x|, |y| <= 2: four arcs remain, each
  // ending on the box edge, every point inside.
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < 720; ++i) {
    const double a = 2.0 * M_PI * i / 720;
    ring.push_back(2.5 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const auto runs = InsideRuns(ring, {2.0, 2.0});
  ASSERT_EQ(runs.size(), 4u);
  for (const auto& run : runs) {
    for (const Eigen::Vector2d& q : run) {
      EXPECT_LE(std::abs(q.x()), 2.0 + 1e-12);
      EXPECT_LE(std::abs(q.y()), 2.0 + 1e-12);
    }
    EXPECT_NEAR(std::max(std::abs(run.front().x()), std::abs(run.front().y())), 2.0, 1e-9);
    EXPECT_NEAR(std::max(std::abs(run.back().x()), std::abs(run.back().y())), 2.0, 1e-9);
  }
  // Wholly inside: itself.
  std::vector<Eigen::Vector2d> small;
  for (const Eigen::Vector2d& q : ring) small.push_back(q * 0.4);
  const auto one = InsideRuns(small, {2.0, 2.0});
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), small.size());
  // Wholly outside: nothing.
  std::vector<Eigen::Vector2d> big;
  for (const Eigen::Vector2d& q : ring) big.push_back(q * 2.0);
  EXPECT_TRUE(InsideRuns(big, {2.0, 2.0}).empty());
}

TEST(CircumcircleTest, ThroughThreePoints) {
  Eigen::Vector2d c;
  double r = 0.0;
  ASSERT_TRUE(Circumcircle({1, 0}, {0, 1}, {-1, 0}, &c, &r));
  EXPECT_NEAR(c.norm(), 0.0, 1e-12);
  EXPECT_NEAR(r, 1.0, 1e-12);
  EXPECT_FALSE(Circumcircle({0, 0}, {1, 1}, {2, 2}, &c, &r));
}

TEST(FormatTest, NumbersAndLabels) {
  EXPECT_EQ(FormatNumber(-0.001, 2), "0.00");
  EXPECT_EQ(FormatNumber(-1.5, 1), "\u22121.5");
  EXPECT_EQ(BeaconLabel(7), "B7");
  EXPECT_DOUBLE_EQ(NiceLength(0.74), 0.5);
  EXPECT_DOUBLE_EQ(NiceLength(3.0), 2.0);
}

}  // namespace
}  // namespace totalsim::render::detail
