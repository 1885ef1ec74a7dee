#pragma once
// An 8-bit RGB frame as the vision layer passes it around: rows from the top, pixels from the left,
// three bytes (R, G, B) each, without padding. The pixel convention is Camera::pixel's.
#include <cstdint>
#include <vector>

namespace visforce {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> data;  ///< width · height · 3 bytes

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* pixel(int u, int v) { return data.data() + (static_cast<std::size_t>(v) * width + u) * 3; }
  const std::uint8_t* pixel(int u, int v) const { return data.data() + (static_cast<std::size_t>(v) * width + u) * 3; }
};

}  // namespace visforce
