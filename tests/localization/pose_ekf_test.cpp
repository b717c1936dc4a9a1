#include "localization/pose_ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "core/validation.hpp"
#include "test_numbers.hpp"

namespace totalsim::localization {
namespace {

// Exact algebra in double: a few ulp of poses of a few metres.
constexpr double kAlgebraTol = 1e-12;
// Central differences with step 1e-6 on trigonometric functions of O(1) arguments: the
// truncation error is O(1e-12) and the rounding error about 1e-16 / 1e-6 = 1e-10.
constexpr double kFiniteDifferenceTol = 1e-8;

Eigen::Vector3d Vec(const Pose2& X) { return {X.p.x(), X.p.y(), X.theta}; }
Pose2 FromVec(const Eigen::Vector3d& v) { return {v.head<2>(), v.z()}; }

TEST(PoseAlgebraTest, ComposeInverseAndRelativeAreConsistent) {
  const Pose2 X_WA{{1.0, -2.0}, 3.0};
  const Pose2 X_AB{{0.3, 0.4}, 0.5};
  const Pose2 X_WB = Compose(X_WA, X_AB);
  const Pose2 X_AB_back = RelativePose(X_WA, X_WB);
  EXPECT_NEAR((X_AB_back.p - X_AB.p).norm(), 0.0, kAlgebraTol);
  EXPECT_NEAR(WrapToPi(X_AB_back.theta - X_AB.theta), 0.0, kAlgebraTol);
  const Pose2 identity = Compose(X_WB, Inverse(X_WB));
  EXPECT_NEAR(identity.p.norm(), 0.0, kAlgebraTol);
  EXPECT_NEAR(identity.theta, 0.0, kAlgebraTol);
  // The heading of a composition is wrapped to (-pi, pi].
  EXPECT_LE(std::abs(X_WB.theta), kPi);
}

TEST(PoseAlgebraTest, ComposeJacobiansMatchFiniteDifferences) {
  const Pose2 X_WA{{0.5, 1.5}, 2.0};
  const Pose2 X_AB{{0.2, -0.1}, 0.3};
  const double h = 1e-6;
  const Eigen::Matrix3d F = ComposeJacobianFirst(X_WA, X_AB);
  const Eigen::Matrix3d G = ComposeJacobianSecond(X_WA);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[i] = h;
    const Eigen::Vector3d dF = PoseDifference(Compose(FromVec(Vec(X_WA) + e), X_AB),
                                              Compose(FromVec(Vec(X_WA) - e), X_AB)) /
                               (2 * h);
    const Eigen::Vector3d dG = PoseDifference(Compose(X_WA, FromVec(Vec(X_AB) + e)),
                                              Compose(X_WA, FromVec(Vec(X_AB) - e))) /
                               (2 * h);
    EXPECT_LT((dF - F.col(i)).norm(), kFiniteDifferenceTol) << "column " << i;
    EXPECT_LT((dG - G.col(i)).norm(), kFiniteDifferenceTol) << "column " << i;
  }
}

TEST(PoseEkfTest, StraightLinePredictionAddsTheModelledVariance) {
  OdometryNoise noise;
  PoseEkf ekf;
  ASSERT_TRUE(ekf.Reset(Pose2{}, Eigen::Matrix3d::Zero()));
  const Pose2 step{{0.01, 0.0}, 0.0};
  const int n = 100;
  for (int i = 0; i < n; ++i) ASSERT_TRUE(ekf.Predict(step, noise));
  EXPECT_NEAR(ekf.pose().p.x(), n * 0.01, kAlgebraTol);
  // Along the motion the lever arm does not act: var_x is the sum of the increments' variances.
  EXPECT_NEAR(ekf.covariance()(0, 0), n * noise.position_var_per_m * 0.01, kAlgebraTol);
  EXPECT_NEAR(ekf.covariance()(2, 2), n * noise.heading_var_per_m * 0.01, kAlgebraTol);
  // Across it the heading uncertainty adds to var_y.
  EXPECT_GT(ekf.covariance()(1, 1), ekf.covariance()(0, 0));
}

TEST(PoseEkfTest, CorrectionWithEqualCovariancesGoesHalfWayAcrossPi) {
  PoseEkf ekf;
  const Eigen::Matrix3d P = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();
  ASSERT_TRUE(ekf.Reset(Pose2{{0.0, 0.0}, kPi - 0.01}, P));
  ASSERT_TRUE(ekf.Correct(Pose2{{0.2, -0.2}, -kPi + 0.03}, P));
  EXPECT_NEAR(ekf.pose().p.x(), 0.1, kAlgebraTol);
  EXPECT_NEAR(ekf.pose().p.y(), -0.1, kAlgebraTol);
  // The residual is +0.04 across pi, not -2 pi + 0.04.
  EXPECT_NEAR(WrapToPi(ekf.pose().theta - (kPi + 0.01)), 0.0, kAlgebraTol);
  EXPECT_NEAR((ekf.covariance() - 0.5 * P).norm(), 0.0, kAlgebraTol);
}

TEST(PoseEkfTest, JosephUpdateIsSymmetricAndShrinksTheCovariance) {
  PoseEkf ekf;
  Eigen::Matrix3d P;
  P << 0.04, 0.01, 0.002, 0.01, 0.03, -0.001, 0.002, -0.001, 0.01;
  Eigen::Matrix3d R;
  R << 0.01, -0.003, 0.0, -0.003, 0.02, 0.001, 0.0, 0.001, 0.005;
  ASSERT_TRUE(ekf.Reset(Pose2{{1.0, 1.0}, 0.2}, P));
  ASSERT_TRUE(ekf.Correct(Pose2{{1.1, 0.9}, 0.25}, R));
  const Eigen::Matrix3d& P_post = ekf.covariance();
  EXPECT_EQ(P_post, P_post.transpose());
  // Information form: P_post = (P^-1 + R^-1)^-1.
  const Eigen::Matrix3d expected = (P.inverse() + R.inverse()).inverse();
  EXPECT_LT((P_post - expected).norm(), kAlgebraTol);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> shrink(P - P_post);
  EXPECT_GE(shrink.eigenvalues().minCoeff(), -kAlgebraTol);
}

TEST(PoseEkfTest, MahalanobisOfADiagonalCase) {
  PoseEkf ekf;
  ASSERT_TRUE(ekf.Reset(Pose2{}, Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal()));
  const Eigen::Matrix3d R = Eigen::Vector3d(1.0, 2.0, 1.0).asDiagonal();
  // 1^2/2 + 2^2/4 + 0.5^2/4
  EXPECT_NEAR(ekf.MahalanobisSq(Pose2{{1.0, 2.0}, 0.5}, R), 0.5 + 1.0 + 0.0625, kAlgebraTol);
}

TEST(PoseEkfTest, NonFiniteInputsLeaveTheStateUnchanged) {
  using totalsim::test::kNaN;
  PoseEkf ekf;
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.01;
  ASSERT_TRUE(ekf.Reset(Pose2{{1.0, 2.0}, 0.3}, P));
  EXPECT_FALSE(ekf.Correct(Pose2{{kNaN, 0.0}, 0.0}, P));
  EXPECT_FALSE(ekf.Correct(Pose2{{0.0, 0.0}, 0.0}, Eigen::Matrix3d::Constant(kNaN)));
  EXPECT_FALSE(ekf.Predict(Pose2{{0.0, kNaN}, 0.0}, OdometryNoise{}));
  EXPECT_FALSE(ekf.Reset(Pose2{}, -Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(std::isinf(ekf.MahalanobisSq(Pose2{{kNaN, 0.0}, 0.0}, P)));
  EXPECT_EQ(ekf.pose().p, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(ekf.pose().theta, 0.3);
  EXPECT_EQ(ekf.covariance(), P);
}

TEST(OdometryNoiseTest, ValidateNamesTheField) {
  OdometryNoise noise;
  EXPECT_NO_THROW(noise.Validate());
  noise.heading_var_per_rad = -1.0;
  try {
    noise.Validate();
    FAIL() << "expected a ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "heading_var_per_rad");
  }
}

}  // namespace
}  // namespace totalsim::localization
