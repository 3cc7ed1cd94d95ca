// The one file that includes nanoflann (CONVENTIONS.md §6). nanoflann's radius is squared;
// here it is named radius_sq_m2 and the public interface takes the plain radius.
#include "touchtrack/scene/kd_tree.h"

#include <algorithm>
#include <utility>

#include <nanoflann.hpp>

namespace touchtrack {
namespace {

// nanoflann's dataset interface over our points.
struct PointsAdaptor {
  std::vector<Eigen::Vector3f> points;

  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return points[index][static_cast<Eigen::Index>(dim)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*box*/) const {
    return false;  // let nanoflann compute it
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor, float>,
                                                  PointsAdaptor, 3, std::uint32_t>;

constexpr std::size_t kLeafMaxSize = 10;

}  // namespace

struct KdTree::Impl {
  PointsAdaptor data;
  Index index;

  explicit Impl(std::vector<Eigen::Vector3f> points)
      : data{std::move(points)}, index(3, data, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafMaxSize)) {}
};

KdTree::KdTree(std::vector<Eigen::Vector3f> points) : impl_(std::make_unique<Impl>(std::move(points))) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const { return impl_->data.points.size(); }

const std::vector<Eigen::Vector3f>& KdTree::points() const { return impl_->data.points; }

std::vector<Neighbor> KdTree::Nearest(const Eigen::Vector3f& query, std::size_t k) const {
  const std::size_t n_wanted = std::min(k, size());
  if (n_wanted == 0) return {};
  std::vector<std::uint32_t> indices(n_wanted);
  std::vector<float> distances_sq_m2(n_wanted);
  const std::size_t n_found = impl_->index.knnSearch(query.data(), n_wanted, indices.data(), distances_sq_m2.data());
  std::vector<Neighbor> out(n_found);
  for (std::size_t i = 0; i < n_found; ++i) out[i] = {indices[i], distances_sq_m2[i]};
  return out;
}

std::vector<Neighbor> KdTree::WithinRadius(const Eigen::Vector3f& query, float radius_m) const {
  if (size() == 0 || !(radius_m >= 0.0F)) return {};
  const float radius_sq_m2 = radius_m * radius_m;
  std::vector<std::pair<std::uint32_t, float>> found;
  impl_->index.radiusSearch(query.data(), radius_sq_m2, found, nanoflann::SearchParams(32, 0.0F, true));
  std::vector<Neighbor> out;
  out.reserve(found.size());
  for (const auto& [index, distance_sq_m2] : found) out.push_back({index, distance_sq_m2});
  return out;
}

}  // namespace touchtrack
