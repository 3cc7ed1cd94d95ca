// Normals of an unorganised point set (a point-only scan), by PCA over neighbours.
#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/params.h"

namespace touchtrack {

struct PcaNormalParams {
  static constexpr std::string_view kStage = "scene.pca_normals";

  int n_neighbours = 16;  // points in each PCA: more smooths noise but rounds sharp edges

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("n_neighbours", n_neighbours, ParamRange{3, 256}, "points per PCA: more smooths noise, rounds edges");
  }
};

// Unit normals, oriented outwards: each points away from the centroid where that is clear,
// and the orientation is made consistent over the neighbour graph from there (Hoppe et al.
// 1992), so concave parts of an object keep outward normals. Requires >= 3 points.
[[nodiscard]] std::vector<Eigen::Vector3f> EstimateNormalsPca(const std::vector<Eigen::Vector3f>& points,
                                                              const PcaNormalParams& params = {});

}  // namespace touchtrack
