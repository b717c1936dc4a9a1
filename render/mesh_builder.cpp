#include "render/detail/mesh_builder.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/geometry.hpp"

namespace totalsim::render::detail {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

Eigen::Vector3d At(const Eigen::Vector2d& p, double z) { return {p.x(), p.y(), z}; }

Eigen::Vector2d Left(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

/// Drops consecutive points closer than eps (and the closing point if it repeats the first).
std::vector<Eigen::Vector2d> Simplified(const std::vector<Eigen::Vector2d>& points, double eps,
                                        bool closed) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    if (out.empty() || (p - out.back()).norm() > eps) out.push_back(p);
  }
  if (closed && out.size() > 2 && (out.front() - out.back()).norm() <= eps) out.pop_back();
  return out;
}

}  // namespace

int CircleSegments(double radius_px) {
  return std::clamp(static_cast<int>(std::ceil(kTwoPi * radius_px / 2.5)), 12, 160);
}

void WorldMesh::Push(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Rgba8 c) {
  vertices_.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z()), static_cast<float>(n.x()),
                       static_cast<float>(n.y()), static_cast<float>(n.z()), c.r, c.g, c.b, c.a});
}

void WorldMesh::FlatConvex(const std::vector<Eigen::Vector2d>& input, double z, Rgba8 color) {
  const std::size_t n = input.size();
  if (n < 3) return;
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = input[i];
    const Eigen::Vector2d& b = input[(i + 1) % n];
    area += a.x() * b.y() - a.y() * b.x();
  }
  std::vector<Eigen::Vector2d> p(input);
  if (area < 0.0) std::reverse(p.begin(), p.end());
  if (fringe_ <= 0.0) {
    for (std::size_t i = 1; i + 1 < n; ++i)
      Triangle(At(p[0], z), At(p[i], z), At(p[i + 1], z), kUp, color);
    return;
  }
  // Inner polygon half a fringe inside the outline, outer half a fringe outside; the ring
  // between them ramps alpha from the colour's to 0 (NanoVG-style edge anti-aliasing).
  std::vector<Eigen::Vector2d> inner(n);
  std::vector<Eigen::Vector2d> outer(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& prev = p[(i + n - 1) % n];
    const Eigen::Vector2d& next = p[(i + 1) % n];
    const Eigen::Vector2d n0 = -Left((p[i] - prev).normalized());  // outward normals (CCW)
    const Eigen::Vector2d n1 = -Left((next - p[i]).normalized());
    Eigen::Vector2d m = n0 + n1;
    const double len = m.norm();
    m = len > 1e-9 ? Eigen::Vector2d(m / len) : n1;
    const double scale = std::min(4.0, 1.0 / std::max(0.25, m.dot(n1)));
    inner[i] = p[i] - m * (scale * fringe_ / 2.0);
    outer[i] = p[i] + m * (scale * fringe_ / 2.0);
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    Triangle(At(inner[0], z), At(inner[i], z), At(inner[i + 1], z), kUp, color);
  }
  Rgba8 clear = color;
  clear.a = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    Push(At(inner[i], z), kUp, color);
    Push(At(outer[i], z), kUp, clear);
    Push(At(outer[j], z), kUp, clear);
    Push(At(inner[i], z), kUp, color);
    Push(At(outer[j], z), kUp, clear);
    Push(At(inner[j], z), kUp, color);
  }
}

void WorldMesh::Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& n, Rgba8 color) {
  Push(a, n, color);
  Push(b, n, color);
  Push(c, n, color);
}

void WorldMesh::Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d, const Eigen::Vector3d& n, Rgba8 color) {
  Triangle(a, b, c, n, color);
  Triangle(a, c, d, n, color);
}

void WorldMesh::FlatRect(const Eigen::Vector2d& c, const Eigen::Vector2d& size, double yaw,
                         double z, Rgba8 color) {
  const Eigen::Vector2d ex = Eigen::Vector2d(std::cos(yaw), std::sin(yaw)) * (size.x() / 2.0);
  const Eigen::Vector2d ey = Left(ex.normalized()) * (size.y() / 2.0);
  FlatConvex({c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey}, z, color);
}

void WorldMesh::FlatDisc(const Eigen::Vector2d& c, double radius, double z, int segments,
                         Rgba8 color) {
  std::vector<Eigen::Vector2d> polygon(static_cast<std::size_t>(segments));
  for (int i = 0; i < segments; ++i) {
    const double a = kTwoPi * i / segments;
    polygon[static_cast<std::size_t>(i)] = c + radius * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  FlatConvex(polygon, z, color);
}

void WorldMesh::FlatSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
                            double z, Rgba8 color) {
  const Eigen::Vector2d d = b - a;
  if (d.norm() <= 0.0) return;
  const Eigen::Vector2d n = Left(d.normalized()) * (width / 2.0);
  FlatConvex({a - n, b - n, b + n, a + n}, z, color);
}

void WorldMesh::FlatPolyline(const std::vector<Eigen::Vector2d>& input, double width, double z,
                             Rgba8 color, bool closed, bool round_caps) {
  const double hw = width / 2.0;
  const std::vector<Eigen::Vector2d> p = Simplified(input, width * 1e-3, closed);
  const std::size_t n = p.size();
  if (n < 2) {
    if (n == 1 && round_caps) FlatDisc(p[0], hw, z, 16, color);
    return;
  }
  const std::size_t segments = closed ? n : n - 1;
  const int cap_segments = 16;
  // Left normal of segment i (from p[i] to p[i+1]).
  auto normal = [&](std::size_t i) { return Left((p[(i + 1) % n] - p[i]).normalized()); };
  // Offset of the strip at vertex i, seen from segment seg; a join is mitred unless the mitre
  // would be longer than 2 * hw, in which case both segments end square and a disc fills in.
  auto offset = [&](std::size_t i, std::size_t seg, bool* round_join) {
    const bool has_prev = closed || i > 0;
    const bool has_next = closed || i + 1 < n;
    if (!has_prev || !has_next) return Eigen::Vector2d(normal(seg) * hw);
    const Eigen::Vector2d n0 = normal((i + n - 1) % n);
    const Eigen::Vector2d n1 = normal(i % n);
    const Eigen::Vector2d m = n0 + n1;
    const double cos_half = m.norm() / 2.0;
    if (cos_half < 0.5) {
      *round_join = true;
      return Eigen::Vector2d(normal(seg) * hw);
    }
    return Eigen::Vector2d(m.normalized() * (hw / cos_half));
  };
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t i0 = s;
    const std::size_t i1 = (s + 1) % n;
    bool round0 = false;
    bool round1 = false;
    const Eigen::Vector2d o0 = offset(i0, s, &round0);
    const Eigen::Vector2d o1 = offset(i1, s, &round1);
    if (fringe_ <= 0.0) {
      Quad(At(p[i0] - o0, z), At(p[i1] - o1, z), At(p[i1] + o1, z), At(p[i0] + o0, z), kUp, color);
    } else {
      // Interior half a fringe narrower, and a fringe strip along each side only: the
      // segments of the strip abut without seams.
      const double in = std::max(0.0, hw - fringe_ / 2.0) / hw;
      const double out = (hw + fringe_ / 2.0) / hw;
      Quad(At(p[i0] - o0 * in, z), At(p[i1] - o1 * in, z), At(p[i1] + o1 * in, z),
           At(p[i0] + o0 * in, z), kUp, color);
      Rgba8 clear = color;
      clear.a = 0;
      for (double side : {-1.0, 1.0}) {
        Push(At(p[i0] + side * o0 * in, z), kUp, color);
        Push(At(p[i1] + side * o1 * in, z), kUp, color);
        Push(At(p[i1] + side * o1 * out, z), kUp, clear);
        Push(At(p[i0] + side * o0 * in, z), kUp, color);
        Push(At(p[i1] + side * o1 * out, z), kUp, clear);
        Push(At(p[i0] + side * o0 * out, z), kUp, clear);
      }
    }
    if (round1) FlatDisc(p[i1], hw, z, cap_segments, color);
  }
  if (!closed && round_caps) {
    FlatDisc(p.front(), hw, z, cap_segments, color);
    FlatDisc(p.back(), hw, z, cap_segments, color);
  }
}

void WorldMesh::FlatDashedPolyline(const std::vector<Eigen::Vector2d>& input, double width,
                                   double z, double dash, double gap, Rgba8 color, bool closed) {
  std::vector<Eigen::Vector2d> p = Simplified(input, width * 1e-3, closed);
  if (p.size() < 2) return;
  if (closed) p.push_back(p.front());
  const double period = dash + gap;
  double s = 0.0;  // arc length at p[i]
  std::vector<Eigen::Vector2d> piece;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d d = p[i + 1] - p[i];
    const double len = d.norm();
    double t = 0.0;  // distance along this segment
    while (t < len) {
      const double phase = std::fmod(s + t, period);
      const bool on = phase < dash;
      const double step = std::min(len - t, on ? dash - phase : period - phase);
      const Eigen::Vector2d a = p[i] + d * (t / len);
      const Eigen::Vector2d b = p[i] + d * ((t + step) / len);
      if (on) {
        if (piece.empty()) piece.push_back(a);
        piece.push_back(b);
      } else if (!piece.empty()) {
        FlatPolyline(piece, width, z, color, false, false);
        piece.clear();
      }
      t += std::max(step, 1e-12);
    }
    s += len;
  }
  if (!piece.empty()) FlatPolyline(piece, width, z, color, false, false);
}

void WorldMesh::FlatCross(const Eigen::Vector2d& c, double size, double width, double z,
                          Rgba8 color) {
  const double h = size / 2.0;
  FlatSegment(c + Eigen::Vector2d(-h, -h), c + Eigen::Vector2d(h, h), width, z, color);
  FlatSegment(c + Eigen::Vector2d(-h, h), c + Eigen::Vector2d(h, -h), width, z, color);
}

void WorldMesh::Box(const Eigen::Vector2d& c, double z0, const Eigen::Vector3d& size, double yaw,
                    Rgba8 color) {
  const Eigen::Vector2d ux(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d uy = Left(ux);
  const Eigen::Vector2d ex = ux * (size.x() / 2.0);
  const Eigen::Vector2d ey = uy * (size.y() / 2.0);
  const double z1 = z0 + size.z();
  const Eigen::Vector2d q[4] = {c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey};
  Quad(At(q[0], z1), At(q[1], z1), At(q[2], z1), At(q[3], z1), kUp, color);
  Quad(At(q[3], z0), At(q[2], z0), At(q[1], z0), At(q[0], z0), -kUp, color);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& a = q[k];
    const Eigen::Vector2d& b = q[(k + 1) % 4];
    const Eigen::Vector2d out = -Left((b - a).normalized());
    Quad(At(a, z0), At(b, z0), At(b, z1), At(a, z1), At(out, 0.0), color);
  }
}

void WorldMesh::Cylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                         int segments, Rgba8 color) {
  const Eigen::Vector3d axis = (p1 - p0).normalized();
  const Eigen::Vector3d helper =
      std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  const Eigen::Vector3d v = axis.cross(u);
  for (int i = 0; i < segments; ++i) {
    const double a0 = kTwoPi * i / segments;
    const double a1 = kTwoPi * (i + 1) / segments;
    const Eigen::Vector3d r0 = u * std::cos(a0) + v * std::sin(a0);
    const Eigen::Vector3d r1 = u * std::cos(a1) + v * std::sin(a1);
    // Smooth side: per-vertex radial normals.
    Push(p0 + radius * r0, r0, color);
    Push(p0 + radius * r1, r1, color);
    Push(p1 + radius * r1, r1, color);
    Push(p0 + radius * r0, r0, color);
    Push(p1 + radius * r1, r1, color);
    Push(p1 + radius * r0, r0, color);
    Triangle(p1, p1 + radius * r0, p1 + radius * r1, axis, color);
    Triangle(p0, p0 + radius * r1, p0 + radius * r0, -axis, color);
  }
}

void OverlayMesh::Push(double x, double y, double u, double v, Rgba8 c) {
  vertices_.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(u),
                       static_cast<float>(v), c.r, c.g, c.b, c.a});
}

void OverlayMesh::Rect(double x0, double y0, double x1, double y1, Rgba8 color) {
  Push(x0, y0, -1, -1, color);
  Push(x1, y0, -1, -1, color);
  Push(x1, y1, -1, -1, color);
  Push(x0, y0, -1, -1, color);
  Push(x1, y1, -1, -1, color);
  Push(x0, y1, -1, -1, color);
}

void OverlayMesh::Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
                          Rgba8 color) {
  const Eigen::Vector2d d = b - a;
  if (d.norm() <= 0.0) return;
  const Eigen::Vector2d n = Left(d.normalized()) * (width / 2.0);
  const Eigen::Vector2d q[4] = {a - n, b - n, b + n, a + n};
  for (int k : {0, 1, 2, 0, 2, 3}) Push(q[k].x(), q[k].y(), -1, -1, color);
}

void OverlayMesh::Disc(const Eigen::Vector2d& c, double radius, int segments, Rgba8 color) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = kTwoPi * i / segments;
    const double a1 = kTwoPi * (i + 1) / segments;
    Push(c.x(), c.y(), -1, -1, color);
    Push(c.x() + radius * std::cos(a0), c.y() + radius * std::sin(a0), -1, -1, color);
    Push(c.x() + radius * std::cos(a1), c.y() + radius * std::sin(a1), -1, -1, color);
  }
}

void OverlayMesh::Glyph(double x0, double y0, double w, double h, double u0, double v0,
                        Rgba8 color) {
  Push(x0, y0, u0, v0, color);
  Push(x0 + w, y0, u0 + w, v0, color);
  Push(x0 + w, y0 + h, u0 + w, v0 + h, color);
  Push(x0, y0, u0, v0, color);
  Push(x0 + w, y0 + h, u0 + w, v0 + h, color);
  Push(x0, y0 + h, u0, v0 + h, color);
}

}  // namespace totalsim::render::detail
