// PNG files of rendered images (libpng).
#pragma once

#include <filesystem>
#include <stdexcept>

#include "findpath/core/image.hpp"

namespace findpath {

class MediaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes an RGB PNG through a temporary file renamed into place. level: zlib 0..9 (1 is about
// four times faster than 6 and some 15% larger). Throws MediaError naming the file.
void writePng(const std::filesystem::path& file, const Image& image, int level = 6);

// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws MediaError naming the file.
Image readPng(const std::filesystem::path& file);

}  // namespace findpath
