#include "touchtrack/scene/output_space.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

TEST(OutputSpaceTest, ThesisFrameIsOpenCvRotatedAboutXInMillimetres) {
  // A point in front of the camera, right of and below the centre (OpenCV: x right, y down).
  const Eigen::Vector3f p_camera_m(0.1F, 0.2F, 1.5F);
  const Eigen::Vector3f p_thesis_mm = CameraToOutputMm(p_camera_m, OutputFrame::kThesis);
  EXPECT_FLOAT_EQ(p_thesis_mm.x(), 100.0F);    // X right
  EXPECT_FLOAT_EQ(p_thesis_mm.y(), -200.0F);   // Y up: below the centre is negative
  EXPECT_FLOAT_EQ(p_thesis_mm.z(), -1500.0F);  // Z towards the back: objects in front are negative
}

TEST(OutputSpaceTest, OpenCvFrameIsOnlyScaled) {
  const Eigen::Vector3f p_camera_m(-0.25F, 0.125F, 0.75F);
  EXPECT_TRUE(CameraToOutputMm(p_camera_m, OutputFrame::kOpenCv).isApprox(Eigen::Vector3f(-250.0F, 125.0F, 750.0F)));
}

TEST(OutputSpaceTest, OutputToCameraInvertsCameraToOutput) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> coord(-3.0F, 3.0F);
  for (const OutputFrame frame : {OutputFrame::kThesis, OutputFrame::kOpenCv}) {
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3f p_camera_m(coord(rng), coord(rng), coord(rng));
      const Eigen::Vector3f back = OutputMmToCamera(CameraToOutputMm(p_camera_m, frame), frame);
      EXPECT_LT((back - p_camera_m).norm(), 1e-6F);
    }
  }
}

TEST(OutputSpaceTest, PoseInOutputSpaceMapsModelPointsLikeThePointMapping) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coord(-0.2F, 0.2F);
  Vector6f twist;
  twist << 0.05F, -0.1F, 0.8F, 0.3F, -1.2F, 2.0F;
  const Pose camera_T_model = ExpSE3(twist);
  for (const OutputFrame frame : {OutputFrame::kThesis, OutputFrame::kOpenCv}) {
    const OutputPose output = CameraPoseToOutput(camera_T_model, frame);
    EXPECT_NEAR(output.rotation.determinant(), 1.0F, 1e-5F);  // still a rotation
    EXPECT_TRUE((output.rotation * output.rotation.transpose()).isIdentity(1e-5F));
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3f p_model_m(coord(rng), coord(rng), coord(rng));
      const Eigen::Vector3f expected_mm = CameraToOutputMm(camera_T_model * p_model_m, frame);
      const Eigen::Vector3f got_mm = output.rotation * p_model_m * 1000.0F + output.translation_mm;
      EXPECT_LT((got_mm - expected_mm).norm(), 1e-3F);
    }
  }
}

TEST(OutputSpaceTest, ThesisRotationFlipsYAndZRows) {
  Pose camera_T_model = Pose::Identity();
  camera_T_model.translation() = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  const OutputPose output = CameraPoseToOutput(camera_T_model, OutputFrame::kThesis);
  EXPECT_TRUE(output.rotation.isApprox(Eigen::Vector3f(1.0F, -1.0F, -1.0F).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(output.translation_mm.isApprox(Eigen::Vector3f(0.0F, 0.0F, -1000.0F)));
}

TEST(OutputSpaceTest, NamesRoundTrip) {
  for (const OutputFrame frame : {OutputFrame::kThesis, OutputFrame::kOpenCv}) {
    EXPECT_EQ(ParseOutputFrame(OutputFrameName(frame), "--frame"), frame);
  }
  EXPECT_EQ(OutputFrameName(OutputFrame::kThesis), "thesis");
  EXPECT_EQ(OutputFrameName(OutputFrame::kOpenCv), "opencv");
}

TEST(OutputSpaceTest, UnknownNameIsAnErrorNamingTheFlag) {
  try {
    (void)ParseOutputFrame("foo", "--frame");
    FAIL() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()), "--frame: 'foo' is not an output frame; expected thesis or opencv");
  }
  EXPECT_THROW((void)ParseOutputFrame("Thesis", "--frame"), Error);  // names are case-sensitive
}

}  // namespace
}  // namespace touchtrack
