#pragma once
/// Ground truth for the triangulation tests, computed independently of the library.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/geometry.hpp"
#include "localization/total.hpp"

namespace totalsim::localization::testing {

/// Bearings of the beacons seen from (p, theta), counter-clockwise (or as a clockwise sensor
/// reads them), computed with std::atan2 independently of ExactBearings; not wrapped (any
/// multiple of 2*pi is allowed).
inline BearingTriplet TrueBearings(
    const BeaconTriplet& b, const Eigen::Vector2d& p, double theta,
    RotationDirection rotation = RotationDirection::kCounterClockwise) {
  BearingTriplet phi{};
  for (std::size_t i = 0; i < 3; ++i) {
    phi[i] = std::atan2(b[i].y() - p.y(), b[i].x() - p.x()) - theta;
    if (rotation == RotationDirection::kClockwise) phi[i] = -phi[i];
  }
  return phi;
}

/// Largest distance between two beacons (m): the length that tolerances are relative to.
inline double Spread(const BeaconTriplet& b) {
  return std::max({(b[0] - b[1]).norm(), (b[1] - b[2]).norm(), (b[2] - b[0]).norm()});
}

/// |a - b| modulo 2*pi, in [0, pi].
inline double AngleDist(double a, double b) { return std::abs(std::remainder(a - b, kTwoPi)); }

}  // namespace totalsim::localization::testing
