#pragma once
/// CPU-side geometry of a frame (internal to the renderer): triangles with per-vertex colour,
/// in world metres (WorldMesh) or in target pixels (OverlayMesh).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "render/image.hpp"

namespace totalsim::render::detail {

/// A world vertex: position (m), normal, colour. 28 bytes, tightly packed.
struct WorldVertex {
  float x, y, z;
  float nx, ny, nz;
  std::uint8_t r, g, b, a;
};

/// An overlay vertex: pixel position (target pixels, y down), atlas texel coordinates (u < 0
/// for untextured), colour.
struct OverlayVertex {
  float x, y;
  float u, v;
  std::uint8_t r, g, b, a;
};

/// Triangles in the world frame. Flat shapes lie in a horizontal plane at height z.
class WorldMesh {
 public:
  std::vector<WorldVertex>& vertices() { return vertices_; }
  const std::vector<WorldVertex>& vertices() const { return vertices_; }
  void Clear() { vertices_.clear(); }
  /// Width (m) of the alpha ramp that flat shapes get along their outline: about one pixel
  /// gives analytic anti-aliasing without multisampling. 0 (the default) turns it off.
  void SetFringe(double width_m) { fringe_ = width_m; }
  double fringe() const { return fringe_; }

  /// A flat convex polygon (either orientation), with the fringe if one is set.
  void FlatConvex(const std::vector<Eigen::Vector2d>& polygon, double z, Rgba8 color);
  void Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                const Eigen::Vector3d& n, Rgba8 color);
  /// A convex quad a-b-c-d (counter-clockwise seen from the normal side).
  void Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
            const Eigen::Vector3d& d, const Eigen::Vector3d& n, Rgba8 color);
  /// A horizontal rectangle of the given size, centred at c and turned by yaw.
  void FlatRect(const Eigen::Vector2d& c, const Eigen::Vector2d& size, double yaw, double z,
                Rgba8 color);
  /// A horizontal disc.
  void FlatDisc(const Eigen::Vector2d& c, double radius, double z, int segments, Rgba8 color);
  /// A horizontal straight segment of the given width (butt ends).
  void FlatSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width, double z,
                   Rgba8 color);
  /// A thick polyline in a horizontal plane: one triangle strip with mitred joins (bevelled
  /// where a mitre would exceed twice the half-width), round caps when round_caps is set.
  void FlatPolyline(const std::vector<Eigen::Vector2d>& points, double width, double z, Rgba8 color,
                    bool closed = false, bool round_caps = true);
  /// The same, cut into dashes of dash metres separated by gap metres of arc length.
  void FlatDashedPolyline(const std::vector<Eigen::Vector2d>& points, double width, double z,
                          double dash, double gap, Rgba8 color, bool closed = false);
  /// An axis-aligned 'x' marker.
  void FlatCross(const Eigen::Vector2d& c, double size, double width, double z, Rgba8 color);
  /// A box standing on z0 (all six faces), turned by yaw about Z.
  void Box(const Eigen::Vector2d& c, double z0, const Eigen::Vector3d& size, double yaw,
           Rgba8 color);
  /// A closed cylinder between two points (side and both caps).
  void Cylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius, int segments,
                Rgba8 color);

 private:
  void Push(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Rgba8 color);
  std::vector<WorldVertex> vertices_;
  double fringe_ = 0.0;
};

/// Triangles in target pixels (x right, y down).
class OverlayMesh {
 public:
  std::vector<OverlayVertex>& vertices() { return vertices_; }
  const std::vector<OverlayVertex>& vertices() const { return vertices_; }
  void Clear() { vertices_.clear(); }

  void Rect(double x0, double y0, double x1, double y1, Rgba8 color);
  /// A straight segment of the given width (butt ends).
  void Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width, Rgba8 color);
  void Disc(const Eigen::Vector2d& c, double radius, int segments, Rgba8 color);
  /// A textured quad: pixel rectangle and atlas texel rectangle of the same size.
  void Glyph(double x0, double y0, double w, double h, double u0, double v0, Rgba8 color);

 private:
  void Push(double x, double y, double u, double v, Rgba8 color);
  std::vector<OverlayVertex> vertices_;
};

/// A sensible number of segments for a circle of this radius in pixels.
int CircleSegments(double radius_px);

}  // namespace totalsim::render::detail
