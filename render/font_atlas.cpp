#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "render/detail/font_atlas.hpp"

namespace totalsim::render::detail {
namespace {

FT_Face AsFace(void* p) { return static_cast<FT_Face>(p); }

}  // namespace

FontAtlas::FontAtlas(const std::string& regular_path, const std::string& bold_path)
    : pixels_(static_cast<std::size_t>(size_) * size_, 0) {
  if (!std::filesystem::exists(regular_path)) {
    throw std::runtime_error("render: font file '" + regular_path +
                             "' does not exist (install fonts-dejavu-core, or set "
                             "RendererConfig::font_path to a TrueType font)");
  }
  FT_Library library = nullptr;
  if (FT_Init_FreeType(&library) != 0) throw std::runtime_error("render: FT_Init_FreeType failed");
  library_ = library;
  FT_Face regular = nullptr;
  if (FT_New_Face(library, regular_path.c_str(), 0, &regular) != 0) {
    FT_Done_FreeType(library);
    throw std::runtime_error("render: FreeType cannot load the font '" + regular_path + "'");
  }
  faces_[0] = regular;
  FT_Face bold = nullptr;
  if (!bold_path.empty() && std::filesystem::exists(bold_path) &&
      FT_New_Face(library, bold_path.c_str(), 0, &bold) == 0) {
    faces_[1] = bold;
  }
}

FontAtlas::~FontAtlas() {
  if (faces_[1] != nullptr) FT_Done_Face(AsFace(faces_[1]));
  FT_Done_Face(AsFace(faces_[0]));
  FT_Done_FreeType(static_cast<FT_Library>(library_));
}

void FontAtlas::SetSize(FontFace face, int pixel_size) {
  const int i = faces_[1] != nullptr ? static_cast<int>(face) : 0;
  if (current_size_[i] == pixel_size) return;
  FT_Set_Pixel_Sizes(AsFace(faces_[i]), 0, static_cast<FT_UInt>(pixel_size));
  current_size_[i] = pixel_size;
}

void FontAtlas::Grow() {
  const int new_size = size_ * 2;
  std::vector<std::uint8_t> bigger(static_cast<std::size_t>(new_size) * new_size, 0);
  for (int y = 0; y < size_; ++y) {
    std::memcpy(&bigger[static_cast<std::size_t>(y) * new_size],
                &pixels_[static_cast<std::size_t>(y) * size_], static_cast<std::size_t>(size_));
  }
  pixels_ = std::move(bigger);
  size_ = new_size;
  dirty_ = true;
}

const Glyph& FontAtlas::Get(FontFace face, int pixel_size, char32_t code_point) {
  const int fi = faces_[1] != nullptr ? static_cast<int>(face) : 0;
  const auto key = std::make_tuple(fi, pixel_size, code_point);
  if (auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;

  SetSize(face, pixel_size);
  FT_Face ft = AsFace(faces_[fi]);
  FT_UInt index = FT_Get_Char_Index(ft, code_point);
  if (index == 0 && code_point != U'?') return Get(face, pixel_size, U'?');
  if (FT_Load_Glyph(ft, index, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) {
    throw std::runtime_error("render: FreeType cannot render glyph U+" +
                             std::to_string(static_cast<unsigned>(code_point)));
  }
  const FT_GlyphSlot slot = ft->glyph;
  const FT_Bitmap& bitmap = slot->bitmap;
  Glyph g;
  g.width = static_cast<int>(bitmap.width);
  g.height = static_cast<int>(bitmap.rows);
  g.bearing_x = slot->bitmap_left;
  g.bearing_y = slot->bitmap_top;
  g.advance_26_6 = slot->advance.x;
  g.index = index;
  Place(&g, bitmap.buffer, bitmap.pitch);
  return glyphs_.emplace(key, g).first->second;
}

const Glyph& FontAtlas::GetSprite(Sprite kind, int size_px, int stroke_px) {
  const auto key =
      std::make_tuple(100 + static_cast<int>(kind), size_px, static_cast<char32_t>(stroke_px));
  if (auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;
  const int n = size_px + 2;
  std::vector<std::uint8_t> bitmap(static_cast<std::size_t>(n) * n, 0);
  const double c = n / 2.0;
  const double r = size_px / 2.0;
  constexpr int kSub = 4;  // 4x4 subsamples per pixel
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      int inside = 0;
      for (int sy = 0; sy < kSub; ++sy) {
        for (int sx = 0; sx < kSub; ++sx) {
          const double px = x + (sx + 0.5) / kSub - c;
          const double py = y + (sy + 0.5) / kSub - c;
          bool in = false;
          if (kind == Sprite::kDisc) {
            in = px * px + py * py <= r * r;
          } else {
            // Distance to the two diagonals, inside the square of the cross.
            const double d1 = std::abs(px - py) / std::sqrt(2.0);
            const double d2 = std::abs(px + py) / std::sqrt(2.0);
            const double lim = r - stroke_px / 2.0 / std::sqrt(2.0);
            in = std::min(d1, d2) <= stroke_px / 2.0 && std::abs(px) <= lim + stroke_px / 2.0 &&
                 std::abs(py) <= lim + stroke_px / 2.0;
          }
          inside += in ? 1 : 0;
        }
      }
      bitmap[static_cast<std::size_t>(y) * n + x] =
          static_cast<std::uint8_t>((inside * 255 + kSub * kSub / 2) / (kSub * kSub));
    }
  }
  Glyph g;
  g.width = n;
  g.height = n;
  g.bearing_x = -n / 2;
  g.bearing_y = n / 2;
  Place(&g, bitmap.data(), n);
  return glyphs_.emplace(key, g).first->second;
}

void FontAtlas::Place(Glyph* g, const std::uint8_t* bitmap, int pitch) {
  // Shelf packing with a one-pixel gap, so that no neighbour bleeds into a glyph.
  if (shelf_x_ + g->width + 1 > size_) {
    shelf_x_ = 1;
    shelf_y_ += shelf_h_ + 1;
    shelf_h_ = 0;
  }
  while (shelf_y_ + g->height + 1 > size_ || g->width + 2 > size_) Grow();
  g->atlas_x = shelf_x_;
  g->atlas_y = shelf_y_;
  for (int y = 0; y < g->height; ++y) {
    std::memcpy(&pixels_[static_cast<std::size_t>(g->atlas_y + y) * size_ + g->atlas_x],
                bitmap + static_cast<std::ptrdiff_t>(y) * pitch,
                static_cast<std::size_t>(g->width));
  }
  shelf_x_ += g->width + 1;
  shelf_h_ = std::max(shelf_h_, g->height);
  dirty_ = true;
}

long FontAtlas::Kerning(FontFace face, int pixel_size, unsigned left, unsigned right) {
  const int fi = faces_[1] != nullptr ? static_cast<int>(face) : 0;
  FT_Face ft = AsFace(faces_[fi]);
  if (!FT_HAS_KERNING(ft) || left == 0 || right == 0) return 0;
  SetSize(face, pixel_size);
  FT_Vector delta{0, 0};
  FT_Get_Kerning(ft, left, right, FT_KERNING_DEFAULT, &delta);
  return delta.x;
}

FontMetrics FontAtlas::Metrics(FontFace face, int pixel_size) {
  const int fi = faces_[1] != nullptr ? static_cast<int>(face) : 0;
  SetSize(face, pixel_size);
  const FT_Size_Metrics& m = AsFace(faces_[fi])->size->metrics;
  return {static_cast<int>(m.ascender >> 6), static_cast<int>(m.descender >> 6),
          static_cast<int>(m.height >> 6)};
}

std::u32string DecodeUtf8(const std::string& text) {
  std::u32string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      cp = c & 0x1F;
      extra = 1;
    } else if ((c & 0xF0) == 0xE0) {
      cp = c & 0x0F;
      extra = 2;
    } else if ((c & 0xF8) == 0xF0) {
      cp = c & 0x07;
      extra = 3;
    } else {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    bool ok = i + static_cast<std::size_t>(extra) < text.size();
    for (int k = 1; ok && k <= extra; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      ok = (cc & 0xC0) == 0x80;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!ok) {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

std::string EncodeUtf8(const std::u32string& text) {
  std::string out;
  out.reserve(text.size());
  for (char32_t cp : text) {
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) cp = 0xFFFD;
    if (cp < 0x80) {
      out.push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
      out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
      out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }
  return out;
}

}  // namespace totalsim::render::detail
