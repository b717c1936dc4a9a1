#pragma once
/// PNG files of rendered images (libpng).

#include <string>

#include "render/image.hpp"

namespace totalsim::render {

/// How to write a PNG: fast by default (a 1280x960 snapshot must render and save in 60 ms).
struct PngOptions {
  int compression_level = 2;  ///< zlib level; [0, 9]; 1-3 are fast and small for flat colours
  bool drop_alpha_if_opaque = true;  ///< write RGB when every alpha is 255 (25 % less data)
};

/// Writes the image to path, atomically: it writes "<path>.tmp-<pid>" in the same folder and
/// renames it, so no half-written file ever appears under path. Throws std::runtime_error
/// naming the path if the image is empty or malformed, or the file cannot be written; throws
/// totalsim::ValidationError if compression_level is out of range.
void WritePng(const std::string& path, const Image& image, const PngOptions& options = {});

/// Reads a PNG (any bit depth and colour type) as 8-bit RGBA. Throws std::runtime_error naming
/// the path on failure.
Image ReadPng(const std::string& path);

}  // namespace totalsim::render
