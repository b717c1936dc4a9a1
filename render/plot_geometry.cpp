#include "render/detail/plot_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace totalsim::render::detail {

/// The circle through three points; false if they are (nearly) collinear.
bool Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Eigen::Vector2d* centre, double* radius) {
  const Eigen::Vector2d ab = b - a;
  const Eigen::Vector2d ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double scale = ab.squaredNorm() + ac.squaredNorm();
  if (std::abs(d) <= 1e-9 * scale) return false;
  const Eigen::Vector2d o{(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm()) / d,
                          (ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d};
  *centre = a + o;
  *radius = o.norm();
  return true;
}

/// Robot body frame B to world.
Eigen::Vector2d ToWorld(const Pose2& X_WB, const Eigen::Vector2d& p_B) {
  const double c = std::cos(X_WB.theta);
  const double s = std::sin(X_WB.theta);
  return X_WB.p + Eigen::Vector2d(c * p_B.x() - s * p_B.y(), s * p_B.x() + c * p_B.y());
}

/// The largest of 1, 2, 5 times a power of ten not above limit.
double NiceLength(double limit) {
  const double p = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= limit) return m * p;
  }
  return p;
}

std::string FormatNumber(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {
    bool zero = s.find_first_not_of("-0.") == std::string::npos;
    if (zero) s.erase(0, 1);
  }
  // A typographic minus sign reads better than a hyphen in figures.
  if (!s.empty() && s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

/// "B<id>". (Built with insert: GCC 12 gives a false -Wrestrict on "B" + std::to_string.)
std::string BeaconLabel(int id) {
  std::string s = std::to_string(id);
  s.insert(0, 1, 'B');
  return s;
}

/// Cuts a path into the pieces between breaks (indices i where points[i-1] -> points[i] is
/// not joined). Out-of-range or repeated breaks are ignored.
std::vector<std::vector<Eigen::Vector2d>> SplitAt(const std::vector<Eigen::Vector2d>& points,
                                                  std::vector<std::size_t> breaks) {
  std::sort(breaks.begin(), breaks.end());
  std::vector<std::vector<Eigen::Vector2d>> pieces(1);
  std::size_t next = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool cut = false;
    while (next < breaks.size() && breaks[next] <= i) cut |= breaks[next++] == i;
    if (cut && i > 0 && !pieces.back().empty()) pieces.emplace_back();
    pieces.back().push_back(points[i]);
  }
  return pieces;
}

/// Clips the ray p + t dir, t in [t0, t1], to the box |x| <= half.x, |y| <= half.y (slab
/// method). False if no part of it is inside.
bool ClipToBox(const Eigen::Vector2d& p, const Eigen::Vector2d& dir, const Eigen::Vector2d& half,
               double* t0, double* t1) {
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dir[k]) < 1e-15) {
      if (std::abs(p[k]) > half[k]) return false;
      continue;
    }
    double ta = (-half[k] - p[k]) / dir[k];
    double tb = (half[k] - p[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
  }
  return *t1 > *t0;
}

/// The runs of consecutive points of a closed polygon that lie inside the box |x| <= half.x,
/// |y| <= half.y, each ending on the box edge where it leaves it.
std::vector<std::vector<Eigen::Vector2d>> InsideRuns(const std::vector<Eigen::Vector2d>& ring,
                                                     const Eigen::Vector2d& half) {
  auto inside = [&](const Eigen::Vector2d& q) {
    return std::abs(q.x()) <= half.x() && std::abs(q.y()) <= half.y();
  };
  const std::size_t n = ring.size();
  std::size_t start = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (!inside(ring[i])) {
      start = i;
      break;
    }
  }
  if (start == n) return {ring};  // wholly inside
  std::vector<std::vector<Eigen::Vector2d>> runs;
  std::vector<Eigen::Vector2d> run;
  for (std::size_t k = 1; k <= n; ++k) {
    const Eigen::Vector2d& prev = ring[(start + k - 1) % n];
    const Eigen::Vector2d& cur = ring[(start + k) % n];
    const Eigen::Vector2d d = cur - prev;
    double t0 = 0.0;
    double t1 = 1.0;
    if (!ClipToBox(prev, d, half, &t0, &t1)) {
      if (run.size() >= 2) runs.push_back(run);
      run.clear();
      continue;
    }
    if (run.empty()) run.push_back(prev + t0 * d);
    run.push_back(prev + t1 * d);
    if (t1 < 1.0) {
      if (run.size() >= 2) runs.push_back(run);
      run.clear();
    }
  }
  if (run.size() >= 2) runs.push_back(run);
  return runs;
}

}  // namespace totalsim::render::detail
