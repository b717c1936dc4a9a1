#pragma once
/// Beacon-only terms of ToTal, computed once per beacon set (kept apart from the kernel so that
/// the public header needs no kernel code).

namespace totalsim::localization::detail {

/// Beacon-only terms of Algorithm 1 (step 1: B2 as origin), in units of `scale`, a power of two
/// near the beacon spread (exact scaling keeps every product O(1), far from overflow).
struct BeaconFrame {
  double b2x = 0, b2y = 0;    ///< B2 in W (m)
  double scale = 1;           ///< length unit of the fields below (m), a power of two
  double inv_scale2 = 1;      ///< 1 / scale^2 (1/m^2): D in W = D here * scale^2
  double x1 = 0, y1 = 0;      ///< B1 - B2, scaled
  double x3 = 0, y3 = 0;      ///< B3 - B2, scaled
  double x1p3 = 0, y1p3 = 0;  ///< x1' + x3', y1' + y3'
  double x3m1 = 0, y3m1 = 0;  ///< x3' - x1', y3' - y1'
  double dot13 = 0;           ///< x1' x3' + y1' y3' (first term of k31', step 4)
  double cross13 = 0;         ///< x1' y3' - x3' y1' (factor of T31 in k31', step 4)
  /// Absolute values of the terms above, for the rounding bound of D (|a b| = |a| |b| exactly).
  double ax1 = 0, ay1 = 0, ax3 = 0, ay3 = 0, ax1p3 = 0, ay1p3 = 0, ax3m1 = 0, ay3m1 = 0;
  /// 2 * 16 * kDegenerateTol * max(ax1, ..., ay3m1)^2: the cheap bound of D's rounding is
  /// d_bound_scale * (1 + |T12| + |T23| + |T31|)^2 (see BoundMode::kCheapFirst).
  double d_bound_scale = 0;
  bool collinear = false;  ///< B1, B2, B3 on one line (to rounding)
};

}  // namespace totalsim::localization::detail
