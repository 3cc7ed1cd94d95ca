#include "touchtrack/core/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace touchtrack {
namespace {

float ExactDiameter(const std::vector<Eigen::Vector3f>& points) {
  float best_sq = 0.0F;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      best_sq = std::max(best_sq, (points[i] - points[j]).squaredNorm());
    }
  }
  return std::sqrt(best_sq);
}

}  // namespace

AxisAlignedBox BoundingBox(const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) return {};
  AxisAlignedBox box{points.front(), points.front()};
  for (const Eigen::Vector3f& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

float Diameter(const std::vector<Eigen::Vector3f>& points) {
  constexpr std::size_t kExactLimit = 4096;
  if (points.size() <= kExactLimit) return ExactDiameter(points);
  // The two ends of a diameter are both extreme along the direction joining them, so the
  // points extreme along a dense set of directions (a Fibonacci sphere) contain them or
  // points within a tiny angle of them.
  constexpr int kDirections = 1024;
  std::vector<std::size_t> candidates;
  candidates.reserve(2 * kDirections);
  const float golden = std::numbers::pi_v<float> * (3.0F - std::sqrt(5.0F));
  for (int k = 0; k < kDirections; ++k) {
    const float z = 1.0F - 2.0F * (static_cast<float>(k) + 0.5F) / static_cast<float>(kDirections);
    const float r = std::sqrt(1.0F - z * z);
    const float phi = golden * static_cast<float>(k);
    const Eigen::Vector3f direction(r * std::cos(phi), r * std::sin(phi), z);
    std::size_t lowest = 0;
    std::size_t highest = 0;
    float low = direction.dot(points[0]);
    float high = low;
    for (std::size_t i = 1; i < points.size(); ++i) {
      const float d = direction.dot(points[i]);
      if (d < low) { low = d; lowest = i; }
      if (d > high) { high = d; highest = i; }
    }
    candidates.push_back(lowest);
    candidates.push_back(highest);
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  std::vector<Eigen::Vector3f> extreme;
  extreme.reserve(candidates.size());
  for (std::size_t i : candidates) extreme.push_back(points[i]);
  return ExactDiameter(extreme);
}

std::size_t ExactPositionHash::operator()(const Eigen::Vector3f& p) const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over the three coordinates' bits
  for (int k = 0; k < 3; ++k) {
    h ^= std::bit_cast<std::uint32_t>(p[k] + 0.0F);  // + 0 turns -0 into +0
    h *= 1099511628211ULL;
  }
  return static_cast<std::size_t>(h);
}

std::vector<std::uint32_t> FirstIndexAtSamePosition(const std::vector<Eigen::Vector3f>& points) {
  std::vector<std::uint32_t> first(points.size());
  std::unordered_map<Eigen::Vector3f, std::uint32_t, ExactPositionHash> first_at;
  first_at.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    first[i] = first_at.emplace(points[i], static_cast<std::uint32_t>(i)).first->second;
  }
  return first;
}

std::vector<Eigen::Vector3f> AreaWeightedVertexNormals(const Mesh& mesh) {
  std::vector<Eigen::Vector3f> normals(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& face : mesh.faces) {
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(face[2])];
    const Eigen::Vector3f twice_area_normal = (b - a).cross(c - a);  // length = 2 × area
    for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(face[k])] += twice_area_normal;
  }
  for (Eigen::Vector3f& n : normals) {
    const float length = n.norm();
    n = length > 0.0F ? Eigen::Vector3f(n / length) : Eigen::Vector3f::Zero();
  }
  return normals;
}

}  // namespace touchtrack
