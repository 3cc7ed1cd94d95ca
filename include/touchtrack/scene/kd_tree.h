// A 3D KD-tree over a fixed set of points; the one place that includes nanoflann
// (CONVENTIONS.md §6). Distances squared are named *_sq.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace touchtrack {

struct Neighbor {
  std::uint32_t index = 0;       // into the points the tree was built on
  float distance_sq_m2 = 0.0F;   // squared Euclidean distance
};

class KdTree {
 public:
  // Copies the points; the tree does not refer to the caller's vector afterwards.
  explicit KdTree(std::vector<Eigen::Vector3f> points);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] const std::vector<Eigen::Vector3f>& points() const;

  // The k nearest points, nearest first (fewer when the tree holds fewer).
  [[nodiscard]] std::vector<Neighbor> Nearest(const Eigen::Vector3f& query, std::size_t k) const;
  // Every point within radius_m (not squared), nearest first.
  [[nodiscard]] std::vector<Neighbor> WithinRadius(const Eigen::Vector3f& query, float radius_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace touchtrack
