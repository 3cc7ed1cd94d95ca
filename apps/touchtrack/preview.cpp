#include "touchtrack/preview.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "touchtrack/sim/renderer.h"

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

DepthRange PreviewDepthRange(const RgbdFrame& frame) {
  std::vector<std::uint16_t> valid;
  for (const std::uint16_t raw : frame.depth.pixels) {
    if (raw != 0) valid.push_back(raw);
  }
  if (valid.empty()) valid.push_back(1);
  std::sort(valid.begin(), valid.end());
  const float lowest = valid[valid.size() / 100];
  const float highest = std::min<float>(valid[valid.size() - 1 - valid.size() / 100],
                                        std::max<float>(lowest + 1.0F, 4.0F / frame.depth_unit_m));
  return {lowest * frame.depth_unit_m, highest * frame.depth_unit_m};
}

ColorImage FramePicture(const RgbdFrame& frame) {
  if (frame.HasColor()) return frame.color;
  const DepthRange range = PreviewDepthRange(frame);
  return FalseColorDepth(frame, range.near_m, range.far_m);
}

void DrawModel(ColorImage& out, const CameraIntrinsics& intrinsics, const Mesh& mesh, const Pose& camera_T_model,
               Rgb8 color) {
  constexpr int kLabel = 1;
  RenderedView view;
  if (mesh.HasFaces()) {
    Render(intrinsics, {SceneObject{&mesh, camera_T_model, color, kLabel}}, {}, RenderParams{}, view);
  } else {  // a scan: its points, each on its pixel
    view.width_px = intrinsics.width_px;
    view.height_px = intrinsics.height_px;
    view.labels.assign(static_cast<std::size_t>(view.width_px) * static_cast<std::size_t>(view.height_px), 0);
    for (const Eigen::Vector3f& p_model : mesh.vertices) {
      const Eigen::Vector3f p = camera_T_model * p_model;
      if (!(p.z() > 0.0F)) continue;
      const auto x = static_cast<int>(std::lround(intrinsics.fx_px * p.x() / p.z() + intrinsics.cx_px));
      const auto y = static_cast<int>(std::lround(intrinsics.fy_px * p.y() / p.z() + intrinsics.cy_px));
      if (x >= 0 && y >= 0 && x < view.width_px && y < view.height_px) view.labels[view.Index(x, y)] = kLabel;
    }
  }
  const auto inside = [&view](int x, int y) {
    return x >= 0 && y >= 0 && x < view.width_px && y < view.height_px && view.labels[view.Index(x, y)] == kLabel;
  };
  const auto blend = [](std::uint8_t a, std::uint8_t b, int weight_b) {
    return static_cast<std::uint8_t>((a * (4 - weight_b) + b * weight_b) / 4);
  };
  for (int y = 0; y < std::min(out.height, view.height_px); ++y) {
    for (int x = 0; x < std::min(out.width, view.width_px); ++x) {
      if (!inside(x, y)) continue;
      const bool edge = !inside(x - 1, y) || !inside(x + 1, y) || !inside(x, y - 1) || !inside(x, y + 1);
      Rgb8& pixel = out.at(x, y);
      const int weight = edge ? 4 : 2;  // the outline solid, the inside half tinted
      pixel = Rgb8{blend(pixel.r, color.r, weight), blend(pixel.g, color.g, weight), blend(pixel.b, color.b, weight)};
    }
  }
}

}  // namespace touchtrack::app
