#include "touchtrack/core/point_cloud.h"

namespace touchtrack {

void PointCloud::Reserve(std::size_t n) {
  points.reserve(n);
  normals.reserve(n);
  colors.reserve(n);
  pixel_index.reserve(n);
}

void PointCloud::Clear() {
  points.clear();
  normals.clear();
  colors.clear();
  pixel_index.clear();
}

bool PointCloud::IsConsistent() const {
  const auto ok = [this](std::size_t n) { return n == 0 || n == points.size(); };
  return ok(normals.size()) && ok(colors.size()) && ok(pixel_index.size());
}

}  // namespace touchtrack
