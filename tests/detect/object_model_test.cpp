#include "touchtrack/detect/object_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "point_triangle_distance.h"

#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/params.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::PointTriangleDistance;

double DistanceToMesh(const Mesh& mesh, const Eigen::Vector3f& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& f : mesh.faces) {
    best = std::min(best, PointTriangleDistance(p.cast<double>(), mesh.vertices[f[0]].cast<double>(),
                                                mesh.vertices[f[1]].cast<double>(), mesh.vertices[f[2]].cast<double>()));
  }
  return best;
}

const PreparedModel& MugModel() {
  static const PreparedModel model = Prepare(MakeMug());
  return model;
}

std::string ErrorOf(const Mesh& mesh, const PrepareParams& params = {}) {
  try {
    (void)Prepare(mesh, params);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PrepareTest, SamplesLieOnTheSurfaceWithUnitOutwardNormals) {
  const Mesh mug = MakeMug();
  const PreparedModel& model = MugModel();
  EXPECT_NEAR(model.diameter_m, Diameter(mug.vertices), 1e-6F);
  EXPECT_NEAR(model.sample_spacing_m, 0.025F * model.diameter_m, 1e-6F);
  ASSERT_EQ(model.points_model.size(), model.normals_model.size());
  // Area sampling at the spacing: about area / spacing² samples, far more than the vertices.
  const double expected = model.surface_area_m2 / (model.sample_spacing_m * model.sample_spacing_m);
  EXPECT_GT(static_cast<double>(model.points_model.size()), 0.7 * expected);
  EXPECT_LT(static_cast<double>(model.points_model.size()), 3.0 * expected);
  for (std::size_t i = 0; i < model.points_model.size(); i += 37) {
    EXPECT_LT(DistanceToMesh(mug, model.points_model[i]), 1e-5) << "sample " << i;
    EXPECT_NEAR(model.normals_model[i].norm(), 1.0F, 1e-4F);
  }
  // Outward: on the outer wall (radius ~4 cm, mid height) the normal points away from the axis.
  int n_outer = 0;
  for (std::size_t i = 0; i < model.points_model.size(); ++i) {
    const Eigen::Vector3f& p = model.points_model[i];
    const float r = std::hypot(p.x(), p.y());
    if (std::abs(r - 0.04F) > 0.0005F || p.z() < 0.02F || p.z() > 0.08F || p.x() > 0.0F) continue;  // not the handle side
    EXPECT_GT(model.normals_model[i].dot(Eigen::Vector3f(p.x(), p.y(), 0.0F).normalized()), 0.9F);
    ++n_outer;
  }
  EXPECT_GT(n_outer, 50);
}

TEST(PrepareTest, DropsTheFacesHiddenInsideTheWall) {
  // The handle is a closed tube whose capped ends sit inside the cup's wall: those faces
  // exist (the oracle: face centroids inside the wall's material, more than 1 mm from its
  // surfaces; nearer is as good as on the surface for a sensor with millimetres of noise) ...
  const Mesh mug = MakeMug();
  const MugParams params;
  const float outer = 0.5F * params.outer_diameter_m;
  const float inner = outer - params.wall_thickness_m;
  const auto inside_wall = [&](const Eigen::Vector3f& p) {
    const float r = std::hypot(p.x(), p.y());
    return r > inner + 0.001F && r < outer * std::cos(static_cast<float>(kPi) / 64.0F) - 0.001F &&
           p.z() > params.bottom_thickness_m + 0.001F && p.z() < params.height_m - 0.001F;
  };
  int n_hidden_faces = 0;
  for (const Eigen::Vector3i& f : mug.faces) {
    n_hidden_faces += static_cast<int>(inside_wall((mug.vertices[f[0]] + mug.vertices[f[1]] + mug.vertices[f[2]]) / 3.0F));
  }
  ASSERT_GT(n_hidden_faces, 0) << "the test needs faces inside the wall";
  // ... but no view sees them, so no sample is kept there; the handle's outside is sampled.
  const PreparedModel& model = MugModel();
  int n_handle = 0;
  for (const Eigen::Vector3f& p : model.points_model) {
    EXPECT_FALSE(inside_wall(p)) << p.transpose();
    n_handle += static_cast<int>(p.x() > outer + 0.01F);
  }
  EXPECT_GT(n_handle, 30);
}

TEST(PrepareTest, EveryTabledPairHasTheWidthAndTheKeyOfItsDescriptor) {
  const PreparedModel& model = MugModel();
  ASSERT_FALSE(model.pairs.empty());
  const int a = model.n_angle_bins;
  const int d_bins = model.params.n_distance_bins;
  ASSERT_EQ(model.bucket_start.size(), static_cast<std::size_t>(d_bins * a * a * a) + 1);
  EXPECT_EQ(model.bucket_start.back(), model.pairs.size());
  const double step = model.params.angle_step_deg * kPi / 180.0;
  std::size_t n_checked = 0;
  for (std::size_t key = 0; key + 1 < model.bucket_start.size(); ++key) {
    for (std::uint32_t k = model.bucket_start[key]; k < model.bucket_start[key + 1]; k += 97) {
      const ModelPair& pair = model.pairs[k];
      const Eigen::Vector3d pu = model.points_model[pair.u].cast<double>();
      const Eigen::Vector3d pv = model.points_model[pair.v].cast<double>();
      const Eigen::Vector3d nu = model.normals_model[pair.u].cast<double>();
      const Eigen::Vector3d nv = model.normals_model[pair.v].cast<double>();
      const double width = (pv - pu).norm();
      EXPECT_GE(width, model.pair_width_m - model.pair_tolerance_m - 1e-6);
      EXPECT_LE(width, model.pair_width_m + model.pair_tolerance_m + 1e-6);
      // Eq. 2.7, computed here in double precision.
      const Eigen::Vector3d dir = (pv - pu) / width;
      const std::array<double, 3> angles = {std::acos(std::clamp(nu.dot(nv), -1.0, 1.0)),
                                            std::acos(std::clamp(nu.dot(dir), -1.0, 1.0)),
                                            std::acos(std::clamp(-nv.dot(dir), -1.0, 1.0))};
      int expected_key = std::clamp(static_cast<int>(std::floor(
                                        (width - (model.pair_width_m - model.pair_tolerance_m)) /
                                        (2.0 * model.pair_tolerance_m) * d_bins)),
                                    0, d_bins - 1);
      for (int i = 0; i < 3; ++i) {
        const int bin = std::clamp(static_cast<int>(std::floor(angles[static_cast<std::size_t>(i)] / step)), 0, a - 1);
        expected_key = expected_key * a + bin;
        const double code = static_cast<double>((pair.descriptor >> (8U * static_cast<unsigned>(i + 1))) & 0xFFU);
        EXPECT_NEAR(code / 255.0 * kPi, angles[static_cast<std::size_t>(i)], 0.5 / 255.0 * kPi + 1e-3);
      }
      // Bins agree except where float and double disagree right at a bin edge.
      if (static_cast<std::size_t>(expected_key) != key) {
        ADD_FAILURE() << "pair " << k << " is under key " << key << ", expected " << expected_key;
      }
      ++n_checked;
    }
  }
  EXPECT_GT(n_checked, 1000U);
}

TEST(PrepareTest, ViewsListVisibleSamplesAndTheVerificationSubsample) {
  const PreparedModel& model = MugModel();
  ASSERT_EQ(model.n_views(), 162U);  // icosphere subdivided twice
  std::size_t n_verify_total = 0;
  for (std::size_t v = 0; v < model.n_views(); ++v) {
    EXPECT_NEAR(model.view_directions_model[v].norm(), 1.0F, 1e-5F);
    for (std::uint32_t k = model.view_start[v]; k < model.view_start[v + 1]; ++k) {
      // A sample a view sees faces it.
      EXPECT_GT(model.normals_model[model.view_points[k]].dot(model.view_directions_model[v]), 0.2F);
    }
    n_verify_total += model.verify_start[v + 1] - model.verify_start[v];
  }
  // About half the ~500-point verification subsample is seen from any one view.
  const double per_view = static_cast<double>(n_verify_total) / static_cast<double>(model.n_views());
  EXPECT_GT(per_view, 100.0);
  EXPECT_LT(per_view, 400.0);
  // The view nearest to a direction is the one with the largest dot product.
  const Eigen::Vector3f up(0.0F, 0.0F, 1.0F);
  EXPECT_GT(model.view_directions_model[model.NearestView(up)].dot(up), 0.98F);
}

TEST(PrepareTest, IsDeterministicInTheSeed) {
  const Mesh duck = MakeDuck();
  const PreparedModel a = Prepare(duck);
  const PreparedModel b = Prepare(duck);
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_EQ(a.points_model, b.points_model);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); i += 101) {
    EXPECT_EQ(a.pairs[i].u, b.pairs[i].u);
    EXPECT_EQ(a.pairs[i].descriptor, b.pairs[i].descriptor);
  }
  PrepareParams other;
  other.seed = 2;
  EXPECT_NE(Prepare(duck, other).points_model, a.points_model);
}

TEST(PrepareTest, APointOnlyScanWithNormalsIsPrepared) {
  Mesh scan = MakeDuck();
  scan.faces.clear();
  const PreparedModel model = Prepare(scan);
  EXPECT_GT(model.points_model.size(), 500U);
  EXPECT_FALSE(model.pairs.empty());
}

TEST(PrepareTest, BadModelsAreClearErrors) {
  EXPECT_EQ(ErrorOf(Mesh{}), "model: no points; expected a mesh or a point scan");

  Mesh few;
  for (int i = 0; i < 10; ++i) {
    few.vertices.emplace_back(0.01F * static_cast<float>(i), 0.02F * static_cast<float>(i % 3), 0.03F * static_cast<float>(i % 2));
    few.normals.emplace_back(0.0F, 0.0F, 1.0F);
  }
  EXPECT_EQ(ErrorOf(few), "model: 10 points; expected at least 30 (min_points) for a point-only model");

  Mesh no_normals = MakeDuck();
  no_normals.faces.clear();
  no_normals.normals.clear();
  EXPECT_EQ(ErrorOf(no_normals),
            "model: a point-only model without normals; expected a normal per point (the model loader estimates them for scans)");

  Mesh flat;  // a 10 cm square of 2 triangles, and points on it
  flat.vertices = {{0.0F, 0.0F, 0.0F}, {0.1F, 0.0F, 0.0F}, {0.1F, 0.1F, 0.0F}, {0.0F, 0.1F, 0.0F}};
  flat.faces = {{0, 1, 2}, {0, 2, 3}};
  const std::string flat_error = ErrorOf(flat);
  EXPECT_EQ(flat_error.rfind("model: all 4 points lie in one plane (0.0 mm thick across 141.4 mm); expected a 3D object", 0), 0U)
      << flat_error;

  Mesh nan = MakeMug();
  nan.vertices[7].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(ErrorOf(nan), "model: vertex 7 has a non-finite coordinate; expected finite numbers");

  Mesh bad_face = MakeMug();
  bad_face.faces[3][1] = static_cast<int>(bad_face.vertices.size());
  EXPECT_EQ(ErrorOf(bad_face).rfind("model: face 3 refers to a vertex outside [0, ", 0), 0U);
}

TEST(PreparedModelCacheTest, SavesAndLoadsEveryField) {
  const std::filesystem::path dir = testing::ScratchDir("detect_cache_roundtrip");
  const PreparedModel& model = MugModel();
  SavePreparedModel(model, dir / "mug.ttdm");
  const PreparedModel loaded = LoadPreparedModel(dir / "mug.ttdm");
  EXPECT_EQ(loaded.fingerprint, model.fingerprint);
  EXPECT_EQ(loaded.diameter_m, model.diameter_m);
  EXPECT_EQ(loaded.points_model, model.points_model);
  EXPECT_EQ(loaded.normals_model, model.normals_model);
  EXPECT_EQ(loaded.bucket_start, model.bucket_start);
  ASSERT_EQ(loaded.pairs.size(), model.pairs.size());
  EXPECT_EQ(loaded.pairs.back().descriptor, model.pairs.back().descriptor);
  EXPECT_EQ(loaded.view_points, model.view_points);
  EXPECT_EQ(loaded.verify_points, model.verify_points);
  EXPECT_EQ(loaded.contour_points, model.contour_points);
  EXPECT_EQ(loaded.smooth_normals, model.smooth_normals);
  EXPECT_EQ(loaded.surface_distance, model.surface_distance);
  EXPECT_EQ(loaded.params.pair_width_ratio, model.params.pair_width_ratio);
}

TEST(PreparedModelCacheTest, PrepareCachedBuildsLoadsAndRebuilds) {
  const std::filesystem::path dir = testing::ScratchDir("detect_cache_states");
  const std::filesystem::path path = dir / "duck.ttdm";
  const Mesh duck = MakeDuck();
  const PrepareCachedResult built = PrepareCached(duck, {}, path);
  EXPECT_EQ(built.status, CacheStatus::kBuiltNoCache);
  ASSERT_TRUE(std::filesystem::exists(path));
  const PrepareCachedResult loaded = PrepareCached(duck, {}, path);
  EXPECT_EQ(loaded.status, CacheStatus::kLoaded);
  EXPECT_EQ(loaded.model.points_model, built.model.points_model);
  PrepareParams other;
  other.pair_width_ratio = 0.4F;
  const PrepareCachedResult stale = PrepareCached(duck, other, path);
  EXPECT_EQ(stale.status, CacheStatus::kRebuiltStale);
  EXPECT_EQ(PrepareCached(duck, other, path).status, CacheStatus::kLoaded);
  // A cut file is unreadable and rebuilt.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  const PrepareCachedResult unreadable = PrepareCached(duck, other, path);
  EXPECT_EQ(unreadable.status, CacheStatus::kRebuiltUnreadable);
  EXPECT_NE(unreadable.note.find("truncated"), std::string::npos) << unreadable.note;
}

TEST(PreparedModelCacheTest, BadFilesAreClearErrors) {
  const std::filesystem::path dir = testing::ScratchDir("detect_cache_errors");
  const auto error_of = [](const std::filesystem::path& path) {
    try {
      (void)LoadPreparedModel(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of(dir / "missing.ttdm"), (dir / "missing.ttdm").string() + ": cannot be opened; expected a touchtrack model cache");
  {
    std::ofstream(dir / "text.ttdm") << "solid mug\n";
  }
  EXPECT_EQ(error_of(dir / "text.ttdm"),
            (dir / "text.ttdm").string() +
                ": is not a touchtrack model cache (bad magic); expected a file written by SavePreparedModel");
  SavePreparedModel(MugModel(), dir / "mug.ttdm");
  {
    std::fstream file(dir / "mug.ttdm", std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(8);
    const std::uint32_t version = kPreparedModelFormatVersion + 1;
    file.write(reinterpret_cast<const char*>(&version), sizeof(version));
  }
  EXPECT_EQ(error_of(dir / "mug.ttdm"), (dir / "mug.ttdm").string() + ": is a model cache of format version " +
                                            std::to_string(kPreparedModelFormatVersion + 1) + "; expected version " +
                                            std::to_string(kPreparedModelFormatVersion));
  SavePreparedModel(MugModel(), dir / "cut.ttdm");
  std::filesystem::resize_file(dir / "cut.ttdm", 1000);
  EXPECT_EQ(error_of(dir / "cut.ttdm").rfind((dir / "cut.ttdm").string() + ": truncated at ", 0), 0U);
}

// Every parameter of the detection stages has a doc line and a default within its range.
TEST(DetectParamsTest, DescribeThemselves) {
  const auto check = [](auto params) {
    for (const ParamInfo& info : DescribeParams(params)) {
      EXPECT_FALSE(info.doc.empty()) << info.stage << "." << info.name;
      EXPECT_NO_THROW(SetParam(params, info.name, info.default_value, "test")) << info.stage << "." << info.name;
    }
  };
  check(PrepareParams{});
  check(DetectParams{});
  check(GroundPlaneParams{});
  check(PlaneFromPixelsParams{});
}

}  // namespace
}  // namespace touchtrack
