#pragma once
/// Plane geometry and number formatting of the picture (internal, pure functions): the circle
/// through three beacons, clipping of paths and rays to the arena, breaks in the truth, tick
/// steps and labels.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace totalsim::render::detail {

/// The circle through three points; false if they are (nearly) collinear.
bool Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Eigen::Vector2d* centre, double* radius);

/// Robot body frame B to world.
Eigen::Vector2d ToWorld(const Pose2& X_WB, const Eigen::Vector2d& p_B);

/// The largest of 1, 2, 5 times a power of ten not above limit.
double NiceLength(double limit);

/// v with this many decimals, a typographic minus sign, no "-0".
std::string FormatNumber(double v, int decimals);

/// "B<id>".
std::string BeaconLabel(int id);

/// Cuts a path into the pieces between breaks (indices i where points[i-1] -> points[i] is
/// not joined). Out-of-range or repeated breaks are ignored.
std::vector<std::vector<Eigen::Vector2d>> SplitAt(const std::vector<Eigen::Vector2d>& points,
                                                  std::vector<std::size_t> breaks);

/// Clips the ray p + t dir, t in [t0, t1], to the box |x| <= half.x, |y| <= half.y (slab
/// method). False if no part of it is inside.
bool ClipToBox(const Eigen::Vector2d& p, const Eigen::Vector2d& dir, const Eigen::Vector2d& half,
               double* t0, double* t1);

/// The runs of consecutive points of a closed polygon that lie inside the box |x| <= half.x,
/// |y| <= half.y, each ending on the box edge where it leaves it. A ring wholly inside comes
/// back as one run equal to it.
std::vector<std::vector<Eigen::Vector2d>> InsideRuns(const std::vector<Eigen::Vector2d>& ring,
                                                     const Eigen::Vector2d& half);

}  // namespace totalsim::render::detail
