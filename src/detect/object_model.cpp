// Offline preparation (ALGORITHMS.md §2 "Offline, per model"):
//  1. check the input (points, normals, area, not all in one plane);
//  2. sample the surface uniformly by area (faces, not only vertices: the mug's handle
//     has faces inside the wall, and a coarse mesh has few vertices on big faces), then
//     thin to one sample per cell and normal direction (inner and outer walls thinner than
//     a cell keep both sides);
//  3. which samples each of ~160 viewing directions sees: an orthographic z-buffer of the
//     faces per view; samples no view sees nearly face-on (inside the wall) are dropped;
//  4. the pair table: every ordered pair of pair-table points of width d ± tolerance that
//     some view sees together, under its quantised descriptor (a CSR over dense keys);
//  5. the verification subsample, and per view its visible part in a seeded random order.
#include "touchtrack/detect/object_model.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "detect/pair_feature.h"
#include "touchtrack/core/error.h"
#include "touchtrack/scene/kd_tree.h"

namespace touchtrack {

using detect_detail::PairFeature;
using detect_detail::PairQuantiser;
using detect_detail::SplitMix64;

namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0F;

// ---- Fingerprint -------------------------------------------------------------------------

class Fnv1a {
 public:
  void Bytes(const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      hash_ ^= bytes[i];
      hash_ *= 1099511628211ULL;
    }
  }
  template <typename T>
  void Value(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    Bytes(&value, sizeof(T));
  }
  template <typename T>
  void Array(const std::vector<T>& values) {
    Value(static_cast<std::uint64_t>(values.size()));
    if (!values.empty()) Bytes(values.data(), values.size() * sizeof(T));
  }
  [[nodiscard]] std::uint64_t hash() const { return hash_; }

 private:
  std::uint64_t hash_ = 1469598103934665603ULL;
};

struct ParamsHasher {
  Fnv1a* hash;
  template <typename T>
  void operator()(std::string_view name, T& field, ParamRange, std::string_view) {
    hash->Bytes(name.data(), name.size());
    hash->Value(field);
  }
};

// ---- Input checks ------------------------------------------------------------------------

std::string Mm(float metres) {
  std::string text = std::to_string(metres * 1000.0F);
  return text.substr(0, text.find('.') + 2) + " mm";
}

void CheckInput(const Mesh& mesh, const PrepareParams& params) {
  if (mesh.vertices.empty()) throw Error("model: no points; expected a mesh or a point scan");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw Error("model: vertex " + std::to_string(i) + " has a non-finite coordinate; expected finite numbers");
    }
  }
  if (mesh.HasNormals() && mesh.normals.size() != mesh.vertices.size()) {
    throw Error("model: " + std::to_string(mesh.normals.size()) + " normals for " +
                std::to_string(mesh.vertices.size()) + " vertices; expected one per vertex");
  }
  if (mesh.HasFaces()) {
    const auto n = static_cast<int>(mesh.vertices.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Eigen::Vector3i& face = mesh.faces[f];
      if (face.minCoeff() < 0 || face.maxCoeff() >= n) {
        throw Error("model: face " + std::to_string(f) + " refers to a vertex outside [0, " + std::to_string(n) +
                    "); expected valid vertex indices");
      }
    }
  } else {
    if (mesh.vertices.size() < static_cast<std::size_t>(params.min_points)) {
      throw Error("model: " + std::to_string(mesh.vertices.size()) + " points; expected at least " +
                  std::to_string(params.min_points) + " (min_points) for a point-only model");
    }
    if (!mesh.HasNormals()) {
      throw Error("model: a point-only model without normals; expected a normal per point "
                  "(the model loader estimates them for scans)");
    }
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
      const float length = mesh.normals[i].norm();
      if (!std::isfinite(length) || length < 0.5F) {
        throw Error("model: normal " + std::to_string(i) + " is not a unit vector; expected unit normals");
      }
    }
  }
  // All points in one plane (or on one line, or at one point): the thickness along the
  // smallest principal axis.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : mesh.vertices) mean += p.cast<double>();
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : mesh.vertices) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    covariance.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3f thin_axis = solver.eigenvectors().col(0).cast<float>();
  float low = std::numeric_limits<float>::infinity();
  float high = -low;
  for (const Eigen::Vector3f& p : mesh.vertices) {
    const float t = thin_axis.dot(p);
    low = std::min(low, t);
    high = std::max(high, t);
  }
  const float diameter = Diameter(mesh.vertices);
  if (!(diameter > 0.0F)) throw Error("model: all points coincide; expected a 3D object");
  if (!(high - low >= params.min_thickness_ratio * diameter)) {
    throw Error("model: all " + std::to_string(mesh.vertices.size()) + " points lie in one plane (" + Mm(high - low) +
                " thick across " + Mm(diameter) + "); expected a 3D object (min_thickness_ratio " +
                std::to_string(params.min_thickness_ratio) + ")");
  }
}

// ---- Surface samples ---------------------------------------------------------------------

struct Oriented {
  Eigen::Vector3f p;
  Eigen::Vector3f n;
};

// Uniform by area: faces drawn in proportion to their area, uniform barycentric points.
std::vector<Oriented> SampleFaces(const Mesh& mesh, float spacing_m, std::uint64_t seed, float& area_m2) {
  std::vector<double> cumulative(mesh.faces.size());
  std::vector<Eigen::Vector3f> face_normals(mesh.faces.size());
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    const Eigen::Vector3f cross =
        (mesh.vertices[face[1]] - mesh.vertices[face[0]]).cross(mesh.vertices[face[2]] - mesh.vertices[face[0]]);
    const float twice_area = cross.norm();
    face_normals[f] = twice_area > 0.0F ? Eigen::Vector3f(cross / twice_area) : Eigen::Vector3f::Zero();
    total += 0.5 * static_cast<double>(twice_area);
    cumulative[f] = total;
  }
  area_m2 = static_cast<float>(total);
  if (!(total > 0.0)) throw Error("model: every face has zero area; expected a surface");
  // Eight candidates per spacing² cell: almost every cell the surface crosses gets one.
  const double wanted = 8.0 * total / (static_cast<double>(spacing_m) * static_cast<double>(spacing_m));
  const auto n_samples = static_cast<std::size_t>(std::clamp(wanted, 1000.0, 4.0e6));
  SplitMix64 rng(seed);
  std::vector<Oriented> samples;
  samples.reserve(n_samples);
  for (std::size_t s = 0; s < n_samples; ++s) {
    const double target = static_cast<double>(rng.Unit()) * total;
    std::size_t f = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) -
                                             cumulative.begin());
    f = std::min(f, cumulative.size() - 1);
    if (face_normals[f].squaredNorm() == 0.0F) continue;
    float r1 = rng.Unit();
    float r2 = rng.Unit();
    if (r1 + r2 > 1.0F) {
      r1 = 1.0F - r1;
      r2 = 1.0F - r2;
    }
    const Eigen::Vector3i& face = mesh.faces[f];
    const float r0 = 1.0F - r1 - r2;
    const Eigen::Vector3f p = r0 * mesh.vertices[face[0]] + r1 * mesh.vertices[face[1]] + r2 * mesh.vertices[face[2]];
    Eigen::Vector3f n = face_normals[f];
    if (mesh.HasNormals()) {
      const Eigen::Vector3f smooth = r0 * mesh.normals[face[0]] + r1 * mesh.normals[face[1]] + r2 * mesh.normals[face[2]];
      const float length = smooth.norm();
      if (length > 1e-3F && smooth.dot(n) > 0.0F) n = smooth / length;
    }
    samples.push_back({p, n});
  }
  return samples;
}

// The dominant axis and sign of a normal (0..5): samples of opposite walls never merge.
int NormalClass(const Eigen::Vector3f& n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return static_cast<int>(axis) * 2 + (n[axis] < 0.0F ? 1 : 0);
}

// One sample per (cell of size spacing_m, normal class): the first in input order.
std::vector<std::uint32_t> Thin(const std::vector<Oriented>& samples, float spacing_m) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(samples.size());
  const float inverse = 1.0F / spacing_m;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::uint64_t key = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const auto cell = static_cast<std::int64_t>(std::floor(samples[i].p[axis] * inverse)) + (std::int64_t{1} << 19);
      key = (key << 20U) | static_cast<std::uint64_t>(cell & ((std::int64_t{1} << 20) - 1));
    }
    key = (key << 3U) | static_cast<std::uint64_t>(NormalClass(samples[i].n));
    keyed.emplace_back(key, static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> kept;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) kept.push_back(keyed[i].second);
  }
  std::sort(kept.begin(), kept.end());  // back to input order
  return kept;
}

// ---- Views -------------------------------------------------------------------------------

// Vertices of an icosphere: the icosahedron's 12, each triangle split into four `levels` times.
std::vector<Eigen::Vector3f> IcosphereDirections(int levels) {
  const float t = (1.0F + std::sqrt(5.0F)) / 2.0F;
  std::vector<Eigen::Vector3f> vertices = {
      {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Eigen::Vector3f& v : vertices) v.normalize();
  std::vector<Eigen::Vector3i> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto middle = [&](int a, int b) {
      const std::pair<int, int> edge{std::min(a, b), std::max(a, b)};
      const auto found = midpoint.find(edge);
      if (found != midpoint.end()) return found->second;
      vertices.push_back((vertices[static_cast<std::size_t>(a)] + vertices[static_cast<std::size_t>(b)]).normalized());
      const int index = static_cast<int>(vertices.size()) - 1;
      midpoint.emplace(edge, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i& f : faces) {
      const int ab = middle(f[0], f[1]);
      const int bc = middle(f[1], f[2]);
      const int ca = middle(f[2], f[0]);
      finer.emplace_back(f[0], ab, ca);
      finer.emplace_back(f[1], bc, ab);
      finer.emplace_back(f[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    faces = std::move(finer);
  }
  return vertices;
}

// An orthographic depth buffer seen from direction `towards_camera` (height = dot with it).
class OrthoBuffer {
 public:
  OrthoBuffer(const Eigen::Vector3f& center, float radius_m, float cell_m)
      : center_(center), cell_(cell_m), inverse_cell_(1.0F / cell_m),
        size_(static_cast<int>(std::ceil(2.0F * radius_m / cell_m)) + 4),  // radius_m includes any margin
        height_(static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_)) {}

  void Reset(const Eigen::Vector3f& towards_camera) {
    dir_ = towards_camera;
    axis_a_ = towards_camera.unitOrthogonal();
    axis_b_ = towards_camera.cross(axis_a_);
    std::fill(height_.begin(), height_.end(), -std::numeric_limits<float>::infinity());
  }

  // Grid coordinates (cell units, cell (i, j) has its centre at (i + 0.5, j + 0.5)) and height.
  [[nodiscard]] Eigen::Vector3f Grid(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f q = p - center_;
    const float half = 0.5F * static_cast<float>(size_);
    return {axis_a_.dot(q) * inverse_cell_ + half, axis_b_.dot(q) * inverse_cell_ + half, dir_.dot(q)};
  }

  void Triangle(const Eigen::Vector3f& g0, const Eigen::Vector3f& g1, const Eigen::Vector3f& g2) {
    const float area = Edge(g0, g1, g2.x(), g2.y());
    if (area == 0.0F || !std::isfinite(area)) return;
    const int x_lo = std::max(0, static_cast<int>(std::ceil(std::min({g0.x(), g1.x(), g2.x()}) - 0.5F)));
    const int x_hi = std::min(size_ - 1, static_cast<int>(std::floor(std::max({g0.x(), g1.x(), g2.x()}) - 0.5F)));
    const int y_lo = std::max(0, static_cast<int>(std::ceil(std::min({g0.y(), g1.y(), g2.y()}) - 0.5F)));
    const int y_hi = std::min(size_ - 1, static_cast<int>(std::floor(std::max({g0.y(), g1.y(), g2.y()}) - 0.5F)));
    const float inverse_area = 1.0F / area;
    constexpr float kSlack = -1e-5F;  // inclusive edges: no gaps between neighbours
    for (int y = y_lo; y <= y_hi; ++y) {
      const float py = static_cast<float>(y) + 0.5F;
      for (int x = x_lo; x <= x_hi; ++x) {
        const float px = static_cast<float>(x) + 0.5F;
        const float b0 = Edge(g1, g2, px, py) * inverse_area;
        const float b1 = Edge(g2, g0, px, py) * inverse_area;
        const float b2 = 1.0F - b0 - b1;
        if (b0 < kSlack || b1 < kSlack || b2 < kSlack) continue;
        const float h = b0 * g0.z() + b1 * g1.z() + b2 * g2.z();
        float& cell = height_[Index(x, y)];
        cell = std::max(cell, h);
      }
    }
  }

  // A tangent-plane disc of radius_m (point-only models).
  void Splat(const Eigen::Vector3f& g, const Eigen::Vector3f& n, float radius_m) {
    const float n_dir = n.dot(dir_);
    if (n_dir < 0.2F) return;  // grazing or facing away: hides nothing reliably
    const float slope_a = -n.dot(axis_a_) / n_dir * cell_;  // height change per cell along a
    const float slope_b = -n.dot(axis_b_) / n_dir * cell_;
    const float r_cells = radius_m * inverse_cell_;
    const int x_lo = std::max(0, static_cast<int>(std::ceil(g.x() - r_cells - 0.5F)));
    const int x_hi = std::min(size_ - 1, static_cast<int>(std::floor(g.x() + r_cells - 0.5F)));
    const int y_lo = std::max(0, static_cast<int>(std::ceil(g.y() - r_cells - 0.5F)));
    const int y_hi = std::min(size_ - 1, static_cast<int>(std::floor(g.y() + r_cells - 0.5F)));
    for (int y = y_lo; y <= y_hi; ++y) {
      const float dy = static_cast<float>(y) + 0.5F - g.y();
      for (int x = x_lo; x <= x_hi; ++x) {
        const float dx = static_cast<float>(x) + 0.5F - g.x();
        if (dx * dx + dy * dy > r_cells * r_cells) continue;
        float& cell = height_[Index(x, y)];
        cell = std::max(cell, g.z() + slope_a * dx + slope_b * dy);
      }
    }
  }

  // The highest surface at the cell under grid point g (-inf where none).
  [[nodiscard]] float HeightAt(const Eigen::Vector3f& g) const {
    const int x = std::clamp(static_cast<int>(std::floor(g.x())), 0, size_ - 1);
    const int y = std::clamp(static_cast<int>(std::floor(g.y())), 0, size_ - 1);
    return height_[Index(x, y)];
  }
  // Points just outside the silhouette: from each boundary cell (covered, with an uncovered
  // 4-neighbour), margin_cells outward (towards the uncovered cells around it), at the
  // boundary's height; at most max_probes of them, a seeded random choice.
  [[nodiscard]] std::vector<Eigen::Vector3f> ContourProbes(float margin_cells, std::size_t max_probes,
                                                           SplitMix64& rng) const {
    const auto covered = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < size_ && y < size_ && std::isfinite(height_[Index(x, y)]);
    };
    std::vector<Eigen::Vector3f> probes;
    const float half = 0.5F * static_cast<float>(size_);
    for (int y = 0; y < size_; ++y) {
      for (int x = 0; x < size_; ++x) {
        if (!covered(x, y)) continue;
        if (covered(x + 1, y) && covered(x - 1, y) && covered(x, y + 1) && covered(x, y - 1)) continue;
        Eigen::Vector2f outward = Eigen::Vector2f::Zero();
        for (int dy = -2; dy <= 2; ++dy) {
          for (int dx = -2; dx <= 2; ++dx) {
            if (!covered(x + dx, y + dy)) outward += Eigen::Vector2f(static_cast<float>(dx), static_cast<float>(dy));
          }
        }
        if (outward.squaredNorm() < 1e-6F) continue;
        outward.normalize();
        const Eigen::Vector2f centre(static_cast<float>(x) + 0.5F, static_cast<float>(y) + 0.5F);
        const Eigen::Vector2f probe = centre + margin_cells * outward;
        const Eigen::Vector2f middle = centre + 0.5F * margin_cells * outward;
        const auto cell_x = [](float g) { return static_cast<int>(std::floor(g)); };
        if (covered(cell_x(probe.x()), cell_x(probe.y())) || covered(cell_x(middle.x()), cell_x(middle.y()))) continue;
        if (probe.x() < 0.0F || probe.y() < 0.0F || probe.x() >= static_cast<float>(size_) ||
            probe.y() >= static_cast<float>(size_)) {
          continue;
        }
        const float h = height_[Index(x, y)];
        probes.push_back(center_ + axis_a_ * ((probe.x() - half) * cell_) + axis_b_ * ((probe.y() - half) * cell_) +
                         dir_ * h);
      }
    }
    for (std::size_t i = probes.size(); i > 1; --i) std::swap(probes[i - 1], probes[rng.Below(i)]);
    if (probes.size() > max_probes) probes.resize(max_probes);
    return probes;
  }

  // The highest surface interpolated bilinearly at g between the four nearest cell centres
  // (the cell's own value where one of them is empty): follows a tilted surface within a
  // cell, so that what lies a millimetre under it is told apart.
  [[nodiscard]] float HeightInterpolated(const Eigen::Vector3f& g) const {
    const float fx = g.x() - 0.5F;
    const float fy = g.y() - 0.5F;
    const int x0 = static_cast<int>(std::floor(fx));
    const int y0 = static_cast<int>(std::floor(fy));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= size_ || y0 + 1 >= size_) return HeightAt(g);
    const float h00 = height_[Index(x0, y0)];
    const float h10 = height_[Index(x0 + 1, y0)];
    const float h01 = height_[Index(x0, y0 + 1)];
    const float h11 = height_[Index(x0 + 1, y0 + 1)];
    if (!std::isfinite(h00) || !std::isfinite(h10) || !std::isfinite(h01) || !std::isfinite(h11)) return HeightAt(g);
    const float tx = fx - static_cast<float>(x0);
    const float ty = fy - static_cast<float>(y0);
    return (1.0F - ty) * ((1.0F - tx) * h00 + tx * h10) + ty * ((1.0F - tx) * h01 + tx * h11);
  }

  [[nodiscard]] const Eigen::Vector3f& dir() const { return dir_; }
  [[nodiscard]] float cell() const { return cell_; }

 private:
  static float Edge(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float px, float py) {
    return (b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x());
  }
  [[nodiscard]] std::size_t Index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(size_) + static_cast<std::size_t>(x);
  }

  Eigen::Vector3f center_;
  float cell_;
  float inverse_cell_;
  int size_;
  std::vector<float> height_;
  Eigen::Vector3f dir_ = Eigen::Vector3f::UnitZ();
  Eigen::Vector3f axis_a_ = Eigen::Vector3f::UnitX();
  Eigen::Vector3f axis_b_ = Eigen::Vector3f::UnitY();
};

struct ViewsSeen {
  std::vector<std::uint8_t> visible;                   // [v * n + i] != 0 when view v sees sample i
  std::vector<std::vector<Eigen::Vector3f>> contours;  // per view: probes just outside the silhouette
};

ViewsSeen Visibility(const Mesh& mesh, const std::vector<Oriented>& samples, const std::vector<Eigen::Vector3f>& views,
                     const Eigen::Vector3f& center, float radius_m, float spacing_m, float max_view_angle_deg,
                     float keep_view_angle_deg, float contour_margin_m, std::size_t n_contour_probes,
                     std::uint64_t seed) {
  const std::size_t n = samples.size();
  ViewsSeen seen;
  std::vector<std::uint8_t>& visible = seen.visible;
  visible.assign(views.size() * n, 0);
  const float cell_m = 0.5F * spacing_m;
  OrthoBuffer buffer(center, radius_m + contour_margin_m + 2.0F * cell_m, cell_m);
  SplitMix64 rng(seed ^ 0xC0A70ULL);
  const float min_cos = std::cos(max_view_angle_deg * kDegToRad);
  const float max_tan = std::tan(max_view_angle_deg * kDegToRad);
  const float keep_cos = std::cos(std::min(keep_view_angle_deg, max_view_angle_deg) * kDegToRad);
  std::vector<Eigen::Vector3f> grid(mesh.vertices.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    buffer.Reset(views[v]);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) grid[i] = buffer.Grid(mesh.vertices[i]);
    if (mesh.HasFaces()) {
      for (const Eigen::Vector3i& f : mesh.faces) buffer.Triangle(grid[f[0]], grid[f[1]], grid[f[2]]);
    } else {
      for (std::size_t i = 0; i < mesh.vertices.size(); ++i) buffer.Splat(grid[i], mesh.normals[i], spacing_m);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const float cosine = samples[i].n.dot(views[v]);
      if (cosine < min_cos) continue;
      const Eigen::Vector3f g = buffer.Grid(samples[i].p);
      // The sample's own surface at the cell centre differs from its height by at most
      // 0.71 cell × tan(incidence); what lies farther below is hidden.
      const float tangent = std::min(max_tan, std::sqrt(std::max(0.0F, 1.0F - cosine * cosine)) / cosine);
      const float tolerance = buffer.cell() * (0.25F + 0.75F * tangent);
      // 2: seen nearly face-on (a sample is kept only when some view sees it so: at grazing
      // views the buffer cannot tell a surface from what lies just under it); 1: seen.
      if (buffer.HeightAt(g) - g.z() <= tolerance) {
        const float keep_tolerance = buffer.cell() * (0.2F + 0.2F * tangent);
        visible[v * n + i] = cosine >= keep_cos && buffer.HeightInterpolated(g) - g.z() <= keep_tolerance ? 2 : 1;
      }
    }
    seen.contours.push_back(buffer.ContourProbes(contour_margin_m / cell_m, n_contour_probes, rng));
  }
  return seen;
}

// ---- Cache file --------------------------------------------------------------------------

constexpr char kMagic[8] = {'T', 'T', 'D', 'E', 'T', 'M', 'D', 'L'};

class Writer {
 public:
  template <typename T>
  void Value(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* bytes = reinterpret_cast<const char*>(&value);
    buffer_.insert(buffer_.end(), bytes, bytes + sizeof(T));
  }
  template <typename T>
  void Array(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    Value(static_cast<std::uint64_t>(values.size()));
    const auto* bytes = reinterpret_cast<const char*>(values.data());
    buffer_.insert(buffer_.end(), bytes, bytes + values.size() * sizeof(T));
  }
  // Eigen vectors are not trivially copyable: written as their three floats.
  void Value(const Eigen::Vector3f& value) {
    for (int k = 0; k < 3; ++k) Value(value[k]);
  }
  void Array(const std::vector<Eigen::Vector3f>& values) {
    Value(static_cast<std::uint64_t>(values.size()));
    for (const Eigen::Vector3f& v : values) Value(v);
  }
  [[nodiscard]] const std::vector<char>& buffer() const { return buffer_; }

 private:
  std::vector<char> buffer_;
};

class Reader {
 public:
  Reader(std::vector<char> data, std::filesystem::path path) : data_(std::move(data)), path_(std::move(path)) {}
  template <typename T>
  T Value(std::string_view what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (data_.size() - offset_ < sizeof(T)) throw Truncated(what);
    T value;
    std::memcpy(&value, data_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  template <typename T>
  std::vector<T> Array(std::string_view what) {
    const auto n = Value<std::uint64_t>(what);
    if (n > (data_.size() - offset_) / sizeof(T)) throw Truncated(what);
    std::vector<T> values(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(values.data(), data_.data() + offset_, static_cast<std::size_t>(n) * sizeof(T));
    offset_ += static_cast<std::size_t>(n) * sizeof(T);
    return values;
  }
  Eigen::Vector3f Vector(std::string_view what) {
    Eigen::Vector3f v;
    for (int k = 0; k < 3; ++k) v[k] = Value<float>(what);
    return v;
  }
  std::vector<Eigen::Vector3f> Vectors(std::string_view what) {
    const auto n = Value<std::uint64_t>(what);  // n, then 3n floats
    if (n > (data_.size() - offset_) / (3 * sizeof(float))) throw Truncated(what);
    std::vector<Eigen::Vector3f> values(static_cast<std::size_t>(n));
    for (Eigen::Vector3f& v : values) v = Vector(what);
    return values;
  }
  [[nodiscard]] bool AtEnd() const { return offset_ == data_.size(); }
  [[nodiscard]] Error Truncated(std::string_view what) const {
    return FileError(path_, "truncated at " + std::string(what) + "; expected a complete touchtrack model cache");
  }

 private:
  std::vector<char> data_;
  std::filesystem::path path_;
  std::size_t offset_ = 0;
};

struct ParamsWriter {
  Writer* out;
  template <typename T>
  void operator()(std::string_view, T& field, ParamRange, std::string_view) {
    out->Value(field);
  }
};
struct ParamsReader {
  Reader* in;
  template <typename T>
  void operator()(std::string_view name, T& field, ParamRange, std::string_view) {
    field = in->Value<T>(name);
  }
};

// CSR offsets: start at 0, never decrease, end at n_items.
bool ValidOffsets(const std::vector<std::uint32_t>& start, std::size_t n_items) {
  if (start.empty() || start.front() != 0 || start.back() != n_items) return false;
  return std::is_sorted(start.begin(), start.end());
}

}  // namespace

std::size_t PreparedModel::NearestView(const Eigen::Vector3f& towards_camera_model) const {
  std::size_t best = 0;
  float best_dot = -std::numeric_limits<float>::infinity();
  for (std::size_t v = 0; v < view_directions_model.size(); ++v) {
    const float dot = view_directions_model[v].dot(towards_camera_model);
    if (dot > best_dot) {
      best_dot = dot;
      best = v;
    }
  }
  return best;
}

float PreparedModel::SurfaceDistanceM(const Eigen::Vector3f& p_model) const {
  const Eigen::Vector3f cell = (p_model - box_min_model) / surface_distance_cell_m;
  if (!((cell.array() >= 0.0F).all())) return std::numeric_limits<float>::infinity();
  const int x = static_cast<int>(cell.x());
  const int y = static_cast<int>(cell.y());
  const int z = static_cast<int>(cell.z());
  if (x >= surface_distance_size.x() || y >= surface_distance_size.y() || z >= surface_distance_size.z()) {
    return std::numeric_limits<float>::infinity();
  }
  const std::size_t index =
      (static_cast<std::size_t>(z) * static_cast<std::size_t>(surface_distance_size.y()) + static_cast<std::size_t>(y)) *
          static_cast<std::size_t>(surface_distance_size.x()) +
      static_cast<std::size_t>(x);
  return static_cast<float>(surface_distance[index]) * surface_distance_unit_m;
}

std::uint64_t ModelFingerprint(const Mesh& mesh, const PrepareParams& params) {
  Fnv1a hash;
  hash.Value(kPreparedModelFormatVersion);
  hash.Array(mesh.vertices);
  hash.Array(mesh.normals);
  hash.Array(mesh.faces);
  PrepareParams copy = params;
  ParamsHasher hasher{&hash};
  copy.VisitFields(hasher);
  return hash.hash();
}

PreparedModel Prepare(const Mesh& mesh, const PrepareParams& params) {
  const auto start_time = std::chrono::steady_clock::now();
  CheckInput(mesh, params);

  PreparedModel model;
  model.params = params;
  model.fingerprint = ModelFingerprint(mesh, params);
  model.n_input_points = mesh.vertices.size();
  const AxisAlignedBox box = BoundingBox(mesh.vertices);
  model.center_model = box.Center();
  model.box_min_model = box.min;
  model.box_max_model = box.max;
  for (const Eigen::Vector3f& p : mesh.vertices) {
    model.radius_m = std::max(model.radius_m, (p - model.center_model).norm());
  }
  model.diameter_m = Diameter(mesh.vertices);
  model.sample_spacing_m = params.sample_spacing_ratio * model.diameter_m;
  model.pair_width_m = params.pair_width_ratio * model.diameter_m;
  model.pair_tolerance_m = params.pair_width_tolerance_ratio * model.pair_width_m;

  // 2. Surface samples, thinned.
  std::vector<Oriented> candidates;
  if (mesh.HasFaces()) {
    candidates = SampleFaces(mesh, model.sample_spacing_m, params.seed, model.surface_area_m2);
  } else {
    candidates.reserve(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      candidates.push_back({mesh.vertices[i], mesh.normals[i].normalized()});
    }
  }
  std::vector<Oriented> samples;
  for (std::uint32_t i : Thin(candidates, model.sample_spacing_m)) samples.push_back(candidates[i]);
  if (!mesh.HasFaces()) {
    model.surface_area_m2 = static_cast<float>(samples.size()) * model.sample_spacing_m * model.sample_spacing_m;
  }

  // 3. Views and visibility; samples no view sees are dropped.
  model.view_directions_model = IcosphereDirections(params.view_subdivisions);
  const std::size_t n_views = model.view_directions_model.size();
  const float contour_margin_m = params.contour_margin_ratio * model.diameter_m;
  ViewsSeen seen = Visibility(mesh, samples, model.view_directions_model, model.center_model, model.radius_m,
                              model.sample_spacing_m, params.max_view_angle_deg, params.keep_view_angle_deg,
                              contour_margin_m,
                              static_cast<std::size_t>(params.n_contour_probes), params.seed);
  const std::vector<std::uint8_t>& visible = seen.visible;
  model.contour_start.assign(1, 0);
  for (const std::vector<Eigen::Vector3f>& probes : seen.contours) {
    model.contour_points.insert(model.contour_points.end(), probes.begin(), probes.end());
    model.contour_start.push_back(static_cast<std::uint32_t>(model.contour_points.size()));
  }
  const std::size_t n_all = samples.size();
  std::vector<std::uint32_t> new_index(n_all, UINT32_MAX);
  const std::size_t n_words = (n_views + 63) / 64;
  std::vector<std::uint64_t> seen_by;  // n_words per kept sample
  for (std::size_t i = 0; i < n_all; ++i) {
    bool any = false;
    // A scan's points were measured from outside, with noise the face-on test would take for
    // a surface hidden just under another: any view seeing it keeps a point of a scan.
    const std::uint8_t keep_level = mesh.HasFaces() ? 2 : 1;
    for (std::size_t v = 0; v < n_views && !any; ++v) any = visible[v * n_all + i] >= keep_level;
    if (!any) continue;
    new_index[i] = static_cast<std::uint32_t>(model.points_model.size());
    model.points_model.push_back(samples[i].p);
    model.normals_model.push_back(samples[i].n);
    for (std::size_t w = 0; w < n_words; ++w) {
      std::uint64_t word = 0;
      for (std::size_t b = 0; b < 64 && w * 64 + b < n_views; ++b) {
        if (visible[(w * 64 + b) * n_all + i] != 0) word |= std::uint64_t{1} << b;
      }
      seen_by.push_back(word);
    }
  }
  const std::size_t n_dense = model.points_model.size();
  if (n_dense < 10) {
    throw Error("model: only " + std::to_string(n_dense) + " surface samples are visible from outside; expected a "
                "solid object at least a few sample spacings wide");
  }
  const float area_per_sample = model.surface_area_m2 / static_cast<float>(n_all);
  model.view_start.assign(1, 0);
  std::vector<float> visible_areas;
  for (std::size_t v = 0; v < n_views; ++v) {
    for (std::size_t i = 0; i < n_all; ++i) {
      if (visible[v * n_all + i] != 0 && new_index[i] != UINT32_MAX) model.view_points.push_back(new_index[i]);
    }
    model.view_start.push_back(static_cast<std::uint32_t>(model.view_points.size()));
    visible_areas.push_back(static_cast<float>(model.view_start[v + 1] - model.view_start[v]) * area_per_sample);
  }
  std::nth_element(visible_areas.begin(), visible_areas.begin() + static_cast<std::ptrdiff_t>(n_views / 2),
                   visible_areas.end());
  model.median_visible_area_m2 = visible_areas[n_views / 2];

  std::vector<Oriented> dense(n_dense);
  for (std::size_t i = 0; i < n_dense; ++i) dense[i] = {model.points_model[i], model.normals_model[i]};

  // 4. The pair table over a coarser subset of the dense samples.
  const std::vector<std::uint32_t> pair_points = Thin(dense, params.pair_spacing_ratio * model.diameter_m);
  PairQuantiser quantiser;
  quantiser.min_width_m = model.pair_width_m - model.pair_tolerance_m;
  quantiser.width_range_m = 2.0F * model.pair_tolerance_m;
  quantiser.n_distance_bins = params.n_distance_bins;
  quantiser.angle_step_rad = params.angle_step_deg * kDegToRad;
  quantiser.n_angle_bins = static_cast<int>(std::ceil(180.0F / params.angle_step_deg - 1e-4F));
  model.n_angle_bins = quantiser.n_angle_bins;
  std::vector<Eigen::Vector3f> pair_positions;
  pair_positions.reserve(pair_points.size());
  for (std::uint32_t i : pair_points) pair_positions.push_back(model.points_model[i]);
  const KdTree tree(pair_positions);
  const float min_width = model.pair_width_m - model.pair_tolerance_m;
  const float max_width = model.pair_width_m + model.pair_tolerance_m;
  std::vector<std::pair<std::uint32_t, ModelPair>> keyed;
  for (std::size_t a = 0; a < pair_points.size(); ++a) {
    const std::uint32_t u = pair_points[a];
    for (const Neighbor& nb : tree.WithinRadius(pair_positions[a], max_width)) {
      if (nb.distance_sq_m2 < min_width * min_width) continue;
      const std::uint32_t v = pair_points[nb.index];
      if (u == v) continue;
      bool together = false;  // some view sees both
      for (std::size_t w = 0; w < n_words && !together; ++w) {
        together = (seen_by[u * n_words + w] & seen_by[v * n_words + w]) != 0;
      }
      if (!together) continue;
      PairFeature feature;
      if (!detect_detail::ComputePairFeature(model.points_model[u], model.normals_model[u], model.points_model[v],
                                             model.normals_model[v], feature)) {
        continue;
      }
      const int key = quantiser.Key(quantiser.DistanceBin(quantiser.WidthUnit(feature.width_m)),
                                    quantiser.AngleBin(feature.angle_normals_rad), quantiser.AngleBin(feature.angle_u_rad),
                                    quantiser.AngleBin(feature.angle_v_rad));
      keyed.emplace_back(static_cast<std::uint32_t>(key), ModelPair{u, v, quantiser.Descriptor(feature)});
    }
  }
  // Counting sort into the CSR table (stable: the order within a bucket follows the points).
  model.bucket_start.assign(static_cast<std::size_t>(quantiser.n_keys()) + 1, 0);
  for (const auto& [key, pair] : keyed) ++model.bucket_start[key + 1];
  for (std::size_t k = 1; k < model.bucket_start.size(); ++k) model.bucket_start[k] += model.bucket_start[k - 1];
  model.pairs.resize(keyed.size());
  {
    std::vector<std::uint32_t> fill(model.bucket_start.begin(), model.bucket_start.end() - 1);
    for (const auto& [key, pair] : keyed) model.pairs[fill[key]++] = pair;
  }

  // 5. The verification subsample: thinned to about n_verify_points over the surface, and
  // per view its visible part in a seeded random order (a prefix is a fair quick test).
  const float verify_spacing =
      std::sqrt(model.surface_area_m2 / static_cast<float>(std::max(params.n_verify_points, 1)));
  const std::vector<std::uint32_t> verify_set = Thin(dense, std::max(verify_spacing, model.sample_spacing_m));
  std::vector<std::uint8_t> in_verify(n_dense, 0);
  for (std::uint32_t i : verify_set) in_verify[i] = 1;
  SplitMix64 rng(params.seed ^ 0x5EEDF00DULL);
  model.verify_start.assign(1, 0);
  for (std::size_t v = 0; v < n_views; ++v) {
    const std::size_t begin = model.verify_points.size();
    for (std::uint32_t k = model.view_start[v]; k < model.view_start[v + 1]; ++k) {
      if (in_verify[model.view_points[k]] != 0) model.verify_points.push_back(model.view_points[k]);
    }
    const std::size_t count = model.verify_points.size() - begin;
    for (std::size_t i = count; i > 1; --i) {  // Fisher–Yates
      std::swap(model.verify_points[begin + i - 1], model.verify_points[begin + rng.Below(i)]);
    }
    model.verify_start.push_back(static_cast<std::uint32_t>(model.verify_points.size()));
  }
  // 6. Verification normals at the scene's scale.
  {
    const KdTree dense_tree(model.points_model);
    const auto n_levels = static_cast<std::size_t>(params.n_smooth_levels);
    model.smooth_normals.assign(n_levels * n_dense, Eigen::Vector3f::Zero());
    for (std::uint32_t i : verify_set) {
      float radius = params.smooth_normal_radius_m;
      for (std::size_t level = 0; level < n_levels; ++level, radius *= 1.3F) {
        const std::vector<Neighbor> near = dense_tree.WithinRadius(model.points_model[i], radius);
        Eigen::Vector3f normal = model.normals_model[i];
        if (near.size() >= 6) {
          Eigen::Vector3d mean = Eigen::Vector3d::Zero();
          for (const Neighbor& nb : near) mean += model.points_model[nb.index].cast<double>();
          mean /= static_cast<double>(near.size());
          Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
          for (const Neighbor& nb : near) {
            const Eigen::Vector3d d = model.points_model[nb.index].cast<double>() - mean;
            covariance.noalias() += d * d.transpose();
          }
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
          const Eigen::Vector3f pca = solver.eigenvectors().col(0).cast<float>().normalized();
          if (pca.allFinite()) normal = pca.dot(model.normals_model[i]) >= 0.0F ? pca : Eigen::Vector3f(-pca);
        }
        model.smooth_normals[level * n_dense + i] = normal;
      }
    }
  }

  // 7. The distance field over the bounding box.
  {
    model.surface_distance_cell_m = model.sample_spacing_m;
    model.surface_distance_unit_m = 0.25F * model.sample_spacing_m;
    const Eigen::Vector3f extent = model.box_max_model - model.box_min_model;
    for (int axis = 0; axis < 3; ++axis) {
      model.surface_distance_size[axis] =
          std::max(1, static_cast<int>(std::ceil(extent[axis] / model.surface_distance_cell_m)));
    }
    const KdTree dense_tree(model.points_model);
    const Eigen::Vector3i& size = model.surface_distance_size;
    model.surface_distance.resize(static_cast<std::size_t>(size.x()) * static_cast<std::size_t>(size.y()) *
                                  static_cast<std::size_t>(size.z()));
    std::size_t index = 0;
    for (int z = 0; z < size.z(); ++z) {
      for (int y = 0; y < size.y(); ++y) {
        for (int x = 0; x < size.x(); ++x) {
          const Eigen::Vector3f centre =
              model.box_min_model + model.surface_distance_cell_m * Eigen::Vector3f(static_cast<float>(x) + 0.5F,
                                                                                   static_cast<float>(y) + 0.5F,
                                                                                   static_cast<float>(z) + 0.5F);
          const float distance = std::sqrt(dense_tree.Nearest(centre, 1).front().distance_sq_m2);
          model.surface_distance[index++] =
              static_cast<std::uint8_t>(std::min(255.0F, std::round(distance / model.surface_distance_unit_m)));
        }
      }
    }
  }
  model.prepare_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return model;
}

void SavePreparedModel(const PreparedModel& model, const std::filesystem::path& path) {
  Writer out;
  out.Value(kMagic);
  out.Value(kPreparedModelFormatVersion);
  out.Value(model.fingerprint);
  PrepareParams params = model.params;
  ParamsWriter params_writer{&out};
  params.VisitFields(params_writer);
  out.Value(model.diameter_m);
  out.Value(model.center_model);
  out.Value(model.box_min_model);
  out.Value(model.box_max_model);
  out.Value(model.radius_m);
  out.Value(model.sample_spacing_m);
  out.Value(model.pair_width_m);
  out.Value(model.pair_tolerance_m);
  out.Value(model.surface_area_m2);
  out.Value(model.median_visible_area_m2);
  out.Value(static_cast<std::uint64_t>(model.n_input_points));
  out.Array(model.points_model);
  out.Array(model.normals_model);
  out.Value(model.n_angle_bins);
  out.Array(model.bucket_start);
  out.Array(model.pairs);
  out.Array(model.view_directions_model);
  out.Array(model.view_start);
  out.Array(model.view_points);
  out.Array(model.verify_start);
  out.Array(model.verify_points);
  out.Array(model.contour_start);
  out.Array(model.contour_points);
  out.Array(model.smooth_normals);
  out.Value(model.surface_distance_cell_m);
  out.Value(model.surface_distance_unit_m);
  for (int axis = 0; axis < 3; ++axis) out.Value(model.surface_distance_size[axis]);
  out.Array(model.surface_distance);
  out.Value(kMagic);  // end marker: a file cut at an array boundary is still caught
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw FileError(path, "cannot be opened for writing; expected a writable model cache path");
  file.write(out.buffer().data(), static_cast<std::streamsize>(out.buffer().size()));
  if (!file) throw FileError(path, "could not be written completely");
}

PreparedModel LoadPreparedModel(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw FileError(path, "cannot be opened; expected a touchtrack model cache");
  std::vector<char> data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  Reader in(std::move(data), path);
  const auto magic = in.Value<std::array<char, 8>>("magic");
  if (std::memcmp(magic.data(), kMagic, sizeof(kMagic)) != 0) {
    throw FileError(path, "is not a touchtrack model cache (bad magic); expected a file written by SavePreparedModel");
  }
  const auto version = in.Value<std::uint32_t>("version");
  if (version != kPreparedModelFormatVersion) {
    throw FileError(path, "is a model cache of format version " + std::to_string(version) + "; expected version " +
                              std::to_string(kPreparedModelFormatVersion));
  }
  PreparedModel model;
  model.fingerprint = in.Value<std::uint64_t>("fingerprint");
  ParamsReader params_reader{&in};
  model.params.VisitFields(params_reader);
  model.diameter_m = in.Value<float>("diameter_m");
  model.center_model = in.Vector("center_model");
  model.box_min_model = in.Vector("box_min_model");
  model.box_max_model = in.Vector("box_max_model");
  model.radius_m = in.Value<float>("radius_m");
  model.sample_spacing_m = in.Value<float>("sample_spacing_m");
  model.pair_width_m = in.Value<float>("pair_width_m");
  model.pair_tolerance_m = in.Value<float>("pair_tolerance_m");
  model.surface_area_m2 = in.Value<float>("surface_area_m2");
  model.median_visible_area_m2 = in.Value<float>("median_visible_area_m2");
  model.n_input_points = static_cast<std::size_t>(in.Value<std::uint64_t>("n_input_points"));
  model.points_model = in.Vectors("points_model");
  model.normals_model = in.Vectors("normals_model");
  model.n_angle_bins = in.Value<int>("n_angle_bins");
  model.bucket_start = in.Array<std::uint32_t>("bucket_start");
  model.pairs = in.Array<ModelPair>("pairs");
  model.view_directions_model = in.Vectors("view_directions_model");
  model.view_start = in.Array<std::uint32_t>("view_start");
  model.view_points = in.Array<std::uint32_t>("view_points");
  model.verify_start = in.Array<std::uint32_t>("verify_start");
  model.verify_points = in.Array<std::uint32_t>("verify_points");
  model.contour_start = in.Array<std::uint32_t>("contour_start");
  model.contour_points = in.Vectors("contour_points");
  model.smooth_normals = in.Vectors("smooth_normals");
  model.surface_distance_cell_m = in.Value<float>("surface_distance_cell_m");
  model.surface_distance_unit_m = in.Value<float>("surface_distance_unit_m");
  for (int axis = 0; axis < 3; ++axis) model.surface_distance_size[axis] = in.Value<int>("surface_distance_size");
  model.surface_distance = in.Array<std::uint8_t>("surface_distance");
  const auto end = in.Value<std::array<char, 8>>("end marker");
  if (std::memcmp(end.data(), kMagic, sizeof(kMagic)) != 0 || !in.AtEnd()) {
    throw FileError(path, "has a bad end marker; expected a complete touchtrack model cache");
  }
  // Consistency: every index in range, every table adding up, every number finite.
  const std::size_t n = model.points_model.size();
  const auto inconsistent = [&](std::string_view what) {
    return FileError(path, "is inconsistent (" + std::string(what) + "); expected a model cache written by touchtrack");
  };
  if (n == 0 || model.normals_model.size() != n) throw inconsistent("points and normals");
  for (std::size_t i = 0; i < n; ++i) {
    if (!model.points_model[i].allFinite() || !model.normals_model[i].allFinite()) throw inconsistent("a non-finite point");
  }
  const auto n_a = static_cast<std::size_t>(std::max(model.n_angle_bins, 0));
  if (model.n_angle_bins <= 0 || model.params.n_distance_bins <= 0 ||
      model.bucket_start.size() != static_cast<std::size_t>(model.params.n_distance_bins) * n_a * n_a * n_a + 1 ||
      !ValidOffsets(model.bucket_start, model.pairs.size())) {
    throw inconsistent("pair table offsets");
  }
  for (const ModelPair& pair : model.pairs) {
    if (pair.u >= n || pair.v >= n) throw inconsistent("a pair index out of range");
  }
  const std::size_t n_views = model.view_directions_model.size();
  if (n_views == 0 || model.view_start.size() != n_views + 1 || !ValidOffsets(model.view_start, model.view_points.size()) ||
      model.verify_start.size() != n_views + 1 || !ValidOffsets(model.verify_start, model.verify_points.size())) {
    throw inconsistent("view offsets");
  }
  if (model.contour_start.size() != n_views + 1 || !ValidOffsets(model.contour_start, model.contour_points.size())) {
    throw inconsistent("contour offsets");
  }
  for (const Eigen::Vector3f& p : model.contour_points) {
    if (!p.allFinite()) throw inconsistent("a non-finite contour point");
  }
  for (std::uint32_t i : model.view_points) {
    if (i >= n) throw inconsistent("a view point out of range");
  }
  for (std::uint32_t i : model.verify_points) {
    if (i >= n) throw inconsistent("a verification point out of range");
  }
  if (model.params.n_smooth_levels < 1 ||
      model.smooth_normals.size() != static_cast<std::size_t>(model.params.n_smooth_levels) * n) {
    throw inconsistent("the verification normals");
  }
  const Eigen::Vector3i& field = model.surface_distance_size;
  if (!(model.surface_distance_cell_m > 0.0F) || !(model.surface_distance_unit_m > 0.0F) || field.minCoeff() < 1 ||
      field.maxCoeff() > 4096 ||
      model.surface_distance.size() !=
          static_cast<std::size_t>(field.x()) * static_cast<std::size_t>(field.y()) * static_cast<std::size_t>(field.z())) {
    throw inconsistent("the distance field");
  }
  if (!(model.diameter_m > 0.0F) || !(model.pair_width_m > 0.0F) || !(model.pair_tolerance_m > 0.0F) ||
      !std::isfinite(model.diameter_m) || !model.center_model.allFinite()) {
    throw inconsistent("the model's size");
  }
  return model;
}

PrepareCachedResult PrepareCached(const Mesh& mesh, const PrepareParams& params, const std::filesystem::path& cache_path) {
  PrepareCachedResult result;
  const std::uint64_t fingerprint = ModelFingerprint(mesh, params);
  std::error_code error;
  if (std::filesystem::exists(cache_path, error)) {
    try {
      PreparedModel cached = LoadPreparedModel(cache_path);
      if (cached.fingerprint == fingerprint) {
        result.model = std::move(cached);
        result.status = CacheStatus::kLoaded;
        return result;
      }
      result.status = CacheStatus::kRebuiltStale;
      result.note = cache_path.string() + ": made for another mesh or other parameters; rebuilt";
    } catch (const Error& e) {
      const std::string what = e.what();
      // Another format version is stale, not broken.
      result.status = what.find("format version") != std::string::npos ? CacheStatus::kRebuiltStale
                                                                        : CacheStatus::kRebuiltUnreadable;
      result.note = what + "; rebuilt";
    }
  } else {
    result.status = CacheStatus::kBuiltNoCache;
  }
  result.model = Prepare(mesh, params);
  SavePreparedModel(result.model, cache_path);
  return result;
}

}  // namespace touchtrack
