// The crop rasteriser against sim's full renderer (the oracle): the same depth on the same
// pixels, and the crop covering the model.
#include "touchtrack/touch/crop_render.h"

#include <cmath>

#include <gtest/gtest.h>

#include "touchtrack/detect/object_model.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {
namespace {

Pose MugPose(float turn_rad, float distance_m) {
  Pose camera_T_model = Pose::Identity();
  // Model +z (the mug's axis) up in the image (camera −y); the mug in front of the camera.
  Eigen::Matrix3f up;
  up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  camera_T_model.linear() = up * Eigen::AngleAxisf(turn_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  camera_T_model.translation() = Eigen::Vector3f(0.0313F, 0.0217F, distance_m);  // silhouette edges off pixel centres (fill rules differ there only)
  return camera_T_model;
}

TEST(CropRenderTest, MatchesTheSimulatorsRenderDepthInsideTheCrop) {
  const Mesh mug = MakeMug();
  const AxisAlignedBox box = BoundingBox(mug.vertices);
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  for (const float distance : {0.6F, 1.0F, 1.5F}) {
    for (const float turn : {0.0F, 1.0F, 2.5F}) {
      const Pose camera_T_model = MugPose(turn, distance);
      RenderedView view;
      RenderDepth(intrinsics, {SceneObject{&mug, camera_T_model}}, {}, RenderParams{}, view);
      const CropRect rect = ProjectBoxToCrop(box.min, box.max, 0.01F, camera_T_model, intrinsics);
      ASSERT_FALSE(rect.empty());
      CropDepth crop;
      std::vector<Eigen::Vector3f> scratch;
      RenderCropDepth(mug, camera_T_model, intrinsics, rect, 0.05F, crop, scratch);
      int n_model = 0;
      int n_agree = 0;
      int n_coverage_differs = 0;
      int n_extra = 0;
      for (int y = 0; y < intrinsics.height_px; ++y) {
        for (int x = 0; x < intrinsics.width_px; ++x) {
          const float expected = view.depth_m[view.Index(x, y)];
          if (!rect.Contains(x, y)) {
            EXPECT_EQ(expected, 0.0F) << "the model outside its crop at " << x << "," << y;
            continue;
          }
          const float got = crop.At(x, y);
          if ((expected > 0.0F) != (got > 0.0F)) {
            ++n_coverage_differs;
            if (got > 0.0F) ++n_extra;
            continue;
          }
          if (expected <= 0.0F) continue;
          ++n_model;
          if (std::abs(got - expected) < 1e-4F) ++n_agree;
        }
      }
      EXPECT_GT(n_model, 500);
      // Edge pixels may fall either way (fill rule); depths agree to 0.1 mm elsewhere.
      EXPECT_GE(n_agree, n_model * 99 / 100) << distance << " m, turn " << turn;
      EXPECT_LE(n_coverage_differs, n_model / 100 + 2) << distance << " m, turn " << turn << ", extra " << n_extra;
    }
  }
}

TEST(CropRenderTest, SplattedSamplesCoverTheRenderedSilhouette) {
  const Mesh mug = MakeMug();
  const PreparedModel model = Prepare(mug);
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const Pose camera_T_model = MugPose(0.5F, 1.0F);
  const CropRect rect = ProjectBoxToCrop(model.box_min_model, model.box_max_model, 0.01F, camera_T_model, intrinsics);
  CropDepth rendered;
  CropDepth splatted;
  std::vector<Eigen::Vector3f> scratch;
  RenderCropDepth(mug, camera_T_model, intrinsics, rect, 0.05F, rendered, scratch);
  SplatCropDepth(model.points_model, camera_T_model, intrinsics, rect, 1.5F * model.sample_spacing_m, 0.05F, splatted);
  int n_model = 0;
  int n_close = 0;
  for (std::size_t i = 0; i < rendered.depth_m.size(); ++i) {
    if (rendered.depth_m[i] <= 0.0F) continue;
    ++n_model;
    if (splatted.depth_m[i] > 0.0F && std::abs(splatted.depth_m[i] - rendered.depth_m[i]) < 0.004F) ++n_close;
  }
  EXPECT_GE(n_close, n_model * 9 / 10);
}

TEST(CropRenderTest, BoxBehindTheCameraGivesAnEmptyCrop) {
  const Mesh mug = MakeMug();
  const AxisAlignedBox box = BoundingBox(mug.vertices);
  Pose behind = MugPose(0.0F, -1.0F);
  EXPECT_TRUE(ProjectBoxToCrop(box.min, box.max, 0.01F, behind, CameraIntrinsics::KinectV1()).empty());
}

}  // namespace
}  // namespace touchtrack
