// Tracking on real RealSense D4xx frames: DLR M3T's unit-test pair (frames 200 and 201,
// ../shared/data/real/m3t-realsense). Started from the bottle's reference pose, the tracker
// must stay with it through both frames and fit the depth at least as well as the
// reference does (its SOURCE.md: median |Δz| 4.14 / 3.68 mm, measured nearer than the model
// by 3.37 / 2.65 mm). The reference is M3T's test-fixture pose, not a tracked one; it sits
// about 6 mm off along the bottle's axis from where the depth puts it, so the distance to it
// is held to 10 mm here (the 5 mm is not met; see the note).
//
// The triangle of the same frames is left out: 12 mm thin, flat on the table and with depth
// on 77 of its 614 pixels, its pose along the table is not observable from depth alone
// (M3T tracks it with its colour-region modality); our depth tracker loses it.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/sim/renderer.h"
#include "touchtrack/track/tracker.h"

namespace touchtrack {
namespace {

struct DepthResidual {
  std::size_t n_pixels = 0;
  float median_abs_m = 0.0F;
};

// Measured minus rendered depth where the model is drawn and the sensor has depth (not far
// in front of the model: an occluder), as SOURCE.md measures it.
DepthResidual Residual(const RgbdFrame& frame, const Mesh& mesh, const Pose& camera_T_model) {
  RenderedView view = RenderedView::Empty(frame.intrinsics.width_px, frame.intrinsics.height_px);
  RenderDepth(frame.intrinsics, {SceneObject{&mesh, camera_T_model}}, {}, RenderParams{}, view);
  std::vector<float> abs_m;
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      const float rendered_m = view.depth_m[view.Index(x, y)];
      const float measured_m = static_cast<float>(frame.depth.at(x, y)) * frame.depth_unit_m;
      if (rendered_m <= 0.0F || measured_m <= 0.0F || measured_m > 10.0F) continue;  // > 10 m: the sensor's outliers
      if (measured_m - rendered_m < -0.03F) continue;
      abs_m.push_back(std::abs(measured_m - rendered_m));
    }
  }
  if (abs_m.empty()) return {};
  std::nth_element(abs_m.begin(), abs_m.begin() + static_cast<std::ptrdiff_t>(abs_m.size() / 2), abs_m.end());
  return {abs_m.size(), abs_m[abs_m.size() / 2]};
}

TEST(M3tRealsenseTest, TracksTheBottleFromItsReferenceAndFitsTheDepthBetterThanIt) {
  const std::filesystem::path root = testing::SharedDataDir() / "real" / "m3t-realsense";
  TOUCHTRACK_REQUIRE_PATH(root);
  const std::unique_ptr<SequenceReader> sequence = OpenSequence(root);
  ASSERT_EQ(sequence->size(), 2U);
  ModelLoadOptions load;
  load.solid_color = Rgb8{128, 128, 128};
  const Mesh bottle = LoadModel(root / "models" / "obj_000002.ply", load).mesh;
  const PreparedModel model = Prepare(bottle);

  ObjectTracker tracker(model, TrackerParams{}, IcpParams{}, DetectParams{});
  for (std::size_t position = 0; position < sequence->size(); ++position) {
    const RgbdFrame frame = sequence->ReadFrame(position);
    const std::vector<GroundTruthPose> truth = sequence->ObjectGroundTruth(position);
    const auto reference = std::find_if(truth.begin(), truth.end(), [](const GroundTruthPose& t) { return t.obj_id == 2; });
    ASSERT_NE(reference, truth.end());
    if (position == 0) tracker.Start(reference->camera_T_model, frame.timestamp_s);

    const TrackResult result = tracker.Update(frame, std::nullopt);
    ASSERT_TRUE(result.valid) << "frame " << frame.frame_index;
    EXPECT_EQ(result.state, TrackState::kTracking);
    const float distance_mm =
        1000.0F * (result.camera_T_model.translation() - reference->camera_T_model.translation()).norm();
    const double angle_deg = RotationAngleBetweenRad(result.camera_T_model, reference->camera_T_model) * 180.0 / std::numbers::pi;
    EXPECT_LT(distance_mm, 10.0F) << "frame " << frame.frame_index;
    EXPECT_LT(angle_deg, 5.0) << "frame " << frame.frame_index;

    const DepthResidual ours = Residual(frame, bottle, result.camera_T_model);
    const DepthResidual theirs = Residual(frame, bottle, reference->camera_T_model);
    EXPECT_GT(ours.n_pixels, 8000U);  // the bottle covers about 9,000 pixels with depth
    EXPECT_LT(ours.median_abs_m, theirs.median_abs_m) << "frame " << frame.frame_index;
    std::printf("frame %lld: %.1f mm and %.2f° from the reference; median |dz| %.2f mm (reference %.2f mm)\n",
                static_cast<long long>(frame.frame_index), static_cast<double>(distance_mm), angle_deg,
                1000.0 * static_cast<double>(ours.median_abs_m), 1000.0 * static_cast<double>(theirs.median_abs_m));
  }
}

}  // namespace
}  // namespace touchtrack
