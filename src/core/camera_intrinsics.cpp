#include "touchtrack/core/camera_intrinsics.h"

#include <cmath>
#include <sstream>

namespace touchtrack {

std::optional<std::string> CameraIntrinsics::Problem() const {
  std::ostringstream out;
  if (width_px <= 0 || height_px <= 0) {
    out << "image size " << width_px << "x" << height_px << " is empty; expected positive width and height";
    return out.str();
  }
  if (!std::isfinite(fx_px) || !std::isfinite(fy_px) || !std::isfinite(cx_px) || !std::isfinite(cy_px)) {
    out << "intrinsics fx=" << fx_px << " fy=" << fy_px << " cx=" << cx_px << " cy=" << cy_px
        << " are not all finite; expected finite numbers";
    return out.str();
  }
  if (fx_px <= 0.0F || fy_px <= 0.0F) {
    out << "focal length fx=" << fx_px << " fy=" << fy_px << " is not positive; expected fx, fy > 0 pixels";
    return out.str();
  }
  // A principal point more than one image size outside the image is a unit or field mix-up.
  if (cx_px < -static_cast<float>(width_px) || cx_px > 2.0F * static_cast<float>(width_px) ||
      cy_px < -static_cast<float>(height_px) || cy_px > 2.0F * static_cast<float>(height_px)) {
    out << "principal point (" << cx_px << ", " << cy_px << ") is far outside the " << width_px << "x"
        << height_px << " image; expected it near the image centre";
    return out.str();
  }
  return std::nullopt;
}

}  // namespace touchtrack
