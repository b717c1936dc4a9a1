// Writes the example pictures of the README: the square-loop layout from above and in
// perspective, 960x720. Usage: render_examples [OUT_DIR] (default: <source>/docs/images).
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
