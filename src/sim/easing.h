// Easing curves of the scripted scenarios' motion.
#pragma once

#include <algorithm>

namespace touchtrack::sim_detail {

// 0 → 1 over [0, 1], smooth at both ends (smoothstep): its peak speed is 1.5 times its mean.
inline float Ease(float f) {
  const float x = std::clamp(f, 0.0F, 1.0F);
  return x * x * (3.0F - 2.0F * x);
}

}  // namespace touchtrack::sim_detail
