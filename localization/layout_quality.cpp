#include "localization/layout_quality.hpp"

#include <algorithm>
#include <cmath>

#include "localization/beacon_localizer.hpp"

namespace totalsim::localization {

PointQuality PredictPointQuality(std::span<const Eigen::Vector2d> p_WBi_visible,
                                 const Eigen::Vector2d& p_WS, double bearing_noise_std_rad) {
  PointQuality best;
  const int n = static_cast<int>(p_WBi_visible.size());
  const Pose2 X_WS{p_WS, 0.0};
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      for (int c = b + 1; c < n; ++c) {
        const BeaconTriplet beacons{p_WBi_visible[a], p_WBi_visible[b], p_WBi_visible[c]};
        const TotalSolver solver(beacons);
        const BearingTriplet phi = ExactBearings(beacons, X_WS);
        const TriangulationResult result = solver.Solve(phi);
        if (!result.ok() || (best.covered && !(result.inv_abs_d < best.inv_abs_d))) continue;
        const Eigen::Matrix3d cov = TotalFixCovariance(solver, phi, bearing_noise_std_rad);
        if (!cov.allFinite()) continue;
        best.covered = true;
        best.triplet = {a, b, c};
        best.inv_abs_d = result.inv_abs_d;
        best.position_std_m = std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1)));
        best.heading_std_rad = std::sqrt(std::max(0.0, cov(2, 2)));
      }
    }
  }
  return best;
}

ErrorStats MonteCarloPointQuality(const BeaconTriplet& p_WBi, const Eigen::Vector2d& p_WS,
                                  double bearing_noise_std_rad, int trials, std::uint64_t seed,
                                  std::uint64_t point_index) {
  ErrorMapOptions options;
  options.p_WBi = p_WBi;
  options.noise = BearingNoise::kGaussian;
  options.sigma_rad = bearing_noise_std_rad;
  options.trials = trials;
  options.seed = seed;
  options.threads = 1;
  return EvaluateErrorPoint(options, p_WS, point_index);
}

}  // namespace totalsim::localization
