// A point cloud as a struct of arrays. Which frame the points are in is the owner's to say
// in its name (scene_camera, template_model, ...). Lengths in metres.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/image.h"

namespace touchtrack {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;   // metres
  std::vector<Eigen::Vector3f> normals;  // unit length, or empty; same length as points when present
  std::vector<Rgb8> colors;              // empty, or same length as points
  std::vector<std::int32_t> pixel_index; // y * width + x of the source pixel, or empty (unorganised)

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] bool HasNormals() const { return !normals.empty(); }
  [[nodiscard]] bool HasColors() const { return !colors.empty(); }
  [[nodiscard]] bool HasPixelIndex() const { return !pixel_index.empty(); }
  void Reserve(std::size_t n);
  void Clear();
  // True when every present array has the length of points (an invariant checked in tests).
  [[nodiscard]] bool IsConsistent() const;
};

}  // namespace touchtrack
