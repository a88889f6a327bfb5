// The colour of object i wherever it is shown (renders, plots), so a figure and a plot agree.
#pragma once

#include <array>
#include <cstdio>
#include <string>

namespace findpath {

// Tableau 10, 0..1: distinct at a glance; the paper's three objects are blue, orange, green.
inline std::array<float, 3> objectRgb(int i) {
  static constexpr float palette[10][3] = {
      {0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f},
      {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
      {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}};
  const float* c = palette[((i % 10) + 10) % 10];
  return {c[0], c[1], c[2]};
}

// "#rrggbb" of objectRgb(i).
inline std::string objectHex(int i) {
  const auto c = objectRgb(i);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(c[0] * 255 + 0.5f),
                static_cast<int>(c[1] * 255 + 0.5f), static_cast<int>(c[2] * 255 + 0.5f));
  return buf;
}

}  // namespace findpath
