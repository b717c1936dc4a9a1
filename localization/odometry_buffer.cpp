#include "localization/odometry_buffer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace totalsim::localization {

OdometryBuffer::OdometryBuffer(std::size_t capacity) {
  if (capacity < 2) throw std::invalid_argument("OdometryBuffer: capacity must be >= 2");
  ring_.resize(capacity);
}

bool OdometryBuffer::Push(double t_s, const Pose2& X_OB) {
  if (!std::isfinite(t_s) || !X_OB.p.allFinite() || !std::isfinite(X_OB.theta)) return false;
  if (size_ > 0) {
    const double newest = newest_t_s();
    if (t_s < newest) return false;
    if (t_s == newest) {
      ring_[(head_ + size_ - 1) % ring_.size()] = {t_s, X_OB};
      return true;
    }
  }
  if (size_ < ring_.size()) {
    ring_[(head_ + size_) % ring_.size()] = {t_s, X_OB};
    ++size_;
  } else {
    ring_[head_] = {t_s, X_OB};
    head_ = (head_ + 1) % ring_.size();
  }
  return true;
}

double OdometryBuffer::oldest_t_s() const {
  return size_ == 0 ? std::numeric_limits<double>::quiet_NaN() : Get(0).t_s;
}

double OdometryBuffer::newest_t_s() const {
  return size_ == 0 ? std::numeric_limits<double>::quiet_NaN() : Get(size_ - 1).t_s;
}

std::optional<Pose2> OdometryBuffer::At(double t_s) const {
  if (size_ == 0 || !std::isfinite(t_s) || t_s < Get(0).t_s) return std::nullopt;
  if (t_s >= Get(size_ - 1).t_s) return Get(size_ - 1).X_OB;
  // Binary search for the first sample later than t_s; it exists and is not the oldest.
  std::size_t lo = 0;
  std::size_t hi = size_ - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (Get(mid).t_s > t_s) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  const Sample& a = Get(lo - 1);
  const Sample& b = Get(lo);
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  return Pose2{a.X_OB.p + u * (b.X_OB.p - a.X_OB.p),
               WrapToPi(a.X_OB.theta + u * WrapToPi(b.X_OB.theta - a.X_OB.theta))};
}

}  // namespace totalsim::localization
