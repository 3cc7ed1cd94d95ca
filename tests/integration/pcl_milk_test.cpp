// The real Kinect frame of PCL's milk-carton scene: the carton's model, moved by its ground-
// truth pose, must land on the points unprojected from the depth image (its SOURCE.md: every
// model point coincides with a scene point; largest distance 8.2e-6 mm in the converter).
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/scene/kd_tree.h"
#include "touchtrack/scene/unproject.h"

namespace touchtrack {
namespace {

TEST(PclMilkTest, ModelAtGroundTruthCoincidesWithUnprojectedScene) {
  const std::filesystem::path root = testing::SharedDataDir() / "real" / "pcl-milk";
  TOUCHTRACK_REQUIRE_PATH(root);

  const std::unique_ptr<SequenceReader> sequence = OpenSequence(root);
  ASSERT_EQ(sequence->size(), 1U);
  const RgbdFrame frame = sequence->ReadFrame(0);
  const std::vector<GroundTruthPose> truth = sequence->ObjectGroundTruth(0);
  ASSERT_EQ(truth.size(), 1U);

  UnprojectParams unproject;
  unproject.min_depth_m = 0.0F;  // keep every measured pixel (the scene spans 0.501–2.063 m)
  unproject.max_depth_m = 10.0F;
  unproject.compute_normals = false;
  const UnprojectResult scene = Unproject(frame, unproject);
  EXPECT_EQ(scene.n_in_range, 241407U);  // the valid pixels SOURCE.md counts

  ModelLoadOptions load;
  load.unit = LengthUnit::kMillimetre;
  const LoadedModel model = LoadModel(root / "models" / "obj_000001.ply", load);
  ASSERT_EQ(model.mesh.n_vertices(), 13704U);

  const KdTree tree(scene.cloud_camera.points);
  std::vector<float> distances_mm;
  std::set<std::uint32_t> matched;
  for (const Eigen::Vector3f& p_model : model.mesh.vertices) {
    const Eigen::Vector3f p_camera = truth[0].camera_T_model * p_model;
    const std::vector<Neighbor> nearest = tree.Nearest(p_camera, 1);
    ASSERT_EQ(nearest.size(), 1U);
    distances_mm.push_back(std::sqrt(nearest[0].distance_sq_m2) * 1000.0F);
    matched.insert(nearest[0].index);
  }
  std::sort(distances_mm.begin(), distances_mm.end());
  // float32 metres at ~0.8 m carry ~0.06 µm; the pose and the 0.1 mm depth quantisation
  // (exact in this data) leave the rest. 0.01 mm is 100× the float noise, 1/100 of a pixel.
  EXPECT_LT(distances_mm.back(), 0.01F) << "largest model-to-scene distance, mm";
  EXPECT_LT(distances_mm[distances_mm.size() / 2], 0.002F) << "median, mm";
  EXPECT_EQ(matched.size(), model.mesh.n_vertices()) << "each model point has its own scene point";
}

}  // namespace
}  // namespace touchtrack
