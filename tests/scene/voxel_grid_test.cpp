#include "touchtrack/scene/voxel_grid.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

using Cell = std::tuple<long, long, long>;

Cell CellOf(const Eigen::Vector3f& p, float size) {
  return {static_cast<long>(std::floor(p.x() / size)), static_cast<long>(std::floor(p.y() / size)),
          static_cast<long>(std::floor(p.z() / size))};
}

// The oracle: a map from cell to the first point in it, written plainly.
TEST(VoxelGridTest, OneRepresentativePerOccupiedCellTheFirstPointInIt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coordinate(-0.3F, 0.3F);
  std::vector<Eigen::Vector3f> points(5000);
  for (Eigen::Vector3f& p : points) p = Eigen::Vector3f(coordinate(rng), coordinate(rng), 1.0F + coordinate(rng));
  points[17].x() = std::numeric_limits<float>::quiet_NaN();  // skipped
  const float size = 0.05F;
  std::map<Cell, std::uint32_t> first;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (i != 17) first.emplace(CellOf(points[i], size), i);
  }
  VoxelGrid grid;
  std::vector<std::uint32_t> representatives;
  grid.Downsample(points, size, representatives);
  ASSERT_EQ(representatives.size(), first.size());
  for (std::uint32_t r : representatives) EXPECT_EQ(first.at(CellOf(points[r], size)), r);

  // With a keep mask and the cell of every point.
  std::vector<std::uint8_t> keep(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); i += 2) keep[i] = 1;
  std::vector<std::uint32_t> cell_of_point;
  grid.Downsample(points, keep, size, representatives, &cell_of_point);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i] == 0 || i == 17) {
      EXPECT_EQ(cell_of_point[i], VoxelGrid::kNoCell);
      continue;
    }
    ASSERT_LT(cell_of_point[i], representatives.size());
    EXPECT_EQ(CellOf(points[representatives[cell_of_point[i]]], size), CellOf(points[i], size));
    EXPECT_LE(representatives[cell_of_point[i]], i);  // the first kept point of its cell
  }
}

}  // namespace
}  // namespace touchtrack
