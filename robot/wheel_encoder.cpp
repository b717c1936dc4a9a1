#include "robot/wheel_encoder.hpp"

#include <cmath>
#include <stdexcept>

#include "core/geometry.hpp"

namespace totalsim::robot {

WheelEncoder::WheelEncoder(int ticks_per_rev, double tick_noise_std, std::uint64_t seed)
    : ticks_per_rev_(ticks_per_rev), tick_noise_std_(tick_noise_std), rng_(seed) {
  if (ticks_per_rev < 1) throw std::invalid_argument("WheelEncoder: ticks_per_rev must be >= 1");
  if (!(std::isfinite(tick_noise_std) && tick_noise_std >= 0.0)) {
    throw std::invalid_argument("WheelEncoder: tick_noise_std must be finite and >= 0");
  }
}

std::int64_t WheelEncoder::Quantize(double angle_rad, int ticks_per_rev) {
  if (!std::isfinite(angle_rad)) throw std::invalid_argument("WheelEncoder: non-finite angle");
  return static_cast<std::int64_t>(std::floor(angle_rad / kTwoPi * ticks_per_rev));
}

std::int64_t WheelEncoder::Read(double angle_rad) {
  if (!std::isfinite(angle_rad)) throw std::invalid_argument("WheelEncoder: non-finite angle");
  double ticks = angle_rad / kTwoPi * ticks_per_rev_;
  if (tick_noise_std_ > 0.0) ticks += tick_noise_std_ * normal_(rng_);
  return static_cast<std::int64_t>(std::floor(ticks));
}

double WheelEncoder::TicksToAngle(std::int64_t ticks) const {
  return static_cast<double>(ticks) * kTwoPi / ticks_per_rev_;
}

}  // namespace totalsim::robot
