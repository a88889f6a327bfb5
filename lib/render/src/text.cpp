#include "text.hpp"

#include <algorithm>
#include <cstring>

#include "findpath/core/format.hpp"
#include "findpath/render/renderer.hpp"

namespace findpath {

std::u32string decodeUtf8(const std::string& s) {
  std::u32string out;
  for (size_t k = 0; k < s.size();) {
    const auto [c, n] = utf8CodePoint(s, k);
    out += n == 1 && c >= 0x80 ? U'\uFFFD' : c;  // a byte that starts no valid sequence
    k += n;
  }
  return out;
}

std::string encodeUtf8(char32_t c) {
  std::string out;
  appendUtf8(out, c);
  return out;
}

FontFace::FontFace(FT_Library library, const std::string& file, int pixelSize) {
  if (FT_New_Face(library, file.c_str(), 0, &face_)) {
    face_ = nullptr;
    throw RenderError(file + ": cannot be read as a font (install fonts-dejavu-core)");
  }
  FT_Set_Pixel_Sizes(face_, 0, pixelSize);
  ascent_ = static_cast<int>(face_->size->metrics.ascender >> 6);
  lineHeight_ = static_cast<int>(face_->size->metrics.height >> 6);
  // Wide enough for a row of some 30 glyphs; it grows in height as glyphs come.
  width_ = std::clamp(32 * pixelSize, 512, 8192);
  height_ = std::clamp(4 * lineHeight_, 64, 8192);
  pixels_.assign(static_cast<size_t>(width_) * height_, 0);
  for (char32_t c = 32; c < 127; ++c) rasterise(c);
}

FontFace::~FontFace() {
  if (face_) FT_Done_Face(face_);
}

bool FontFace::has(char32_t c) const {
  return c < 32 || FT_Get_Char_Index(face_, c) != 0;
}

bool FontFace::takeChanges() {
  const bool was = changed_;
  changed_ = false;
  return was;
}

const FontFace::Glyph& FontFace::glyph(char32_t c) {
  const auto it = glyphs_.find(c);
  if (it != glyphs_.end()) return it->second;
  if (!has(c)) return glyph(has(U'\uFFFD') ? U'\uFFFD' : U'?');
  return rasterise(c);
}

const FontFace::Glyph& FontFace::rasterise(char32_t c) {
  Glyph g;
  if (FT_Load_Char(face_, c, FT_LOAD_RENDER) == 0) {
    const FT_Bitmap& bm = face_->glyph->bitmap;
    g.w = static_cast<int>(bm.width);
    g.h = static_cast<int>(bm.rows);
    g.left = face_->glyph->bitmap_left;
    g.top = face_->glyph->bitmap_top;
    g.advance = static_cast<float>(face_->glyph->advance.x) / 64.0f;
    if (penX_ + g.w + 1 > width_) penX_ = 1, penY_ += rowHeight_ + 1, rowHeight_ = 0;
    while (penY_ + g.h + 1 > height_) {
      // Grow: the rows so far stay where they are.
      height_ *= 2;
      pixels_.resize(static_cast<size_t>(width_) * height_, 0);
    }
    g.x = penX_;
    g.y = penY_;
    for (int r = 0; r < g.h; ++r) {
      std::memcpy(&pixels_[static_cast<size_t>(g.y + r) * width_ + g.x], bm.buffer + r * bm.pitch,
                  g.w);
    }
    penX_ += g.w + 1;
    rowHeight_ = std::max(rowHeight_, g.h);
    changed_ = true;
  }
  return glyphs_.emplace(c, g).first->second;
}

}  // namespace findpath
