#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

// For the kernels below and the inline math they use (so that it can be inlined into them):
// without -ftrapping-math GCC may execute both sides of a select (it will not otherwise
// speculate a division or an ordered comparison, and leaves branches that stop vectorization);
// without -fmath-errno sqrt is the bare instruction. Unlike -ffast-math, neither assumes NaN or
// infinity away: the IsFinite checks keep their meaning and every result is the same double.
// Clang ignores the pragma (and warns); its defaults already let it if-convert these selects.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math", "no-math-errno")
#endif

#include "localization/detail/total_kernel.hpp"
#include "localization/total.hpp"

namespace totalsim::localization {
namespace {

using detail::HeadingMode;

/// Elements per block: the kernel writes a block's codes to a stack buffer, then a scalar pass
/// turns them into statuses and recomputes the special elements with Solve().
constexpr std::size_t kBlock = 512;

/// The loop-invariant inputs of the kernel.
struct KernelParams {
  detail::BeaconFrame frame;
  double sign;       ///< -1 for a clockwise sensor
  double cot_clamp;  ///< +inf under kExactLimit
  bool exact_limit;
};

/// The branch-free loop: Algorithm 1 and the heading on every element, with selects instead of
/// branches. Elements that need Algorithm 2, a libm fallback or an invalid-input status are only
/// marked kCodeSpecial here. The arrays are separate __restrict parameters (not members of a
/// struct, nor __restrict locals): GCC then knows that the stores cannot alias the loads and
/// vectorizes the loop without a runtime alias check.
template <HeadingMode kMode>
[[gnu::always_inline]] inline void KernelLoop(
    const KernelParams& params, const double* __restrict phi1, const double* __restrict phi2,
    const double* __restrict phi3, double* __restrict out_x, double* __restrict out_y,
    double* __restrict out_theta, double* __restrict out_inv, double* __restrict out_code,
    std::size_t n) {
  const detail::BeaconFrame f = params.frame;
  const double sign = params.sign;
  const double clamp = params.cot_clamp;
  const double inv_clamp = 1.0 / params.cot_clamp;
  // Gates as doubles rather than bools: every test below is one comparison feeding one select
  // of doubles, so the loop has a single element width (bool logic brought in byte vectors and
  // defeated the vectorizer). tau * line_gate < 0 disables the beacon-line test under the clamp;
  // a clamp gate of 0 disables the clamped-cot count under the exact limit.
  const double line_gate = params.exact_limit ? 1.0 : -1.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double clamp_gate = params.exact_limit ? 0.0 : 1.0;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kHalfRange = 0.5 * detail::kMaxSinCosArg;
  constexpr double kSpecial = detail::kCodeSpecial;
  for (std::size_t i = 0; i < n; ++i) {
    const double p1 = sign * phi1[i];
    const double p2 = sign * phi2[i];
    const double p3 = sign * phi3[i];
    const detail::BearingTrig t = detail::ComputeTrig(p1, p2, p3);
    const double tau = detail::LineThreshold(p1, p2, p3);
    const detail::LaneResult lane =
        detail::Algorithm1<true, detail::KernelPath::kBatchLane>(f, t, clamp);
    const double theta = detail::Heading<kMode>(f, lane, p1, t);
    const double x = f.b2x + f.scale * lane.x;
    const double y = f.b2y + f.scale * lane.y;

    double code = lane.code;
    // Out of the polynomial range, NaN or infinite bearings (comparisons with NaN are false).
    code = detail::Abs(p1) <= kHalfRange ? code : kSpecial;
    code = detail::Abs(p2) <= kHalfRange ? code : kSpecial;
    code = detail::Abs(p3) <= kHalfRange ? code : kSpecial;
    // Exact limit: a bearing difference at 0 or pi goes to Algorithm 2.
    const double as12 = detail::Abs(t.s12);
    const double as23 = detail::Abs(t.s23);
    const double as13 = detail::Abs(t.s13);
    const double tau_line = tau * line_gate;
    code = as12 <= tau_line ? kSpecial : code;
    code = as23 <= tau_line ? kSpecial : code;
    code = as13 <= tau_line ? kSpecial : code;
    // Clamp: two or more cots saturated, Solve calls it degenerate (at a beacon, or on the
    // line of collinear beacons).
    const double m12 = detail::Max(tau, detail::Abs(t.c12) * inv_clamp);
    const double m23 = detail::Max(tau, detail::Abs(t.c23) * inv_clamp);
    const double m13 = detail::Max(tau, detail::Abs(t.c13) * inv_clamp);
    const double clamped =
        (as12 <= m12 ? 1.0 : 0.0) + (as23 <= m23 ? 1.0 : 0.0) + (as13 <= m13 ? 1.0 : 0.0);
    code = clamped * clamp_gate >= 2.0 ? kSpecial : code;
    // A non-finite result with status ok goes to Solve's safety net.
    const double sum = ((x + y) + theta) + lane.inv_abs_d;
    code = (code == detail::kCodeOk && !detail::IsFinite(sum)) ? kSpecial : code;

    const bool good = code == detail::kCodeOk;
    out_x[i] = good ? x : kNaN;
    out_y[i] = good ? y : kNaN;
    out_theta[i] = good ? theta : kNaN;
    out_inv[i] = good ? lane.inv_abs_d : kInf;
    out_code[i] = code;
  }
}

// One binary for every x86-64: the loader picks the widest clone the CPU supports. The clones are
// the same micro-architecture levels as Solve's (x86-64-v3 and default), plus v4, all with FMA
// exactly when Solve's clone has it: the contraction of a * b + c into one rounding then agrees,
// and so do the two paths' numbers (a plain "avx2" clone has no FMA while Solve's v3 has).
#define TOTALSIM_BATCH_KERNEL(name, mode)                                                       \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void name(      \
      const KernelParams& params, const double* __restrict phi1, const double* __restrict phi2, \
      const double* __restrict phi3, double* __restrict x, double* __restrict y,                \
      double* __restrict theta, double* __restrict inv_abs_d, double* __restrict code,          \
      std::size_t n) {                                                                          \
    KernelLoop<mode>(params, phi1, phi2, phi3, x, y, theta, inv_abs_d, code, n);                \
  }
TOTALSIM_BATCH_KERNEL(KernelFirstBeacon, HeadingMode::kFirstBeacon)
TOTALSIM_BATCH_KERNEL(KernelCircularMean, HeadingMode::kCircularMean)
TOTALSIM_BATCH_KERNEL(KernelDistanceWeighted, HeadingMode::kDistanceWeightedMean)
#undef TOTALSIM_BATCH_KERNEL

using Kernel = void (*)(const KernelParams&, const double*, const double*, const double*, double*,
                        double*, double*, double*, double*, std::size_t);

}  // namespace

void TotalSolver::SolveBatch(const BearingBatch& bearings, const PoseBatch& poses) const {
  const std::size_t n = bearings.phi1.size();
  if (bearings.phi2.size() != n || bearings.phi3.size() != n || poses.x.size() != n ||
      poses.y.size() != n || poses.theta.size() != n || poses.inv_abs_d.size() != n ||
      poses.status.size() != n) {
    throw std::invalid_argument("TotalSolver::SolveBatch: every span must have the size of phi1 (" +
                                std::to_string(n) + ")");
  }
  auto store = [&](std::size_t i, const TriangulationResult& r) {
    poses.x[i] = r.p_WB.x();
    poses.y[i] = r.p_WB.y();
    poses.theta[i] = r.theta_WB;
    poses.inv_abs_d[i] = r.inv_abs_d;
    poses.status[i] = r.status;
  };
  if (!beacons_valid_) {
    for (std::size_t i = 0; i < n; ++i) store(i, TriangulationResult{});
    return;
  }
  Kernel kernel = &KernelFirstBeacon;
  if (options_.heading == HeadingEstimator::kCircularMean) kernel = &KernelCircularMean;
  if (options_.heading == HeadingEstimator::kDistanceWeightedMean) kernel = &KernelDistanceWeighted;
  const bool exact = options_.singularity == SingularityStrategy::kExactLimit;
  const KernelParams params{frame_, options_.rotation == RotationDirection::kClockwise ? -1.0 : 1.0,
                            exact ? std::numeric_limits<double>::infinity() : options_.cot_clamp,
                            exact};

  double code[kBlock];
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t count = std::min(kBlock, n - begin);
    kernel(params, bearings.phi1.data() + begin, bearings.phi2.data() + begin,
           bearings.phi3.data() + begin, poses.x.data() + begin, poses.y.data() + begin,
           poses.theta.data() + begin, poses.inv_abs_d.data() + begin, code, count);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = begin + k;
      if (code[k] == detail::kCodeOk) {
        poses.status[i] = TriangulationStatus::kOk;
      } else if (code[k] == detail::kCodeDegenerate) {
        poses.status[i] = TriangulationStatus::kDegenerate;
      } else {
        store(i, Solve({bearings.phi1[i], bearings.phi2[i], bearings.phi3[i]}));
      }
    }
  }
}

}  // namespace totalsim::localization
