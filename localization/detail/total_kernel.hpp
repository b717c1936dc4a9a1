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
  /// The position times D: (x, y) = (kx, ky) / d. The heading works from these, so that it does
  /// not wait for the division by D.
  double kx, ky, d;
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

/// ComputeTrig with both SinCos evaluations in one SinCos2 (the scalar solver; the batch loop
/// vectorizes ComputeTrig across elements instead). The same numbers bit for bit.
[[gnu::always_inline]] inline BearingTrig ComputeTrigPaired(double phi1, double phi2, double phi3) {
  const SinCos2Result t = SinCos2(Double2{phi2 - phi1, phi3 - phi2});
  const double s12 = t.sin[0], c12 = t.cos[0], s23 = t.sin[1], c23 = t.cos[1];
  return {s12, c12, s23, c23, s12 * c23 + c12 * s23, c12 * c23 - s12 * s23};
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

/// The rounding bound of D, err in `|D| <= kDegenerateTol * err` (see kDegenerateTol), from the
/// |cot| values and the factors (u, v) of D. `swapped` when D pivots on P (|T23| the largest).
[[gnu::always_inline]] inline double DRoundingBound(const BeaconFrame& f, double at12, double at23,
                                                    double at31, bool swapped, double ux, double uy,
                                                    double vx, double vy) {
  // Magnitudes of the terms forming a, b, c, d, e, g: the scale of their rounding errors.
  const double mx12 = f.ax1 + at12 * f.ay1;
  const double my12 = f.ay1 + at12 * f.ax1;
  const double mx23 = f.ax3 + at23 * f.ay3;
  const double my23 = f.ay3 + at23 * f.ax3;
  const double mx31 = f.ax1p3 + at31 * f.ay3m1;
  const double my31 = f.ay1p3 + at31 * f.ax3m1;
  const double mux = swapped ? mx31 + mx12 : mx12 + mx23;
  const double muy = swapped ? my31 + my12 : my12 + my23;
  const double mvx = swapped ? mx12 + mx23 : mx23 + mx31;
  const double mvy = swapped ? my12 + my23 : my23 + my31;
  return mux * Abs(vy) + mvy * Abs(ux) + muy * Abs(vx) + mvx * Abs(uy);
}

/// Which caller the kernel functions are compiled for. Both compute the same numbers and take
/// the same decisions; they differ in how.
enum class KernelPath : std::uint8_t {
  /// One element of the batch loop, which GCC vectorizes across elements: straight-line code on
  /// doubles, every select a select, the exact rounding bound of D on every element.
  kBatchLane,
  /// TotalSolver::Solve, one pose, where latency and mispredicted branches count. Selects on
  /// data-dependent conditions go through Double2 (compare-and-blend: on doubles GCC emits a
  /// branch, mispredicted about a third of the time on random poses). The degeneracy test first
  /// tries the cheap bound BeaconFrame::d_bound_scale * (1 + |T12| + |T23| + |T31|)^2, at least
  /// twice kDegenerateTol * DRoundingBound: when |D| exceeds it the exact test passes too, and
  /// only otherwise (near the critic circle, or |cot| ~ 1e12) DRoundingBound decides, in a branch
  /// almost never taken. Same decision as kBatchLane.
  kScalar,
};

/// Algorithm 1, steps 2-6, from the sines and cosines of the bearing differences. With kClamp,
/// every cot is clamped to +/-cot_clamp (paper III-E, first strategy); without, cot_clamp is not
/// read.
template <bool kClamp, KernelPath kPath>
[[gnu::always_inline]] inline LaneResult Algorithm1(const BeaconFrame& f, const BearingTrig& t,
                                                    double cot_clamp) {
  // Step 2: T12, T23, and T31 = cot(phi_31) = cot(-phi_13). By eq. (14) T31 = (1 - T12 T23) /
  // (T12 + T23); taking it from the sine and cosine of phi_13 (already known from the addition
  // formulas) is the same number without a division that waits for the other two.
  double t12 = t.c12 / t.s12;
  double t23 = t.c23 / t.s23;
  double t31 = t.c13 / -t.s13;
  if constexpr (kClamp) {
    t12 = Clamp(t12, cot_clamp);
    t23 = Clamp(t23, cot_clamp);
    t31 = Clamp(t31, cot_clamp);
  }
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
  const double at12 = Abs(t12), at23 = Abs(t23), at31 = Abs(t31);
  const double t23_excess = at23 - Max(at12, at31);
  const bool swapped = t23_excess > 0;
  // D = ux vy - uy vx with (u, v) = (P - Q, Q - S), or (S - P, P - Q) when |T23| is the largest.
  double ux, uy, vx, vy;
  if constexpr (kPath == KernelPath::kBatchLane) {
    ux = swapped ? e : a;
    uy = swapped ? g : b;
    vx = swapped ? a : c;
    vy = swapped ? b : d;
  } else {
    const Int2 m = Splat<Double2>(t23_excess) > 0.0;
    const Double2 u = Select(m, Double2{e, g}, Double2{a, b});
    const Double2 v = Select(m, Double2{a, b}, Double2{c, d});
    ux = u[0], uy = u[1], vx = v[0], vy = v[1];
  }
  const double dd = ux * vy - uy * vx;
  const double abs_d = Abs(dd);
  double code;
  if constexpr (kPath == KernelPath::kBatchLane) {
    const double err = DRoundingBound(f, at12, at23, at31, swapped, ux, uy, vx, vy);
    code = abs_d > kDegenerateTol * err ? kCodeOk : kCodeDegenerate;
  } else {
    const double one_plus = 1.0 + ((at12 + at23) + at31);
    code = kCodeOk;
    if (__builtin_expect(!(abs_d > f.d_bound_scale * one_plus * one_plus), 0)) {
      const double err = DRoundingBound(f, at12, at23, at31, swapped, ux, uy, vx, vy);
      code = abs_d > kDegenerateTol * err ? kCodeOk : kCodeDegenerate;
    }
  }
  // Step 6, with one division for both the position and 1/|D|.
  const double kx = k31 * b;
  const double ky = -(k31 * a);
  const double inv_d = 1.0 / dd;
  return {kx * inv_d, ky * inv_d, f.inv_scale2 * Abs(inv_d), code, kx, ky, dd};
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
///
/// kFirstBeacon and kDistanceWeightedMean take the position as (kx, ky) / d (LaneResult) and sum
/// d v_i instead of v_i, whose argument differs by pi when d < 0 (corrected by a sign flip):
///   d sum_i v_i e^{-i phi_1i} = d (B1 + B3 e^{-i phi_13}) - (kx + i ky) (1 + e^{-i phi_12} +
///   e^{-i phi_13}),
/// so that the heading waits for d, not for 1/d. kCircularMean normalises each v_i and takes the
/// position itself.
template <HeadingMode kMode, KernelPath kPath = KernelPath::kBatchLane>
[[gnu::always_inline]] inline double Heading(const BeaconFrame& f, const LaneResult& lane,
                                             double phi1, const BearingTrig& t) {
  if constexpr (kMode != HeadingMode::kCircularMean) {
    const double d = lane.d;
    double sx, sy;
    if constexpr (kMode == HeadingMode::kFirstBeacon) {
      sx = d * f.x1 - lane.kx;
      sy = d * f.y1 - lane.ky;
    } else {
      // Terms free of the position first: they are ready long before d.
      const double bx = f.x1 + (f.x3 * t.c13 + f.y3 * t.s13);
      const double by = f.y1 + (f.y3 * t.c13 - f.x3 * t.s13);
      const double cs = (1.0 + t.c12) + t.c13;
      const double sn = t.s12 + t.s13;
      sx = d * bx - (lane.kx * cs + lane.ky * sn);
      sy = d * by - (lane.ky * cs - lane.kx * sn);
    }
    if constexpr (kPath == KernelPath::kBatchLane) {
      sx = d < 0.0 ? -sx : sx;
      sy = d < 0.0 ? -sy : sy;
      return WrapOnce(Atan2(sy, sx) - ReduceTwoPi(phi1));
    } else {
      // Lane 0 is the heading; lane 1 (atan2(sx, sy)) comes for free and is dropped.
      const Int2 negative = Splat<Double2>(d) < 0.0;
      const Double2 y2 = {sy, sx}, x2 = {sx, sy};
      const Double2 y = Select(negative, -y2, y2), x = Select(negative, -x2, x2);
      return WrapOnce(Atan2<Double2, true>(y, x) - Splat<Double2>(ReduceTwoPi(phi1)))[0];
    }
  } else {
    const double x = lane.x, y = lane.y;
    double v1x = f.x1 - x, v1y = f.y1 - y;
    double v2x = -x, v2y = -y;
    double v3x = f.x3 - x, v3y = f.y3 - y;
    const double n1 = v1x * v1x + v1y * v1y;
    const double n2 = v2x * v2x + v2y * v2y;
    const double n3 = v3x * v3x + v3y * v3y;
    // A robot standing on (within 1e-150 scaled units of) a beacon gets weight 0 for it.
    const double w1 = InvSqrt(n1);
    const double w2 = InvSqrt(n2);
    const double w3 = InvSqrt(n3);
    v1x *= w1, v1y *= w1, v2x *= w2, v2y *= w2, v3x *= w3, v3y *= w3;
    // (vx + i vy) e^{-i phi_1i} = (vx c + vy s) + i (vy c - vx s).
    const double sx = v1x + (v2x * t.c12 + v2y * t.s12) + (v3x * t.c13 + v3y * t.s13);
    const double sy = v1y + (v2y * t.c12 - v2x * t.s12) + (v3y * t.c13 - v3x * t.s13);
    return WrapOnce(Atan2(sy, sx) - ReduceTwoPi(phi1));
  }
}

}  // namespace totalsim::localization::detail
