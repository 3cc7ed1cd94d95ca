// Rigid transforms. A pose is named by its frames: camera_T_model maps model-frame points
// into the camera frame (p_camera = camera_T_model * p_model), and
// camera_T_model * model_T_zone == camera_T_zone (Sophus' bar_T_foo).
#pragma once

#include <Eigen/Geometry>

namespace touchtrack {

using Pose = Eigen::Isometry3f;
using Vector6f = Eigen::Matrix<float, 6, 1>;

// Tangent vector of SE(3): twist = (v, w), translation part first (Sophus' order);
// w is the rotation vector in radians, v the translational part in metres.
// ExpSE3(LogSE3(T)) == T for every rigid T; LogSE3(ExpSE3(x)) == x for |w| < pi.
[[nodiscard]] Pose ExpSE3(const Vector6f& twist);
[[nodiscard]] Vector6f LogSE3(const Pose& pose);

// SO(3): rotation vector (axis × angle in radians) <-> rotation matrix.
[[nodiscard]] Eigen::Matrix3f ExpSO3(const Eigen::Vector3f& rotation_vector_rad);
[[nodiscard]] Eigen::Vector3f LogSO3(const Eigen::Matrix3f& rotation);

// 3×3 matrix with Hat(a) * b == a.cross(b).
[[nodiscard]] Eigen::Matrix3f Hat(const Eigen::Vector3f& a);

// Angle of the relative rotation between two poses, in [0, pi].
[[nodiscard]] float RotationAngleBetweenRad(const Pose& a, const Pose& b);

// Builds a pose from a row-major 3×3 rotation and a translation in metres; the rotation
// is re-orthonormalised (nearest rotation) so file round-off does not accumulate.
[[nodiscard]] Pose PoseFromRowMajor(const float rotation_row_major[9],
                                    const Eigen::Vector3f& translation_m);

}  // namespace touchtrack
