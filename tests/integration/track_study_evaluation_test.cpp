// The chapter 4 evaluation path on the simulated track study, with the true poses standing
// in for a tracker: the calibration pairs align the thesis' space to the motion capture's
// (Horn), and the aligned truth then differs from the mocap recording only by the
// calibration's and the mocap's own errors.
#include <gtest/gtest.h>

#include "touchtrack/eval/absolute_orientation.h"
#include "touchtrack/eval/tracking_error.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/track_study.h"

namespace touchtrack {
namespace {

TEST(TrackStudyEvaluationTest, CalibrationAlignsTheCameraToTheMocapWithinItsNoise) {
  TrackStudyParams params;
  params.n_orientations = 1;
  params.n_directions = 1;
  params.laps = 1.0F;
  const TrackStudyScenario scenario({{1, "mug", MakeMug()}}, params);
  const AbsoluteOrientation alignment = AlignPointPairs(scenario.CalibrationPairs());

  // The true mocap_T_thesis (mm): the camera pose, seen from the thesis' space.
  Eigen::Isometry3d thesis_T_camera = Eigen::Isometry3d::Identity();
  thesis_T_camera.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  Eigen::Isometry3d mocap_T_camera_mm = scenario.mocap_T_camera().cast<double>();
  mocap_T_camera_mm.translation() *= 1000.0;
  const Eigen::Isometry3d true_mocap_T_thesis = mocap_T_camera_mm * thesis_T_camera.inverse();
  EXPECT_LT(RotationErrorDeg(alignment.b_T_a.linear(), true_mocap_T_thesis.linear()), 0.5);
  EXPECT_LT((alignment.b_T_a.translation() - true_mocap_T_thesis.translation()).norm(), 10.0);
  // The residuals are the points' noise: √3 × the camera's 3 mm, roughly.
  EXPECT_NEAR(alignment.rms_residual, 5.2, 2.0);

  // The truth in the thesis' space, aligned, against what the motion capture recorded.
  const std::vector<TumPose> recording = scenario.MocapRecording(0);
  std::vector<Eigen::Isometry3d> estimate, truth;
  ScenarioFrame frame;
  for (int i = 0; i < scenario.scenes()[0].n_frames; i += 10) {
    scenario.Frame(0, i, frame);
    Eigen::Isometry3d thesis_T_model = thesis_T_camera * frame.truth[0].camera_T_model.cast<double>();
    thesis_T_model.translation() = 1000.0 * (thesis_T_camera * frame.truth[0].camera_T_model.translation().cast<double>());
    estimate.push_back(alignment.b_T_a * thesis_T_model);
    Eigen::Isometry3d mocap_T_model = recording[static_cast<std::size_t>(i)].ToPose().cast<double>();
    mocap_T_model.translation() *= 1000.0;
    truth.push_back(mocap_T_model);
  }
  const TrackingErrorSummary summary = SummariseTracking(estimate, truth);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(summary.position[static_cast<std::size_t>(axis)].mean_abs, 6.0) << "axis " << axis;  // mm
  }
  EXPECT_LT(summary.angle_deg.mean_abs, 0.6);
}

}  // namespace
}  // namespace touchtrack
