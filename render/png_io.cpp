#include "render/png_io.hpp"

#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/validation.hpp"

namespace totalsim::render {
namespace {

struct PngMessage {
  char text[256] = {};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* out = static_cast<PngMessage*>(png_get_error_ptr(png));
  if (out != nullptr) std::snprintf(out->text, sizeof(out->text), "%s", message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

// The libpng calls live in these two functions with trivially destructible locals only, so
// that the longjmp of libpng's error path skips no C++ destructor.
bool WriteRows(std::FILE* file, const std::uint8_t* const* rows, int width, int height, bool rgb,
               int level, PngMessage* message) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, message, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, level);
  // Rendered pictures are large flat areas: the Sub filter and run-length-friendly zlib
  // settings are several times faster than libpng's adaptive filtering at a similar size.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (rgb) png_set_filler(png, 0, PNG_FILLER_AFTER);  // strip the alpha byte of RGBA rows
  png_write_image(png, const_cast<png_bytepp>(rows));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct ReadResult {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
};

bool ReadRows(std::FILE* file, std::vector<std::uint8_t>* pixels, ReadResult* result,
              PngMessage* message) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, message, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  result->width = png_get_image_width(png, info);
  result->height = png_get_image_height(png, info);
  if (result->width == 0 || result->height == 0 || result->width > 65535 ||
      result->height > 65535) {
    png_error(png, "image size out of range");
  }
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xFF, PNG_FILLER_AFTER);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != result->width * 4) png_error(png, "unexpected row size");
  pixels->resize(static_cast<std::size_t>(result->width) * result->height * 4);
  for (int pass = 0; pass < passes; ++pass) {
    // One row at a time: no row-pointer array to keep alive across a longjmp.
    for (png_uint_32 y = 0; y < result->height; ++y) {
      png_read_row(png, pixels->data() + static_cast<std::size_t>(y) * result->width * 4, nullptr);
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

void WritePng(const std::string& path, const Image& image, const PngOptions& options) {
  if (options.compression_level < 0 || options.compression_level > 9) {
    throw ValidationError("compression_level",
                          "compression_level: " + std::to_string(options.compression_level) +
                              " is out of range [0, 9]");
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw std::runtime_error("WritePng: " + path + ": image is empty or its buffer size (" +
                             std::to_string(image.rgba.size()) + ") does not match " +
                             std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  bool opaque = options.drop_alpha_if_opaque;
  for (std::size_t i = 3; opaque && i < image.rgba.size(); i += 4) opaque = image.rgba[i] == 255;
  std::vector<const std::uint8_t*> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<std::size_t>(y)] =
        image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4;
  }
  const std::string temp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("WritePng: cannot open " + temp +
                             " for writing: " + std::strerror(errno));
  }
  PngMessage message;
  const bool ok = WriteRows(file, rows.data(), image.width, image.height, opaque,
                            options.compression_level, &message);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) {
    std::remove(temp.c_str());
    throw std::runtime_error(
        "WritePng: writing " + temp + " failed: " +
        (ok ? std::string("fclose: ") + std::strerror(errno) : std::string(message.text)));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp.c_str());
    throw std::runtime_error("WritePng: cannot rename " + temp + " to " + path + ": " + reason);
  }
}

Image ReadPng(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw std::runtime_error("ReadPng: cannot open " + path + ": " + std::strerror(errno));
  }
  Image image;
  ReadResult result;
  PngMessage message;
  const bool ok = ReadRows(file, &image.rgba, &result, &message);
  std::fclose(file);
  if (!ok) {
    throw std::runtime_error("ReadPng: " + path + ": " +
                             (message.text[0] != '\0' ? message.text : "not a readable PNG"));
  }
  image.width = static_cast<int>(result.width);
  image.height = static_cast<int>(result.height);
  return image;
}

}  // namespace totalsim::render
