#include "touchtrack/core/camera_intrinsics.h"

#include <limits>

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

TEST(CameraIntrinsicsTest, ProjectInvertsUnproject) {
  const CameraIntrinsics camera = CameraIntrinsics::KinectV1();
  for (float u : {0.0F, 100.5F, 319.5F, 639.0F}) {
    for (float v : {0.0F, 239.5F, 479.0F}) {
      const Eigen::Vector3f p_camera = camera.Unproject(u, v, 1.25F);
      EXPECT_FLOAT_EQ(p_camera.z(), 1.25F);
      const Eigen::Vector2f uv = camera.Project(p_camera);
      EXPECT_NEAR(uv.x(), u, 1e-3F);
      EXPECT_NEAR(uv.y(), v, 1e-3F);
    }
  }
  // The principal point is the optical axis.
  EXPECT_EQ(camera.Unproject(319.5F, 239.5F, 2.0F), Eigen::Vector3f(0.0F, 0.0F, 2.0F));
}

TEST(CameraIntrinsicsTest, ContainsIsTheImageRectangle) {
  const CameraIntrinsics camera = CameraIntrinsics::KinectV1();
  EXPECT_TRUE(camera.Contains(0, 0));
  EXPECT_TRUE(camera.Contains(639, 479));
  EXPECT_FALSE(camera.Contains(640, 0));
  EXPECT_FALSE(camera.Contains(0, -1));
}

TEST(CameraIntrinsicsTest, ProblemNamesWhatIsWrong) {
  EXPECT_EQ(CameraIntrinsics::KinectV1().Problem(), std::nullopt);

  CameraIntrinsics nan_focal = CameraIntrinsics::KinectV1();
  nan_focal.fx_px = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(nan_focal.Problem().value(),
            "intrinsics fx=nan fy=525 cx=319.5 cy=239.5 are not all finite; expected finite numbers");

  CameraIntrinsics negative = CameraIntrinsics::KinectV1();
  negative.fy_px = -1.0F;
  EXPECT_EQ(negative.Problem().value(), "focal length fx=525 fy=-1 is not positive; expected fx, fy > 0 pixels");

  CameraIntrinsics empty = CameraIntrinsics::KinectV1();
  empty.width_px = 0;
  EXPECT_EQ(empty.Problem().value(), "image size 0x480 is empty; expected positive width and height");

  CameraIntrinsics far_centre = CameraIntrinsics::KinectV1();
  far_centre.cx_px = 5000.0F;
  EXPECT_EQ(far_centre.Problem().value(),
            "principal point (5000, 239.5) is far outside the 640x480 image; expected it near the image centre");
}

}  // namespace
}  // namespace touchtrack
