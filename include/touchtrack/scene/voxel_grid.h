// Downsampling on a cubic voxel grid: one representative point per occupied cell, so that
// sampling the representatives uniformly samples the surface, not the pixels (near surfaces
// have many more pixels per square metre than far ones).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace touchtrack {

class VoxelGrid {
 public:
  // Fills `representatives` with, for every occupied cell of size voxel_size_m (cells aligned
  // at the origin), the index of the first point (in index order) that falls in it; cells in
  // ascending order of their (x, y, z) key, so the result depends only on the points.
  // Points with a non-finite coordinate are skipped. voxel_size_m must be > 0. Reuses its
  // own scratch and the capacity of `representatives` across calls (the frame loop's form).
  void Downsample(const std::vector<Eigen::Vector3f>& points, float voxel_size_m,
                  std::vector<std::uint32_t>& representatives);

  // The same for the points whose `keep` flag is non-zero (same length as points). When
  // `cell_of_point` is given it receives, per point, the index of its cell in
  // `representatives` (kNoCell for points not kept or not finite).
  void Downsample(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& keep,
                  float voxel_size_m, std::vector<std::uint32_t>& representatives,
                  std::vector<std::uint32_t>* cell_of_point = nullptr);

  static constexpr std::uint32_t kNoCell = 0xFFFFFFFFU;

 private:
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed_;  // (cell key, point index)
};

}  // namespace touchtrack
