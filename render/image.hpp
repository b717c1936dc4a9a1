#pragma once
/// An 8-bit RGBA image in top-down row order, the output of the renderer and the input of
/// WritePng().

#include <cstddef>
#include <cstdint>
#include <vector>

namespace totalsim::render {

/// One pixel: straight (not premultiplied) alpha, sRGB-encoded channels.
struct Rgba8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 255;
  friend constexpr bool operator==(const Rgba8&, const Rgba8&) = default;
};

/// Row-major pixels, row 0 at the top, 4 bytes per pixel, no row padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes

  /// Resizes the pixel buffer (contents unspecified after a size change).
  void Resize(int w, int h) {
    width = w;
    height = h;
    rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  }
  /// The pixel at column x, row y (row 0 at the top). Precondition: inside the image.
  Rgba8 At(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

}  // namespace totalsim::render
