// PCA normals of an unorganised point set, oriented consistently over the k-NN graph
// (Hoppe, DeRose, Duchamp, McDonald, Stuetzle 1992, "Surface reconstruction from
// unorganized points", §3.3): a maximum spanning tree on |n_i · n_j| grown from a seed
// whose orientation is clear (the point farthest from the centroid, facing away from it).
#include "touchtrack/scene/normal_estimation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <utility>

#include <Eigen/Eigenvalues>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/kd_tree.h"

namespace touchtrack {
namespace {

// Unit eigenvector of the smallest eigenvalue of the neighbours' covariance.
Eigen::Vector3f PcaNormal(const std::vector<Eigen::Vector3f>& points, const std::vector<Neighbor>& neighbours) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Neighbor& nb : neighbours) mean += points[nb.index].cast<double>();
  mean /= static_cast<double>(neighbours.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Neighbor& nb : neighbours) {
    const Eigen::Vector3d d = points[nb.index].cast<double>() - mean;
    covariance.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigenvalues are sorted ascending; column 0 belongs to the smallest.
  Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>();
  const float length = normal.norm();
  return length > 0.0F ? Eigen::Vector3f(normal / length) : Eigen::Vector3f::UnitZ();
}

}  // namespace

std::vector<Eigen::Vector3f> EstimateNormalsPca(const std::vector<Eigen::Vector3f>& points,
                                                const PcaNormalParams& params) {
  const std::size_t n_points = points.size();
  if (n_points < 3) throw Error("fewer than 3 points; expected at least 3 to estimate normals");
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(params.n_neighbours, 3)), n_points);

  const KdTree tree(points);
  std::vector<Eigen::Vector3f> normals(n_points);
  // Adjacency of the k-NN graph, made symmetric (i lists j when either is among the other's k nearest).
  std::vector<std::vector<std::uint32_t>> adjacency(n_points);
  for (std::size_t i = 0; i < n_points; ++i) {
    const std::vector<Neighbor> neighbours = tree.Nearest(points[i], k);
    normals[i] = PcaNormal(points, neighbours);
    for (const Neighbor& nb : neighbours) {
      if (nb.index == i) continue;
      adjacency[i].push_back(nb.index);
      adjacency[nb.index].push_back(static_cast<std::uint32_t>(i));
    }
  }
  for (std::vector<std::uint32_t>& list : adjacency) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  Eigen::Vector3d centroid_sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) centroid_sum += p.cast<double>();
  const Eigen::Vector3f centroid = (centroid_sum / static_cast<double>(n_points)).cast<float>();

  // Connected components of the graph, so that each gets its own seed.
  std::vector<std::int32_t> component(n_points, -1);
  std::vector<std::uint32_t> seeds;  // per component: the member farthest from the centroid
  std::vector<std::uint32_t> stack;
  for (std::size_t start = 0; start < n_points; ++start) {
    if (component[start] >= 0) continue;
    const auto id = static_cast<std::int32_t>(seeds.size());
    std::uint32_t farthest = static_cast<std::uint32_t>(start);
    float farthest_sq = -1.0F;
    component[start] = id;
    stack.assign(1, static_cast<std::uint32_t>(start));
    while (!stack.empty()) {
      const std::uint32_t i = stack.back();
      stack.pop_back();
      const float d_sq = (points[i] - centroid).squaredNorm();
      if (d_sq > farthest_sq) {
        farthest_sq = d_sq;
        farthest = i;
      }
      for (const std::uint32_t j : adjacency[i]) {
        if (component[j] < 0) {
          component[j] = id;
          stack.push_back(j);
        }
      }
    }
    seeds.push_back(farthest);
  }

  // Prim's maximum spanning tree on |n_i · n_j| from each seed; each newly reached point
  // is flipped to agree with the tree neighbour it was reached from.
  struct Edge {
    float weight;
    std::uint32_t from;
    std::uint32_t to;
    bool operator<(const Edge& other) const { return weight < other.weight; }  // max-heap
  };
  std::vector<bool> oriented(n_points, false);
  std::priority_queue<Edge> frontier;
  for (const std::uint32_t seed : seeds) {
    if ((points[seed] - centroid).dot(normals[seed]) < 0.0F) normals[seed] = -normals[seed];
    oriented[seed] = true;
    for (const std::uint32_t j : adjacency[seed]) {
      frontier.push({std::abs(normals[seed].dot(normals[j])), seed, j});
    }
    while (!frontier.empty()) {
      const Edge edge = frontier.top();
      frontier.pop();
      if (oriented[edge.to]) continue;
      if (normals[edge.from].dot(normals[edge.to]) < 0.0F) normals[edge.to] = -normals[edge.to];
      oriented[edge.to] = true;
      for (const std::uint32_t j : adjacency[edge.to]) {
        if (!oriented[j]) frontier.push({std::abs(normals[edge.to].dot(normals[j])), edge.to, j});
      }
    }
  }
  return normals;
}

}  // namespace touchtrack
