#include "touchtrack/scene/voxel_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace touchtrack {
namespace {

constexpr std::int64_t kOffset = std::int64_t{1} << 20;  // 21 bits per axis: ±2^20 cells
constexpr std::int64_t kMask = (std::int64_t{1} << 21) - 1;

// The cell key of p, or false when p is not finite or beyond ±2^20 cells.
bool CellKey(const Eigen::Vector3f& p, float inverse_size, std::uint64_t& key) {
  std::uint64_t out = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const float cell = std::floor(p[axis] * inverse_size);
    if (!(std::abs(cell) < static_cast<float>(kOffset))) return false;  // also rejects NaN
    const std::int64_t shifted = static_cast<std::int64_t>(cell) + kOffset;
    out = (out << 21U) | static_cast<std::uint64_t>(shifted & kMask);
  }
  key = out;
  return true;
}

void Collect(std::vector<std::pair<std::uint64_t, std::uint32_t>>& keyed, std::vector<std::uint32_t>& representatives,
             std::vector<std::uint32_t>* cell_of_point) {
  // (key, index) pairs sort by key, then index: the first point of each cell comes first.
  std::sort(keyed.begin(), keyed.end());
  representatives.clear();
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) representatives.push_back(keyed[i].second);
    if (cell_of_point != nullptr) (*cell_of_point)[keyed[i].second] = static_cast<std::uint32_t>(representatives.size() - 1);
  }
}

}  // namespace

void VoxelGrid::Downsample(const std::vector<Eigen::Vector3f>& points, float voxel_size_m,
                           std::vector<std::uint32_t>& representatives) {
  assert(voxel_size_m > 0.0F);
  const float inverse_size = 1.0F / voxel_size_m;
  keyed_.clear();
  std::uint64_t key = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (CellKey(points[i], inverse_size, key)) keyed_.emplace_back(key, static_cast<std::uint32_t>(i));
  }
  Collect(keyed_, representatives, nullptr);
}

void VoxelGrid::Downsample(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& keep,
                           float voxel_size_m, std::vector<std::uint32_t>& representatives,
                           std::vector<std::uint32_t>* cell_of_point) {
  if (cell_of_point != nullptr) cell_of_point->assign(points.size(), kNoCell);
  assert(voxel_size_m > 0.0F);
  assert(keep.size() == points.size());
  const float inverse_size = 1.0F / voxel_size_m;
  keyed_.clear();
  std::uint64_t key = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i] != 0 && CellKey(points[i], inverse_size, key)) keyed_.emplace_back(key, static_cast<std::uint32_t>(i));
  }
  Collect(keyed_, representatives, cell_of_point);
}

}  // namespace touchtrack
