#pragma once
/// Sensitivity of the ToTal pose to its three bearings, and the first-order covariance of a
/// fix it gives (the measurement noise R of the localizer's EKF update).

#include <Eigen/Core>

#include "localization/total.hpp"

namespace totalsim::localization {

/// Step of the central differences of TotalPoseJacobian (rad). The ToTal pose is smooth in the
/// bearings away from the critic circle: the truncation error is O(h^2) (1e-12 relative) and
/// the rounding error about eps * |p| / h (1e-9 m/rad for poses of a few metres).
inline constexpr double kTotalJacobianStepRad = 1e-6;

/// J = d(x, y, theta)/d(phi_1, phi_2, phi_3) of the ToTal pose, by central differences through
/// the solver (6 extra solves). Column i is the sensitivity to phi_i (m/rad, m/rad, rad/rad).
/// Entries are NaN when a perturbed solve is not ok.
Eigen::Matrix3d TotalPoseJacobian(const TotalSolver& solver, const BearingTriplet& phi,
                                  double step_rad = kTotalJacobianStepRad);

/// First-order covariance of the ToTal pose for independent bearing noise of standard
/// deviation bearing_noise_std_rad: J sigma^2 J^T (m^2, m rad, rad^2). It scales like
/// sigma / |D| in position, as eq. (31) states. NaN entries when the Jacobian has them.
Eigen::Matrix3d TotalFixCovariance(const TotalSolver& solver, const BearingTriplet& phi,
                                   double bearing_noise_std_rad);

/// The same with one variance per bearing (rad^2): J diag(bearing_var_rad2) J^T.
Eigen::Matrix3d TotalFixCovariance(const TotalSolver& solver, const BearingTriplet& phi,
                                   const Eigen::Vector3d& bearing_var_rad2);

}  // namespace totalsim::localization
