// Pinhole intrinsics of a depth (or registered colour) camera, OpenCV convention: x right,
// y down, z forward; pixel centres at integer coordinates (so cx = 319.5 is the centre of
// a 640-pixel-wide image).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace touchtrack {

struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  float fx_px = 525.0F;
  float fy_px = 525.0F;
  float cx_px = 319.5F;
  float cy_px = 239.5F;

  // Kinect v1 registered depth/colour: 640×480, fx = fy = 525, cx = 319.5, cy = 239.5.
  [[nodiscard]] static CameraIntrinsics KinectV1() { return {}; }

  // Pixel (u, v) of a camera-frame point; z must be > 0.
  [[nodiscard]] Eigen::Vector2f Project(const Eigen::Vector3f& p_camera) const {
    return {fx_px * p_camera.x() / p_camera.z() + cx_px, fy_px * p_camera.y() / p_camera.z() + cy_px};
  }
  // Camera-frame point at pixel (u, v) and depth z (metres).
  [[nodiscard]] Eigen::Vector3f Unproject(float u_px, float v_px, float z_m) const {
    return {(u_px - cx_px) * z_m / fx_px, (v_px - cy_px) * z_m / fy_px, z_m};
  }
  [[nodiscard]] bool Contains(int u_px, int v_px) const {
    return u_px >= 0 && v_px >= 0 && u_px < width_px && v_px < height_px;
  }

  // Why these intrinsics are unusable (non-finite or non-positive focal lengths, empty
  // size, principal point far outside the image), or nullopt when they are fine.
  [[nodiscard]] std::optional<std::string> Problem() const;

  friend bool operator==(const CameraIntrinsics&, const CameraIntrinsics&) = default;
};

}  // namespace touchtrack
