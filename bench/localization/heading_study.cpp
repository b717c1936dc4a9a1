/// Heading study: does combining the three beacon-derived headings (circular mean, unweighted or
/// distance-weighted) give a smaller heading error under Gaussian bearing noise than eq. (28)
/// with B1 only? Setup of the paper's section IV: configurations 1 and 2, a grid over the
/// 4 m x 4 m square centred on the origin, zero-mean Gaussian noise on each bearing, with the
/// true heading 0 (as in the paper) and uniform at random. Every estimator sees the same noisy
/// bearings. Non-ok results are excluded and counted.
///
/// Usage: heading_study [trials_per_point=1000] [grid_step_m=0.1]

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "localization/total.hpp"

namespace totalsim::localization {
namespace {

constexpr std::uint64_t kSeed = 0x7a1a15eedull;
/// Grid points closer than this to a beacon are skipped: the bearing of a beacon the robot
/// stands on is undefined (m).
constexpr double kBeaconExclusion_m = 1e-6;

struct Config {
  const char* name;
  BeaconTriplet beacons;
};

struct Method {
  const char* name;
  HeadingEstimator estimator;
};

constexpr std::array<Method, 3> kMethods = {
    {{"B1 (eq. 28)", HeadingEstimator::kFirstBeacon},
     {"circular mean", HeadingEstimator::kCircularMean},
     {"dist-weighted", HeadingEstimator::kDistanceWeightedMean}}};

/// Statistics of one method over one (configuration, sigma, heading mode).
struct Tally {
  std::vector<double> abs_err_deg;      ///< every ok trial, pooled
  std::vector<double> abs_diff_b1_deg;  ///< |theta - theta_B1| where both are ok
  std::int64_t not_ok = 0;
  std::int64_t points_better = 0, points_tied = 0, points_compared = 0;
};

double Median(std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void Run(const Config& config, double sigma_deg, bool random_heading, int trials, double step_m,
         std::mt19937_64& rng) {
  std::array<TotalSolver, 3> solvers = {
      TotalSolver(config.beacons, {.heading = kMethods[0].estimator}),
      TotalSolver(config.beacons, {.heading = kMethods[1].estimator}),
      TotalSolver(config.beacons, {.heading = kMethods[2].estimator})};
  std::normal_distribution<double> noise(0.0, DegToRad(sigma_deg));
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  std::array<Tally, 3> tally;
  std::int64_t skipped_points = 0;
  const int steps = static_cast<int>(std::lround(4.0 / step_m));
  for (int ix = 0; ix <= steps; ++ix) {
    for (int iy = 0; iy <= steps; ++iy) {
      Pose2 X_WB;
      X_WB.p = {-2.0 + ix * step_m, -2.0 + iy * step_m};
      bool near_beacon = false;
      for (const Eigen::Vector2d& b : config.beacons) {
        near_beacon = near_beacon || (b - X_WB.p).norm() < kBeaconExclusion_m;
      }
      if (near_beacon) {
        ++skipped_points;
        continue;
      }
      std::array<double, 3> sum_sq{};
      std::array<int, 3> count{};
      for (int k = 0; k < trials; ++k) {
        X_WB.theta = random_heading ? heading(rng) : 0.0;
        BearingTriplet phi = ExactBearings(config.beacons, X_WB);
        for (double& p : phi) p += noise(rng);
        std::array<TriangulationResult, 3> r;
        for (std::size_t m = 0; m < 3; ++m) r[m] = solvers[m].Solve(phi);
        for (std::size_t m = 0; m < 3; ++m) {
          if (!r[m].ok()) {
            ++tally[m].not_ok;
            continue;
          }
          const double err = WrapToPi(r[m].theta_WB - X_WB.theta);
          sum_sq[m] += err * err;
          ++count[m];
          tally[m].abs_err_deg.push_back(std::abs(RadToDeg(err)));
          if (r[0].ok()) {
            tally[m].abs_diff_b1_deg.push_back(
                std::abs(RadToDeg(WrapToPi(r[m].theta_WB - r[0].theta_WB))));
          }
        }
      }
      if (count[0] == 0) continue;
      const double rms_b1 = std::sqrt(sum_sq[0] / count[0]);
      for (std::size_t m = 0; m < 3; ++m) {
        if (count[m] == 0) continue;
        const double rms = std::sqrt(sum_sq[m] / count[m]);
        ++tally[m].points_compared;
        tally[m].points_better += rms < rms_b1 ? 1 : 0;
        tally[m].points_tied += rms == rms_b1 ? 1 : 0;
      }
    }
  }
  for (std::size_t m = 0; m < 3; ++m) {
    Tally& t = tally[m];
    double sum_sq_deg = 0;
    for (double e : t.abs_err_deg) sum_sq_deg += e * e;
    const double rms = std::sqrt(sum_sq_deg / static_cast<double>(t.abs_err_deg.size()));
    const double pts = static_cast<double>(t.points_compared);
    std::printf(
        "| %-7s | %5.2f | %-6s | %-13s | %10.6f | %10.6f | %6.1f %% | %6.1f %% | %9.2e | %7lld |\n",
        config.name, sigma_deg, random_heading ? "random" : "0", kMethods[m].name, rms,
        Median(t.abs_err_deg), 100.0 * static_cast<double>(t.points_better) / pts,
        100.0 * static_cast<double>(t.points_tied) / pts, Median(t.abs_diff_b1_deg),
        static_cast<long long>(t.not_ok));
  }
  std::fflush(stdout);
  if (skipped_points > 0 && random_heading && sigma_deg > 0.05) {
    std::printf("|   (%s: %lld grid points within %.0e m of a beacon skipped)\n", config.name,
                static_cast<long long>(skipped_points), kBeaconExclusion_m);
  }
}

}  // namespace
}  // namespace totalsim::localization

int main(int argc, char** argv) {
  using namespace totalsim::localization;
  const int trials = argc > 1 ? std::atoi(argv[1]) : 1000;
  const double step_m = argc > 2 ? std::atof(argv[2]) : 0.1;
  const std::array<Config, 2> configs = {
      {{"config1",
        {Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(-0.866, -0.5), Eigen::Vector2d(0.866, -0.5)}},
       {"config2",
        {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-0.866, 0.0), Eigen::Vector2d(0.866, 0.0)}}}};
  std::printf("trials per grid point: %d, grid step %.3f m, seed %#llx\n", trials, step_m,
              static_cast<unsigned long long>(kSeed));
  std::printf(
      "| config  | sigma | theta  | method        | RMS (deg)  | median|e|  | beats B1 | ties B1  "
      "| "
      "med|d-B1| | not ok  |\n");
  std::printf(
      "|---------|-------|--------|---------------|------------|------------|----------|----------|"
      "-----------|---------|\n");
  std::mt19937_64 rng(kSeed);
  for (const Config& config : configs) {
    for (double sigma_deg : {0.01, 0.1}) {
      for (bool random_heading : {false, true}) {
        Run(config, sigma_deg, random_heading, trials, step_m, rng);
      }
    }
  }
  return 0;
}
