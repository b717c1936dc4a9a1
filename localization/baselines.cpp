#include "localization/baselines.hpp"

#include <cmath>
#include <limits>

namespace totalsim::localization {
namespace {

/// 2-D cross product (z of the 3-D one): twice the signed area of the triangle (0, a, b).
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Counter-clockwise rotation by +90 degrees.
Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

/// Non-finite numbers or two coincident beacons: no triangulation method can say anything.
bool InputInvalid(const BeaconTriplet& p_WBi, const BearingTriplet& phi) {
  for (const Eigen::Vector2d& p : p_WBi) {
    if (!p.allFinite()) return true;
  }
  for (const double angle : phi) {
    if (!std::isfinite(angle)) return true;
  }
  return p_WBi[0] == p_WBi[1] || p_WBi[1] == p_WBi[2] || p_WBi[2] == p_WBi[0];
}

/// Bearings counter-clockwise from the heading, whatever the sensor's direction.
BearingTriplet CounterClockwise(const BearingTriplet& phi, RotationDirection rotation) {
  if (rotation == RotationDirection::kCounterClockwise) return phi;
  return {-phi[0], -phi[1], -phi[2]};
}

TriangulationResult Status(TriangulationStatus status) {
  TriangulationResult result;
  result.status = status;
  return result;
}

/// Completes a result from a position: heading from eq. (28) with B1, inv_abs_d left NaN
/// (the baselines do not compute the paper's D). Degenerate if anything is not finite.
TriangulationResult FromPosition(const Eigen::Vector2d& p_WB, const BeaconTriplet& p_WBi,
                                 const BearingTriplet& phi_ccw) {
  const Eigen::Vector2d to_b1 = p_WBi[0] - p_WB;
  const double theta = WrapToPi(std::atan2(to_b1.y(), to_b1.x()) - phi_ccw[0]);
  if (!p_WB.allFinite() || !std::isfinite(theta)) {
    return Status(TriangulationStatus::kDegenerate);
  }
  TriangulationResult result;
  result.p_WB = p_WB;
  result.theta_WB = theta;
  result.status = TriangulationStatus::kOk;
  return result;
}

}  // namespace

TriangulationResult TriangulateCircleIntersection(const BeaconTriplet& p_WBi,
                                                  const BearingTriplet& phi,
                                                  RotationDirection rotation) {
  if (InputInvalid(p_WBi, phi)) return Status(TriangulationStatus::kInvalidInput);
  const BearingTriplet phi_ccw = CounterClockwise(phi, rotation);

  // Circle C_ij (i, j cyclic) is the locus of the points that see Bj at phi_ij = phi_j - phi_i
  // from Bi, modulo pi. Its centre is the midpoint of Bi Bj moved along the left normal of
  // Bi->Bj by cot(phi_ij) / 2 times |Bi Bj| (the centres of the paper's step 3, before the 1/2
  // is dropped). A phi_ij of 0 or pi makes C_ij the line through Bi and Bj (cot infinite).
  //
  // Pair choice: by eq. (14) only two of the three circles are independent, and any two share
  // exactly one beacon. We drop the circle whose |sin(phi_ij)| is smallest, i.e. the one
  // closest to degenerating to a line, and intersect the other two. If even the two kept ones
  // have sin = 0, the robot is on the line through all three beacons: no unique answer.
  struct Circle {
    double sin_phi;
    double cos_phi;
  };
  std::array<Circle, 3> circles;  // circles[i] is C_{i, i+1}
  for (int i = 0; i < 3; ++i) {
    const double phi_ij = phi_ccw[(i + 1) % 3] - phi_ccw[i];
    circles[i] = {std::sin(phi_ij), std::cos(phi_ij)};
  }
  int dropped = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(circles[i].sin_phi) < std::abs(circles[dropped].sin_phi)) dropped = i;
  }
  // Kept: C_{k, k+1} and C_{k+1, k+2} with k = dropped + 1; their common beacon is B_{k+1}.
  const int k = (dropped + 1) % 3;
  const int common = (k + 1) % 3;
  auto centre = [&](int i) -> Eigen::Vector2d {
    const Eigen::Vector2d& b_i = p_WBi[i];
    const Eigen::Vector2d& b_j = p_WBi[(i + 1) % 3];
    const double cot = circles[i].cos_phi / circles[i].sin_phi;
    return 0.5 * (b_i + b_j) + (0.5 * cot) * Perp(b_j - b_i);
  };
  if (circles[k].sin_phi == 0.0 || circles[common].sin_phi == 0.0) {
    return Status(TriangulationStatus::kDegenerate);
  }
  const Eigen::Vector2d c_a = centre(k);
  const Eigen::Vector2d c_b = centre(common);

  // Both circles pass through the common beacon; the robot is its mirror image in the line of
  // centres. Coincident centres: the circles are one (robot concyclic with the beacons).
  const Eigen::Vector2d d = c_b - c_a;
  const double d_sq = d.squaredNorm();
  if (!(d_sq > 0.0)) return Status(TriangulationStatus::kDegenerate);
  const Eigen::Vector2d& b_common = p_WBi[common];
  const Eigen::Vector2d foot = c_a + (d.dot(b_common - c_a) / d_sq) * d;
  return FromPosition(2.0 * foot - b_common, p_WBi, phi_ccw);
}

TriangulationResult TriangulateTienstra(const BeaconTriplet& p_WBi, const BearingTriplet& phi,
                                        RotationDirection rotation) {
  if (InputInvalid(p_WBi, phi)) return Status(TriangulationStatus::kInvalidInput);
  const BearingTriplet phi_ccw = CounterClockwise(phi, rotation);

  // Twice the signed area of B1 B2 B3; positive when the beacons run counter-clockwise.
  const double twice_area = Cross(p_WBi[1] - p_WBi[0], p_WBi[2] - p_WBi[0]);
  // Collinear beacons leave no triangle (its angles are 0, 0 and pi): the weights are 0/0.
  if (twice_area == 0.0) return Status(TriangulationStatus::kDegenerate);
  const double orientation = twice_area > 0.0 ? 1.0 : -1.0;

  // Sign conventions. A_i is the interior angle at Bi, in (0, pi). alpha_i is the angle under
  // which the robot sees the side opposite Bi, from B_{i+1} to B_{i+2}, measured in the sense in
  // which the triangle runs. For a robot inside the triangle the three alpha_i are in (0, pi)
  // and sum to 2 pi; outside it, one of them exceeds pi (or two are negative), which is the
  // textbook's "use 360 deg - alpha" rule. Only cot(alpha_i) enters, which has period pi, so the
  // oriented difference of the bearings gives the right value everywhere with no case split:
  // cot(alpha_i) = orientation * cot(phi_{i+2} - phi_{i+1}).
  //
  // Weight k_i = 1 / (cot A_i - cot alpha_i) = sin(a) / (cot A_i sin(a) - cos(a)), a = alpha_i,
  // which is finite (zero) when the robot is on the line of a side (sin(a) = 0). Multiplying
  // all three by the product of the denominators keeps the barycentric ratio and removes the
  // divisions: w_i = sin(a_i) den_{i+1} den_{i+2}. On the circumcircle every den_i is 0.
  std::array<double, 3> sin_alpha{};
  std::array<double, 3> den{};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& b_i = p_WBi[i];
    const Eigen::Vector2d to_next = p_WBi[(i + 1) % 3] - b_i;
    const Eigen::Vector2d to_prev = p_WBi[(i + 2) % 3] - b_i;
    // cot A = cos A / sin A = (u . v) / |u x v|; |u x v| is |twice_area| at every vertex.
    const double cot_a = to_next.dot(to_prev) / std::abs(twice_area);
    const double alpha = orientation * (phi_ccw[(i + 2) % 3] - phi_ccw[(i + 1) % 3]);
    sin_alpha[i] = std::sin(alpha);
    den[i] = cot_a * sin_alpha[i] - std::cos(alpha);
  }
  Eigen::Vector2d weighted_sum = Eigen::Vector2d::Zero();
  double weight_sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double w = sin_alpha[i] * den[(i + 1) % 3] * den[(i + 2) % 3];
    weighted_sum += w * p_WBi[i];
    weight_sum += w;
  }
  if (weight_sum == 0.0 || !std::isfinite(weight_sum)) {
    return Status(TriangulationStatus::kDegenerate);
  }
  return FromPosition(weighted_sum / weight_sum, p_WBi, phi_ccw);
}

}  // namespace totalsim::localization
