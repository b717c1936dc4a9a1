#pragma once
/// Extended Kalman filter on the planar robot pose (x, y, theta) in the world frame W, driven
/// by odometry increments (prediction) and corrected by direct pose measurements (a ToTal fix).
/// Pure math on Eigen; SI units (m, rad).

#include <Eigen/Core>

#include "core/geometry.hpp"

namespace totalsim::localization {

/// Odometry noise model: the variance that one odometry increment adds, proportional to the
/// distance travelled |ds| (m) and to the angle turned |dtheta| (rad) during the increment
/// (a random walk: the variance grows linearly with the path, like the classical alpha model).
/// All coefficients in [0, 1].
struct OdometryNoise {
  /// Variance of each body-frame position component per metre travelled (m^2/m).
  /// 1e-4: 1 cm standard deviation after 1 m.
  double position_var_per_m = 1e-4;
  /// Variance of each body-frame position component per radian turned (m^2/rad).
  double position_var_per_rad = 1e-6;
  /// Heading variance per metre travelled (rad^2/m). 1e-4: 0.01 rad after 1 m.
  double heading_var_per_m = 1e-4;
  /// Heading variance per radian turned (rad^2/rad). 1e-4: 0.01 rad after 1 rad.
  double heading_var_per_rad = 1e-4;

  /// Throws ValidationError naming the field, its value and the allowed range.
  void Validate() const;
};

/// X_AB = X_OA^-1 * X_OB: pose of B in the frame of A (the body-frame increment from A to B
/// when both are odometry poses). Heading wrapped to (-pi, pi].
Pose2 RelativePose(const Pose2& X_OA, const Pose2& X_OB);

/// X_WB = X_WA * X_AB. Heading wrapped to (-pi, pi].
Pose2 Compose(const Pose2& X_WA, const Pose2& X_AB);

/// X_BA = X_AB^-1. Heading wrapped to (-pi, pi].
Pose2 Inverse(const Pose2& X_AB);

/// (x_a - x_b, y_a - y_b, WrapToPi(theta_a - theta_b)): the pose difference used as an
/// innovation (m, m, rad).
Eigen::Vector3d PoseDifference(const Pose2& a, const Pose2& b);

/// Covariance (m^2, rad^2) of a body-frame odometry increment under the noise model, expressed
/// in the body frame at the start of the increment; diagonal.
Eigen::Matrix3d OdometryIncrementCovariance(const Pose2& X_AB, const OdometryNoise& noise);

/// d(X_WA * X_AB)/d(X_WA): the Jacobian of Compose() with respect to its first pose.
Eigen::Matrix3d ComposeJacobianFirst(const Pose2& X_WA, const Pose2& X_AB);

/// d(X_WA * X_AB)/d(X_AB): the Jacobian of Compose() with respect to its second pose.
Eigen::Matrix3d ComposeJacobianSecond(const Pose2& X_WA);

/// The filter: state X_WB = (x, y, theta) and its 3x3 covariance P (m^2, m rad, rad^2).
/// Never holds a non-finite number: every operation that would produce one is refused and
/// leaves the state unchanged.
class PoseEkf {
 public:
  /// Starts at the origin with identity covariance.
  PoseEkf() = default;

  /// Sets the state. Returns false (and changes nothing) if a number is not finite or P is not
  /// symmetric positive semi-definite within rounding.
  bool Reset(const Pose2& X_WB, const Eigen::Matrix3d& P);

  /// Prediction with the body-frame odometry increment X_BBnext (from consecutive odometry
  /// poses): x <- x * increment, P <- F P F^T + G Q G^T with F = ComposeJacobianFirst,
  /// G = ComposeJacobianSecond and Q = OdometryIncrementCovariance. Returns false on a
  /// non-finite increment (state unchanged).
  bool Predict(const Pose2& X_BBnext, const OdometryNoise& noise);

  /// Squared Mahalanobis distance y^T (P + R)^-1 y of a pose measurement z with covariance R
  /// (the measurement model is the identity, H = I; y = PoseDifference(z, x)). +inf when
  /// P + R is not positive definite or a number is not finite.
  double MahalanobisSq(const Pose2& z, const Eigen::Matrix3d& R) const;

  /// Correction with a direct pose measurement z (H = I), Joseph form
  /// P <- (I - K) P (I - K)^T + K R K^T, symmetrized; the heading residual is wrapped.
  /// Returns false (state unchanged) when P + R is not positive definite or a number is not
  /// finite.
  bool Correct(const Pose2& z, const Eigen::Matrix3d& R);

  /// The state X_WB (m, rad; heading in (-pi, pi]).
  const Pose2& pose() const { return X_WB_; }
  /// The state covariance (m^2, m rad, rad^2), symmetric.
  const Eigen::Matrix3d& covariance() const { return P_; }

 private:
  Pose2 X_WB_;
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity();
};

}  // namespace totalsim::localization
