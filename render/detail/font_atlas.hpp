#pragma once
/// FreeType glyphs packed into one 8-bit coverage atlas (internal to the renderer).

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace totalsim::render::detail {

enum class FontFace { kRegular = 0, kBold = 1 };

/// Anti-aliased shapes that the atlas rasterises on the CPU, for the 1x overlay.
enum class Sprite { kDisc = 0, kCross = 1 };

/// A rasterised glyph: its place in the atlas and its metrics, in pixels.
struct Glyph {
  int atlas_x = 0;
  int atlas_y = 0;
  int width = 0;
  int height = 0;
  int bearing_x = 0;  ///< pen to left edge
  int bearing_y = 0;  ///< baseline to top edge (up positive)
  long advance_26_6 = 0;
  unsigned index = 0;  ///< FreeType glyph index (for kerning)
};

/// Vertical metrics of a face at a pixel size.
struct FontMetrics {
  int ascender = 0;
  int descender = 0;  ///< negative below the baseline
  int line_height = 0;
};

/// Loads the faces once; rasterises glyphs on first use (light hinting, 8-bit coverage) and
/// packs them in shelves into a square atlas.
class FontAtlas {
 public:
  /// Throws std::runtime_error naming the file if a font cannot be loaded. An empty bold_path,
  /// or one that does not exist, falls back to the regular face.
  FontAtlas(const std::string& regular_path, const std::string& bold_path);
  ~FontAtlas();
  FontAtlas(const FontAtlas&) = delete;
  FontAtlas& operator=(const FontAtlas&) = delete;

  /// The glyph of a code point ('?' if the font has none).
  const Glyph& Get(FontFace face, int pixel_size, char32_t code_point);
  /// A shape centred in its bitmap: a disc of diameter size_px, or an 'x' of size_px with
  /// strokes stroke_px wide. bearing_x is minus half the bitmap width and bearing_y plus half
  /// its height (up positive), so that the pen position is the shape's centre.
  const Glyph& GetSprite(Sprite kind, int size_px, int stroke_px);
  /// Horizontal kerning between two glyph indices (26.6 fixed point).
  long Kerning(FontFace face, int pixel_size, unsigned left, unsigned right);
  FontMetrics Metrics(FontFace face, int pixel_size);

  int size() const { return size_; }
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  /// True after glyphs were added since the last ClearDirty().
  bool dirty() const { return dirty_; }
  void ClearDirty() { dirty_ = false; }

 private:
  void SetSize(FontFace face, int pixel_size);
  void Grow();
  /// Copies a bitmap into the atlas and fills in g's atlas position.
  void Place(Glyph* g, const std::uint8_t* bitmap, int pitch);

  void* library_ = nullptr;  // FT_Library
  void* faces_[2] = {nullptr, nullptr};
  int current_size_[2] = {0, 0};
  std::map<std::tuple<int, int, char32_t>, Glyph> glyphs_;
  int size_ = 512;
  std::vector<std::uint8_t> pixels_;
  int shelf_x_ = 1;
  int shelf_y_ = 1;
  int shelf_h_ = 0;
  bool dirty_ = true;
};

/// Decodes UTF-8; invalid bytes become U+FFFD.
std::u32string DecodeUtf8(const std::string& text);
/// Encodes code points as UTF-8 (the inverse of DecodeUtf8 for valid text); code points
/// above U+10FFFF or in the surrogate range become U+FFFD.
std::string EncodeUtf8(const std::u32string& text);

}  // namespace totalsim::render::detail
