#pragma once
/// Where things land in the picture: the page layout (plot area and side panel) and the camera
/// of the plot area. Exposed so that callers and tests can find the pixel of a world point.

#include <Eigen/Core>

#include "render/scene.hpp"

namespace totalsim::render {

/// An axis-aligned rectangle in output pixels, origin at the top-left corner of the image.
struct PixelRect {
  double x = 0.0;  ///< left edge (px)
  double y = 0.0;  ///< top edge (px)
  double w = 0.0;  ///< (px)
  double h = 0.0;  ///< (px)
};

/// The page: the plot area (the camera's viewport) and the side panel (empty if there is none).
struct Layout {
  PixelRect plot;
  PixelRect panel;
  double ui_px = 1.0;  ///< size of one layout unit in output pixels (grows with the image height)
};

/// Splits the picture into plot area and side panel.
Layout ComputeLayout(const RenderOptions& options);

/// The camera of the plot area: OpenGL conventions (right-handed, clip space y up), world
/// frame W in metres.
struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        ///< world W -> eye
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  ///< eye -> clip
  PixelRect viewport;                                        ///< the plot area, in output pixels
  double pixels_per_metre = 0;  ///< top view: output pixels per metre; perspective: 0
  Eigen::Vector3d eye_W = Eigen::Vector3d::Zero();  ///< camera position (perspective)

  /// projection * view.
  Eigen::Matrix4d ViewProjection() const { return projection * view; }
  /// The output-pixel position of a world point: x to the right, y down, (0, 0) the top-left
  /// corner of the image, pixel (i, j) covering [i, i+1) x [j, j+1). The point must be in
  /// front of the camera (perspective); otherwise the result is meaningless.
  Eigen::Vector2d ProjectToPixel(const Eigen::Vector3d& p_W) const;
  /// Depth of a world point along the viewing direction (m); > 0 in front of the camera.
  double EyeDepth(const Eigen::Vector3d& p_W) const;
};

/// The camera that Renderer uses for this scene and these options (deterministic).
Camera ComputeCamera(const SceneDescription& scene, const RenderOptions& options);

}  // namespace totalsim::render
