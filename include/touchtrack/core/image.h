// A plain row-major image of one pixel type. Public headers expose only Eigen and our own
// types (CONVENTIONS.md §6), so images are ours; io converts to and from OpenCV.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace touchtrack {

struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

template <typename Pixel>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<Pixel> pixels;  // row-major, pixels[y * width + x]

  Image() = default;
  Image(int width_px, int height_px, Pixel fill = Pixel{})
      : width(width_px), height(height_px),
        pixels(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px), fill) {}

  [[nodiscard]] bool empty() const { return pixels.empty(); }
  [[nodiscard]] std::size_t size() const { return pixels.size(); }
  [[nodiscard]] Pixel& at(int x, int y) {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  [[nodiscard]] const Pixel& at(int x, int y) const {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  friend bool operator==(const Image&, const Image&) = default;
};

// Raw depth: uint16 per pixel, metres = value × RgbdFrame::depth_unit_m, 0 = no measurement.
using DepthImage = Image<std::uint16_t>;
using ColorImage = Image<Rgb8>;

}  // namespace touchtrack
