#pragma once
/// The localizer's odometry history: recent X_OB(t) for bringing bearings measured during a
/// sensor turn to a common time. Pure math on Eigen; SI units.

#include <cstddef>
#include <optional>
#include <vector>

#include "core/geometry.hpp"

namespace totalsim::localization {

/// Recent odometry poses X_OB(t), a bounded ring buffer with linear interpolation in time.
class OdometryBuffer {
 public:
  /// Throws std::invalid_argument when capacity < 2.
  explicit OdometryBuffer(std::size_t capacity);

  /// Appends a sample; the oldest one is dropped when full. Returns false (and ignores the
  /// sample) when a number is not finite or t_s is earlier than the newest sample; a sample
  /// at the same time as the newest replaces it.
  bool Push(double t_s, const Pose2& X_OB);

  /// X_OB at t_s: linear interpolation of position and (shortest-arc) heading between the
  /// bracketing samples; the newest sample when t_s is later than it (no extrapolation).
  /// nullopt when the buffer is empty or t_s is earlier than the oldest sample.
  std::optional<Pose2> At(double t_s) const;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return ring_.size(); }
  bool empty() const { return size_ == 0; }
  /// Time of the oldest / newest sample (s); NaN when empty.
  double oldest_t_s() const;
  double newest_t_s() const;

 private:
  struct Sample {
    double t_s = 0.0;
    Pose2 X_OB;
  };
  const Sample& Get(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  std::vector<Sample> ring_;
  std::size_t head_ = 0;  // index of the oldest sample
  std::size_t size_ = 0;
};

}  // namespace totalsim::localization
