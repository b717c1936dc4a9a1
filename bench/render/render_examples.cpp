// Writes the example pictures of the README: the square-loop layout from above and in
// perspective, 960x720. Usage: render_examples [OUT_DIR] (default: <source>/docs/images).
// With a second argument "sizes" it writes, instead, the pictures to look at when changing the
// renderer: both views at 1280x960, 400x1200 and 1200x400, beacons in the corners, a kidnap.
#include <cstdio>
#include <exception>
#include <string>

#include "render/example_scene.hpp"
#include "render/renderer.hpp"

int main(int argc, char** argv) {
  namespace render = totalsim::render;
  const std::string dir = argc > 1 ? argv[1] : std::string(TOTALSIM_SOURCE_DIR) + "/docs/images";
  try {
    render::Renderer renderer;
    const render::SceneDescription scene = render::SquareLoopScene();
    const render::FrameState frame = render::SquareLoopFrame();
    if (argc > 2 && std::string(argv[2]) == "sizes") {
      render::SceneDescription corners = scene;
      const double c[4][2] = {{-1.85, -1.85}, {1.85, -1.85}, {1.85, 1.85}, {-1.85, 1.85}};
      corners.beacons.clear();
      for (int i = 0; i < 4; ++i) {
        totalsim::BeaconConfig b;
        b.id = i + 1;
        b.p_W = {c[i][0], c[i][1]};
        corners.beacons.push_back(b);
      }
      render::FrameState kidnap = frame;
      const std::size_t half = kidnap.truth_W.size() / 2;
      for (std::size_t i = half; i < kidnap.truth_W.size(); ++i) {
        kidnap.truth_W[i] += Eigen::Vector2d(0.6, 0.4);
      }
      kidnap.truth_breaks = {half};
      const int sizes[3][2] = {{1280, 960}, {400, 1200}, {1200, 400}};
      for (const auto& size : sizes) {
        for (int v = 0; v < 2; ++v) {
          render::RenderOptions o;
          o.width = size[0];
          o.height = size[1];
          o.view = v == 0 ? render::View::kTop : render::View::kPerspective;
          const std::string stem = dir + "/" + std::to_string(size[0]) + "x" +
                                   std::to_string(size[1]) + (v == 0 ? "_top" : "_persp");
          renderer.RenderToPng(scene, frame, o, stem + ".png");
          renderer.RenderToPng(corners, frame, o, stem + "_corners.png");
          renderer.RenderToPng(scene, kidnap, o, stem + "_kidnap.png");
          std::printf("wrote %s*.png\n", stem.c_str());
        }
      }
      return 0;
    }
    render::RenderOptions options;
    options.width = 960;
    options.height = 720;
    for (const auto& [view, name] :
         {std::pair{render::View::kTop, "example_top.png"},
          std::pair{render::View::kPerspective, "example_perspective.png"}}) {
      options.view = view;
      const std::string path = dir + "/" + name;
      renderer.RenderToPng(scene, frame, options, path, {.compression_level = 9});
      std::printf("wrote %s\n", path.c_str());
    }
    std::printf("context: %s\n", renderer.context().Description().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_examples: %s\n", e.what());
    return 1;
  }
  return 0;
}
