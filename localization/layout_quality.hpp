#pragma once
/// The predicted precision of a ToTal fix at one position, from the beacons visible there: the
/// model of a beacon layout's quality that `totalsim place` optimizes. Pure math on Eigen.
///
/// Among the visible beacons, the triplet is the one the localizer chooses
/// (TripletSelection::kMinInvAbsD): the smallest 1/|D| among the triplets whose exact-bearing
/// solve is ok. Its first-order covariance is TotalFixCovariance (J sigma^2 J^T through
/// TotalPoseJacobian), with the robot at heading 0: a common rotation of the three bearings
/// only rotates the heading, so the position covariance does not depend on the heading.
/// The Monte Carlo mode draws the same bearings with Gaussian noise through the batch solver
/// (EvaluateErrorPoint of the error maps); its pos_rms_m is the quantity that the first-order
/// position_std_m predicts.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include "localization/error_map.hpp"
#include "localization/total.hpp"

namespace totalsim::localization {

/// The predicted precision at one position.
struct PointQuality {
  /// False when fewer than three beacons are visible or no triplet of them has an ok solve.
  bool covered = false;
  /// The chosen triplet: indices into the visible beacons given, ascending; -1 when uncovered.
  std::array<int, 3> triplet{-1, -1, -1};
  double inv_abs_d = std::numeric_limits<double>::quiet_NaN();  ///< of the triplet (1/m^2)
  /// sqrt(var x + var y) of the fix (m): the RMS of the position error to first order.
  double position_std_m = std::numeric_limits<double>::quiet_NaN();
  double heading_std_rad = std::numeric_limits<double>::quiet_NaN();  ///< (rad)
};

/// The prediction at the turret position p_WS (m) with the visible beacons p_WBi_visible (m, W)
/// and independent bearing noise of standard deviation bearing_noise_std_rad (>= 0).
/// The triplets are tried in index order; the first of equal 1/|D| wins.
PointQuality PredictPointQuality(std::span<const Eigen::Vector2d> p_WBi_visible,
                                 const Eigen::Vector2d& p_WS, double bearing_noise_std_rad);

/// The Monte Carlo check of PredictPointQuality for one triplet: `trials` Gaussian draws of
/// bearing_noise_std_rad (> 0) per bearing through TotalSolver::SolveBatch (EvaluateErrorPoint
/// with the stream of point_index under seed). Compare pos_rms_m with position_std_m.
ErrorStats MonteCarloPointQuality(const BeaconTriplet& p_WBi, const Eigen::Vector2d& p_WS,
                                  double bearing_noise_std_rad, int trials, std::uint64_t seed,
                                  std::uint64_t point_index = 0);

}  // namespace totalsim::localization
