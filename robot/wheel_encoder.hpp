#pragma once
/// A quadrature wheel encoder: integer tick counts from the unwrapped wheel angle.

#include <cstdint>
#include <random>

namespace totalsim::robot {

/// Reads ticks = floor(angle / (2 pi) * ticks_per_rev + e), e ~ N(0, tick_noise_std^2) drawn
/// afresh for every reading (e = 0 when the std is 0, giving the exact quantization).
///
/// Rounding: floor, i.e. towards -infinity, so the count changes exactly when the wheel crosses a
/// tick edge in either direction (0 for [0, 1) tick, -1 for [-1, 0) tick).
///
/// Noise: each reading has its own independent error; it does not accumulate into the counter.
/// A consumer that differences consecutive readings therefore sees errors that telescope: the
/// total travel between two readings is off by at most the error of those two readings, not a
/// random walk (position still random-walks a little through the heading it integrates).
class WheelEncoder {
 public:
  /// Throws std::invalid_argument if ticks_per_rev < 1 or tick_noise_std is negative or not
  /// finite. The noise stream is std::mt19937_64 seeded with seed.
  WheelEncoder(int ticks_per_rev, double tick_noise_std, std::uint64_t seed);

  /// Noiseless quantization of an unwrapped angle (rad). Non-finite angles throw.
  static std::int64_t Quantize(double angle_rad, int ticks_per_rev);

  /// A reading at the given unwrapped wheel angle (rad), with noise if configured.
  std::int64_t Read(double angle_rad);

  /// Wheel angle (rad) corresponding to a tick count: ticks * 2 pi / ticks_per_rev.
  double TicksToAngle(std::int64_t ticks) const;

  int ticks_per_rev() const { return ticks_per_rev_; }

 private:
  int ticks_per_rev_;
  double tick_noise_std_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace totalsim::robot
