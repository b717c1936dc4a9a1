#pragma once
/// The arithmetic of ToTal shared by TotalSolver::Solve and TotalSolver::SolveBatch: beacon-only
/// terms, Algorithm 1 for one bearing triplet, Algorithm 2 (the exact limit on a beacon line)
/// and the heading. Plain functions of doubles, inlined into both callers so that the batch loop
/// vectorizes and both paths compute the same numbers.

#include <cstdint>
#include <limits>

#include "localization/detail/beacon_frame.hpp"
#include "localization/detail/vector_math.hpp"

namespace totalsim::localization::detail {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();

/// A bearing difference phi_ij counts as exactly 0 or pi (robot on the line BiBj) when
/// |sin phi_ij| <= kLineTol * (pi + |phi_1| + |phi_2| + |phi_3|). The right-hand side bounds the
/// rounding error that the bearings themselves carry (half an ulp each, plus the subtraction),
/// so such a difference is indistinguishable from 0 or pi. Error analysis: Algorithm 1 stays
/// accurate for any finite cot (x_R and y_R are ratios of two terms linear in the large cot,
/// whose O(1) parts only contribute O(1/cot)), up to overflow; the limit formula (Algorithm 2)
/// has an error proportional to the angle offset delta, about delta * |dp/dphi|. Switching at
/// delta of a few ulp therefore keeps both errors at the level of the input rounding, and keeps
/// |cot| below about 1e14 in Algorithm 1, far from overflow.
inline constexpr double kLineTol = 2.0 * kEps;

/// D is taken as zero (robot concyclic with the beacons) when |D| is below a bound on its own
/// rounding error: D = a d - b c with a = x12' - x23', b = y12' - y23', c = x23' - x31',
/// d = y23' - y31', and each of a, b, c, d carries an error of a few ulp of the magnitudes |x12'|
/// + |x23'| etc. of the terms forming it (the cotangents counted as exact to rounding). On the
/// critic circle the three centres coincide, a, b, c, d are pure rounding noise and the test
/// fires; elsewhere the computed position has correct digits. The factor covers the few roundings
/// per term and the propagated rounding of the bearings (measured on random concyclic layouts).
inline constexpr double kDegenerateTol = 32.0 * kEps;

/// Beacons count as collinear when |cross(B1 - B2, B3 - B2)| <= kCollinearTol * (|x1 y3| +
/// |x3 y1|): the cross product is then below the rounding error of its two products.
inline constexpr double kCollinearTol = 8.0 * kEps;

/// Output of one lane; `code` is a double so that the batch loop stays in one vector width.
struct LaneResult {
  double x, y;       ///< position relative to B2, scaled (not yet in W)
  double inv_abs_d;  ///< 1/|D| in W (1/m^2)
  double code;       ///< kCodeOk, kCodeDegenerate or kCodeSpecial
};

inline constexpr double kCodeOk = 0.0;
inline constexpr double kCodeDegenerate = 1.0;
/// Not handled by the branch-free kernel: non-finite input, a beacon line, an out-of-range
/// argument, or a non-finite result. The batch recomputes such elements with Solve().
inline constexpr double kCodeSpecial = 2.0;

/// sin/cos of phi_12, phi_23, and of phi_13 = phi_12 + phi_23 by the addition formulas
/// (eq. (14): phi_31 = -phi_12 - phi_23, so only two trigonometric evaluations are needed).
struct BearingTrig {
  double s12, c12, s23, c23, s13, c13;
};

[[gnu::always_inline]] inline BearingTrig ComputeTrig(double phi1, double phi2, double phi3) {
  const SinCosResult t12 = SinCos(phi2 - phi1);
  const SinCosResult t23 = SinCos(phi3 - phi2);
  return {t12.sin,
          t12.cos,
          t23.sin,
          t23.cos,
          t12.sin * t23.cos + t12.cos * t23.sin,
          t12.cos * t23.cos - t12.sin * t23.sin};
}

/// The threshold of kLineTol for this bearing triplet. A sum rather than a maximum: no select,
/// so nothing for GCC to turn into a conditional multiplication in the batch loop.
[[gnu::always_inline]] inline double LineThreshold(double phi1, double phi2, double phi3) {
  const double a1 = __builtin_fabs(phi1);
  const double a2 = __builtin_fabs(phi2);
  const double a3 = __builtin_fabs(phi3);
  return kLineTol * (((a1 + a2) + a3) + kPiDdHi);
}

/// |v| as one sign-bit mask (andpd), scalar or vector; `v < 0 ? -v : v` compiled to a compare
/// and a blend, 82 of the ~570 instructions of a scalar solve.
[[gnu::always_inline]] inline double Abs(double v) { return __builtin_fabs(v); }
[[gnu::always_inline]] inline double Max(double a, double b) { return a > b ? a : b; }

[[gnu::always_inline]] inline double Clamp(double v, double bound) {
  v = v > bound ? bound : v;
  return v < -bound ? -bound : v;
}

/// Algorithm 1, steps 2-6, from the sines and cosines of the bearing differences. With
/// cot_clamp finite, every cot is clamped to +/-cot_clamp (paper III-E, first strategy).
[[gnu::always_inline]] inline LaneResult Algorithm1(const BeaconFrame& f, const BearingTrig& t,
                                                    double cot_clamp) {
  // Step 2: T12, T23, and T31 = cot(phi_31) = cot(-phi_13). By eq. (14) T31 = (1 - T12 T23) /
  // (T12 + T23); taking it from the sine and cosine of phi_13 (already known from the addition
  // formulas) is the same number without a division that waits for the other two.
  const double t12 = Clamp(t.c12 / t.s12, cot_clamp);
  const double t23 = Clamp(t.c23 / t.s23, cot_clamp);
  const double t31 = Clamp(t.c13 / -t.s13, cot_clamp);
  // Step 3: modified circle centres.
  const double x12 = f.x1 + t12 * f.y1;
  const double y12 = f.y1 - t12 * f.x1;
  const double x23 = f.x3 - t23 * f.y3;
  const double y23 = f.y3 + t23 * f.x3;
  const double x31 = f.x1p3 + t31 * f.y3m1;
  const double y31 = f.y1p3 - t31 * f.x3m1;
  // Step 4.
  const double k31 = f.dot13 + t31 * f.cross13;
  // Step 5: D = (P - Q) x (Q - S), P, Q, S the centres 12, 23, 31: twice the signed area of
  // their triangle, which any vertex can pivot, e.g. (S - P) x (P - Q). Near the line B2B3
  // (|T23| -> inf) Q runs off while P and S stay, and the pivot Q would subtract two products
  // of order T23^2 for a D of order T23 (log10 |T23| digits lost): pivot on P there.
  const double a = x12 - x23;
  const double b = y12 - y23;
  const double c = x23 - x31;
  const double d = y23 - y31;
  const double e = x31 - x12;
  const double g = y31 - y12;
  const double t23_excess = Abs(t23) - Max(Abs(t12), Abs(t31));  // CSE'd with at12.. below
  // D = ux vy - uy vx with (u, v) = (P - Q, Q - S), or (S - P, P - Q) when |T23| is the largest.
  const double ux = t23_excess > 0 ? e : a;
  const double uy = t23_excess > 0 ? g : b;
  const double vx = t23_excess > 0 ? a : c;
  const double vy = t23_excess > 0 ? b : d;
  const double dd = ux * vy - uy * vx;
  const double abs_d = Abs(dd);
  // Magnitudes of the terms forming a, b, c, d, e, g: the scale of their rounding errors.
  const double at12 = Abs(t12), at23 = Abs(t23), at31 = Abs(t31);
  const double mx12 = f.ax1 + at12 * f.ay1;
  const double my12 = f.ay1 + at12 * f.ax1;
  const double mx23 = f.ax3 + at23 * f.ay3;
  const double my23 = f.ay3 + at23 * f.ax3;
  const double mx31 = f.ax1p3 + at31 * f.ay3m1;
  const double my31 = f.ay1p3 + at31 * f.ax3m1;
  const double mux = t23_excess > 0 ? mx31 + mx12 : mx12 + mx23;
  const double muy = t23_excess > 0 ? my31 + my12 : my12 + my23;
  const double mvx = t23_excess > 0 ? mx12 + mx23 : mx23 + mx31;
  const double mvy = t23_excess > 0 ? my12 + my23 : my23 + my31;
  const double err = mux * Abs(vy) + mvy * Abs(ux) + muy * Abs(vx) + mvx * Abs(uy);
  // Step 6, with one division for both the position and 1/|D|.
  const double inv_d = 1.0 / dd;
  const double q = k31 * inv_d;
  const double code = abs_d > kDegenerateTol * err ? kCodeOk : kCodeDegenerate;
  return {q * b, -q * a, f.inv_scale2 * Abs(inv_d), code};
}

/// Algorithm 2: the exact limit when phi_ij is 0 or pi, for (i, j, k) a cyclic order of the
/// beacons, with Bk as origin and T = cot(phi_k - phi_j); cot(phi_ki) = -T since phi_ij = 0 mod
/// pi. The robot is on the line BiBj (c_ij . p = k) and on the radical axis of C_jk and C_ki
/// (through Bk and R). Beacon coordinates are relative to B2 and scaled, as in BeaconFrame; the
/// result too. Its determinant is -|Bi Bj|^2, never zero; the paper's 1/|D| tends to 0 here
/// (D grows like |cot phi_ij|), which is the value reported.
struct LimitResult {
  double x, y;
};

[[gnu::always_inline]] inline LimitResult Algorithm2(double xi, double yi, double xj, double yj,
                                                     double xk, double yk, double t) {
  const double xi_k = xi - xk, yi_k = yi - yk;
  const double xj_k = xj - xk, yj_k = yj - yk;
  const double cij_x = yi_k - yj_k;
  const double cij_y = xj_k - xi_k;
  const double k = yi_k * xj_k - xi_k * yj_k;
  const double cjk_x = xj_k + t * yj_k;
  const double cjk_y = yj_k - t * xj_k;
  const double cki_x = xi_k + t * yi_k;
  const double cki_y = yi_k - t * xi_k;
  const double d = (cki_x - cjk_x) * cij_y + cij_x * (cjk_y - cki_y);
  return {xk + k * (cjk_y - cki_y) / d, yk + k * (cki_x - cjk_x) / d};
}

/// How the heading is formed from the position (eq. (28)).
enum class HeadingMode : std::uint8_t { kFirstBeacon, kCircularMean, kDistanceWeightedMean };

/// eq. (28): theta = atan2(yi - yR, xi - xR) - phi_i, with B1 only or as the circular mean over
/// the three beacons: arg sum_i w_i e^{i(alpha_i - phi_i)} = arg(e^{-i phi_1} sum_i w_i (v_i /
/// |v_i|) e^{-i phi_1i}), v_i = Bi - R, phi_1i = phi_i - phi_1 (known from the trigonometry
/// already done: no further sin/cos). Unweighted: w_i = 1; distance-weighted: w_i = |v_i|, so
/// the sum takes v_i itself. (x, y) is the scaled position relative to B2. Result in (-pi, pi].
template <HeadingMode kMode>
[[gnu::always_inline]] inline double Heading(const BeaconFrame& f, double x, double y, double phi1,
                                             const BearingTrig& t) {
  double v1x = f.x1 - x, v1y = f.y1 - y;
  double v2x = -x, v2y = -y;
  double v3x = f.x3 - x, v3y = f.y3 - y;
  double sx = v1x, sy = v1y;
  if constexpr (kMode != HeadingMode::kFirstBeacon) {
    if constexpr (kMode == HeadingMode::kCircularMean) {
      const double n1 = v1x * v1x + v1y * v1y;
      const double n2 = v2x * v2x + v2y * v2y;
      const double n3 = v3x * v3x + v3y * v3y;
      // A robot standing on (within 1e-150 scaled units of) a beacon gets weight 0 for it.
      const double w1 = InvSqrt(n1);
      const double w2 = InvSqrt(n2);
      const double w3 = InvSqrt(n3);
      v1x *= w1, v1y *= w1, v2x *= w2, v2y *= w2, v3x *= w3, v3y *= w3;
    }
    // (vx + i vy) e^{-i phi_1i} = (vx c + vy s) + i (vy c - vx s).
    sx = v1x + (v2x * t.c12 + v2y * t.s12) + (v3x * t.c13 + v3y * t.s13);
    sy = v1y + (v2y * t.c12 - v2x * t.s12) + (v3y * t.c13 - v3x * t.s13);
  }
  return WrapOnce(Atan2(sy, sx) - ReduceTwoPi(phi1));
}

}  // namespace totalsim::localization::detail
