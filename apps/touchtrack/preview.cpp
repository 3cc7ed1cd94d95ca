#include "touchtrack/preview.h"

#include <algorithm>
#include <cmath>

namespace touchtrack::app {
namespace {

// A jet-like ramp: t = 0 red, 0.33 yellow, 0.66 green-cyan, 1 blue.
Rgb8 Ramp(float t) {
  t = std::clamp(t, 0.0F, 1.0F);
  const auto channel = [](float x) { return static_cast<std::uint8_t>(std::lround(255.0F * std::clamp(x, 0.0F, 1.0F))); };
  const float r = 1.5F - std::abs(4.0F * t - 0.5F);
  const float g = 1.5F - std::abs(4.0F * t - 2.0F);
  const float b = 1.5F - std::abs(4.0F * t - 3.5F);
  return {channel(r), channel(g), channel(b)};
}

void PasteHalf(const ColorImage& source, ColorImage& sheet, int x0, int y0) {
  for (int y = 0; y + 1 < source.height; y += 2) {
    for (int x = 0; x + 1 < source.width; x += 2) {
      sheet.at(x0 + x / 2, y0 + y / 2) = source.at(x, y);
    }
  }
}

}  // namespace

ColorImage FalseColorDepth(const RgbdFrame& frame, float near_m, float far_m) {
  ColorImage out(frame.depth.width, frame.depth.height);
  const float span_m = std::max(far_m - near_m, 1e-6F);
  for (std::size_t i = 0; i < frame.depth.size(); ++i) {
    const std::uint16_t raw = frame.depth.pixels[i];
    if (raw == 0) continue;
    out.pixels[i] = Ramp((static_cast<float>(raw) * frame.depth_unit_m - near_m) / span_m);
  }
  return out;
}

ColorImage ContactSheet(const std::vector<RgbdFrame>& frames, float near_m, float far_m) {
  if (frames.empty()) return {};
  const int cell_w = frames.front().depth.width / 2;
  const int cell_h = frames.front().depth.height / 2;
  ColorImage sheet(2 * cell_w, cell_h * static_cast<int>(frames.size()), Rgb8{40, 40, 40});
  for (std::size_t row = 0; row < frames.size(); ++row) {
    const RgbdFrame& frame = frames[row];
    const int y0 = static_cast<int>(row) * cell_h;
    const ColorImage color = frame.HasColor() ? frame.color : ColorImage(frame.depth.width, frame.depth.height, Rgb8{90, 90, 90});
    PasteHalf(color, sheet, 0, y0);
    PasteHalf(FalseColorDepth(frame, near_m, far_m), sheet, cell_w, y0);
  }
  return sheet;
}

}  // namespace touchtrack::app
