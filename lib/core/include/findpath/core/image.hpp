// An 8-bit RGB image, top row first: what the renderer reads back and media writes. Plain data,
// here so that render and media both use it without depending on each other.
#pragma once

#include <cstdint>
#include <vector>

namespace findpath {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* pixel(int x, int y) const { return rgb.data() + 3 * (y * width + x); }
};

}  // namespace findpath
