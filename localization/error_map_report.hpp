#pragma once
/// The analysis behind `totalsim errormap`'s report, as a pure library (no I/O): how well the
/// reliability measure 1/|D| ranks the grid points by their position error (Spearman), over the
/// whole grid and near the critic circle; how far the two heading estimators differ; the ok
/// fractions and the range of the position error. Everything in SI units (m, rad).

#include <cstddef>
#include <string_view>
#include <vector>

#include "localization/error_map.hpp"

namespace totalsim::localization {

/// One scalar field of an error map.
enum class ErrorMapField : std::uint8_t {
  kPosStd,        ///< ErrorStats::pos_std_m (m)
  kHeadingStdB1,  ///< ErrorStats::heading_std_b1_rad (rad)
  kHeadingStd,    ///< ErrorStats::heading_std_rad (rad)
  kInvAbsD,       ///< ErrorStats::mean_inv_abs_d (1/m^2)
  kPosRms,        ///< ErrorStats::pos_rms_m (m)
  kOkFraction,    ///< ErrorStats::ok_fraction
};

/// The field of every cell, in the cells' order (j*nx + i).
std::vector<double> FieldValues(const ErrorMap& map, ErrorMapField field);

/// The report's numbers for one map. NaN where a statistic has too few finite points.
struct ErrorMapSummary {
  /// Mean of ok_fraction over every cell.
  double mean_ok_fraction = 0.0;
  /// Minimum of ok_fraction over the cells with a finite pos_std_m (points on a beacon, which
  /// have no statistics by definition, do not count); 1 when there is none.
  double min_ok_fraction = 1.0;
  double median_pos_std_m = 0.0;  ///< median of the finite pos_std_m
  double max_pos_std_m = 0.0;     ///< maximum of the finite pos_std_m
  /// Spearman rank correlation of mean 1/|D| with pos_std_m, then with pos_rms_m, over the
  /// cells where both are finite.
  double spearman_inv_abs_d_pos_std = 0.0;
  double spearman_inv_abs_d_pos_rms = 0.0;
  /// The same with pos_std_m, over the cells within CriticBandHalfWidth() of the critic
  /// circle only, and how many such cells have both values finite.
  double spearman_inv_abs_d_pos_std_near_critic_circle = 0.0;
  std::size_t near_critic_circle_points = 0;
  /// max |heading_std_rad - heading_std_b1_rad| over the cells where both are finite (0 if
  /// none); then over those more than 2 grid steps off the critic circle only.
  double max_abs_heading_std_difference_rad = 0.0;
  double max_abs_heading_std_difference_off_critic_rad = 0.0;
};

/// Computes the summary of a map (its options give the grid and the beacons).
ErrorMapSummary SummarizeErrorMap(const ErrorMap& map);

}  // namespace totalsim::localization
