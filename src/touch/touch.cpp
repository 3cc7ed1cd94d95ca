#include "touchtrack/touch/touch.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "touchtrack/core/error.h"
#include "touchtrack/touch/default_touch_detector.h"
#include "touchtrack/touch/thesis_touch_detector.h"

namespace touchtrack {

std::string_view TouchKindName(TouchKind kind) { return kind == TouchKind::kThesis ? "thesis" : "default"; }

TouchKind ParseTouchKind(std::string_view text, std::string_view flag) {
  if (text == "default") return TouchKind::kDefault;
  if (text == "thesis") return TouchKind::kThesis;
  throw Error(std::string(flag) + ": '" + std::string(text) + "' is not a touch detector; expected default or thesis");
}

std::unique_ptr<TouchDetector> MakeTouchDetector(TouchKind kind, const TouchParams& params,
                                                 const ThesisTouchParams& thesis) {
  if (kind == TouchKind::kThesis) return std::make_unique<ThesisTouchDetector>(thesis);
  return std::make_unique<DefaultTouchDetector>(params);
}

std::optional<Rgb8> MeanVertexColor(const Mesh& mesh) {
  if (mesh.colors.empty()) return std::nullopt;
  double sum[3] = {0.0, 0.0, 0.0};
  for (const Rgb8& c : mesh.colors) {
    sum[0] += c.r;
    sum[1] += c.g;
    sum[2] += c.b;
  }
  const auto n = static_cast<double>(mesh.colors.size());
  const auto channel = [&](double total) { return static_cast<std::uint8_t>(std::lround(total / n)); };
  return Rgb8{channel(sum[0]), channel(sum[1]), channel(sum[2])};
}

Hsv ToHsv(const Rgb8& color) {
  const float r = static_cast<float>(color.r) / 255.0F;
  const float g = static_cast<float>(color.g) / 255.0F;
  const float b = static_cast<float>(color.b) / 255.0F;
  const float max = std::max({r, g, b});
  const float min = std::min({r, g, b});
  const float delta = max - min;
  Hsv hsv;
  hsv.v = max;
  hsv.s = max > 0.0F ? delta / max : 0.0F;
  if (delta <= 0.0F) return hsv;
  float h = 0.0F;
  if (max == r) {
    h = (g - b) / delta;
  } else if (max == g) {
    h = 2.0F + (b - r) / delta;
  } else {
    h = 4.0F + (r - g) / delta;
  }
  h /= 6.0F;
  if (h < 0.0F) h += 1.0F;
  hsv.h = h;
  return hsv;
}

float HueDistance(float a, float b) {
  const float d = std::abs(a - b);
  return std::min(d, 1.0F - d);
}

}  // namespace touchtrack
