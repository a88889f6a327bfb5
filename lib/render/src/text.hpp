// Text for the renderer: UTF-8 decoded, glyphs rasterised by FreeType on demand into one R8
// atlas that grows as letters come (any image size, any letter the font has).
#pragma once

#include <ft2build.h>
#include FT_FREETYPE_H

#include <string>
#include <unordered_map>
#include <vector>

namespace findpath {

// The code points of UTF-8 text; a byte that starts no valid sequence becomes U+FFFD.
std::u32string decodeUtf8(const std::string& text);
std::string encodeUtf8(char32_t c);

// One font file at one pixel size.
class FontFace {
 public:
  struct Glyph {
    int x = 0, y = 0, w = 0, h = 0;  // where in the atlas, pixels
    int left = 0, top = 0;           // bearing, pixels
    float advance = 0.0f;            // pixels
  };
  // Throws RenderError if the file is not a font FreeType reads.
  FontFace(FT_Library library, const std::string& file, int pixelSize);
  ~FontFace();
  FontFace(const FontFace&) = delete;
  FontFace& operator=(const FontFace&) = delete;

  // The glyph of c, rasterised into the atlas the first time; a letter the font lacks is drawn
  // as U+FFFD (or '?'), never dropped.
  const Glyph& glyph(char32_t c);
  bool has(char32_t c) const;

  int ascent() const { return ascent_; }
  int lineHeight() const { return lineHeight_; }
  int atlasWidth() const { return width_; }
  int atlasHeight() const { return height_; }
  const std::vector<unsigned char>& atlas() const { return pixels_; }
  // Whether glyphs came since the atlas was last uploaded; clears the flag.
  bool takeChanges();

 private:
  const Glyph& rasterise(char32_t c);
  FT_Face face_ = nullptr;
  int ascent_ = 0, lineHeight_ = 0, width_ = 0, height_ = 0;
  int penX_ = 1, penY_ = 1, rowHeight_ = 0;
  std::vector<unsigned char> pixels_;
  std::unordered_map<char32_t, Glyph> glyphs_;
  bool changed_ = true;
};

}  // namespace findpath
