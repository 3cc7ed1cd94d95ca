// The pointing hand: capsules for the index finger's phalanges, the palm's metacarpals,
// the curled fingers and the thumb; each tessellated as a closed capsule surface.
#include "touchtrack/sim/hand_model.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/shape_checks.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kReferenceFingerLength_m = 0.080F;  // the curled fingers and thumb are scaled from this

std::string Text(double value) { return sim_detail::NumberText(value); }
void Check(bool ok, const std::string& what) { sim_detail::Require(ok, HandParams::kStage, what); }
void CheckPositive(float value, const char* name) { sim_detail::RequirePositiveLength(value, HandParams::kStage, name); }

void CheckParams(const HandParams& params) {
  CheckPositive(params.finger_radius_m, "finger_radius_m");
  CheckPositive(params.finger_length_m, "finger_length_m");
  CheckPositive(params.palm_width_m, "palm_width_m");
  CheckPositive(params.palm_length_m, "palm_length_m");
  CheckPositive(params.palm_thickness_m, "palm_thickness_m");
  CheckPositive(params.other_finger_radius_m, "other_finger_radius_m");
  CheckPositive(params.thumb_radius_m, "thumb_radius_m");
  Check(params.finger_length_m > 2.0F * params.finger_radius_m,
        "finger_length_m " + Text(params.finger_length_m) + " is not more than the finger's diameter " +
            Text(2.0F * params.finger_radius_m) + "; expected a longer finger");
  Check(params.palm_width_m > params.palm_thickness_m,
        "palm_width_m " + Text(params.palm_width_m) + " is not more than palm_thickness_m " +
            Text(params.palm_thickness_m) + "; expected a flat palm");
  Check(params.palm_length_m > params.palm_thickness_m,
        "palm_length_m " + Text(params.palm_length_m) + " is not more than palm_thickness_m " +
            Text(params.palm_thickness_m) + "; expected a flat palm");
  Check(params.n_segments >= 6, "n_segments " + Text(params.n_segments) + " is less than 6");
  Check(params.n_cap_rings >= 2, "n_cap_rings " + Text(params.n_cap_rings) + " is less than 2");
}

Eigen::Vector3f Vec(float x, float y, float z) {
  Eigen::Vector3f v;
  v.x() = x;
  v.y() = y;
  v.z() = z;
  return v;
}

// A unit vector perpendicular to the unit vector w.
Eigen::Vector3f Perpendicular(const Eigen::Vector3f& w) {
  const Eigen::Vector3f other = std::abs(w.x()) < 0.9F ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  return w.cross(other).normalized();
}

// A closed capsule surface: a sphere topology from the pole beyond a to the pole beyond b,
// n_cap_rings rings on each hemisphere (the last of each at the capsule's equator).
void AddCapsule(Mesh& mesh, const Capsule& capsule, int n_segments, int n_cap_rings, Rgb8 color) {
  const Eigen::Vector3f w = (capsule.b_m - capsule.a_m).normalized();
  const Eigen::Vector3f up = -w;                    // the pole at a
  const Eigen::Vector3f x_axis = Perpendicular(w);
  const Eigen::Vector3f y_axis = up.cross(x_axis);  // (x_axis, y_axis, up) right-handed
  const int first = static_cast<int>(mesh.vertices.size());
  const auto add = [&](const Eigen::Vector3f& centre, const Eigen::Vector3f& n) {
    mesh.vertices.push_back(centre + capsule.radius_m * n);
    mesh.normals.push_back(n);
    mesh.colors.push_back(color);
  };
  // Ring angles from the a-pole: theta in (0, pi/2] around a, then [pi/2, pi) around b.
  std::vector<float> thetas;
  std::vector<const Eigen::Vector3f*> centres;
  for (int i = 1; i <= n_cap_rings; ++i) {
    thetas.push_back(0.5F * kPi * static_cast<float>(i) / static_cast<float>(n_cap_rings));
    centres.push_back(&capsule.a_m);
  }
  for (int i = n_cap_rings; i >= 1; --i) {
    thetas.push_back(kPi - 0.5F * kPi * static_cast<float>(i) / static_cast<float>(n_cap_rings));
    centres.push_back(&capsule.b_m);
  }
  add(capsule.a_m, up);
  for (std::size_t ring = 0; ring < thetas.size(); ++ring) {
    const float theta = thetas[ring];
    for (int j = 0; j < n_segments; ++j) {
      const float phi = 2.0F * kPi * static_cast<float>(j) / static_cast<float>(n_segments);
      const Eigen::Vector3f n =
          (std::cos(theta) * up + std::sin(theta) * (std::cos(phi) * x_axis + std::sin(phi) * y_axis)).normalized();
      add(*centres[ring], n);
    }
  }
  add(capsule.b_m, w);
  const int n_rings = static_cast<int>(thetas.size());
  const int top = first;
  const int bottom = static_cast<int>(mesh.vertices.size()) - 1;
  const auto at = [first, n_segments](int ring, int j) { return first + 1 + ring * n_segments + (j % n_segments); };
  // Counter-clockwise seen from outside: (away from the pole, then around) is outward.
  for (int j = 0; j < n_segments; ++j) mesh.faces.emplace_back(top, at(0, j), at(0, j + 1));
  for (int ring = 0; ring + 1 < n_rings; ++ring) {
    for (int j = 0; j < n_segments; ++j) {
      mesh.faces.emplace_back(at(ring, j), at(ring + 1, j), at(ring + 1, j + 1));
      mesh.faces.emplace_back(at(ring, j), at(ring + 1, j + 1), at(ring, j + 1));
    }
  }
  for (int j = 0; j < n_segments; ++j) mesh.faces.emplace_back(at(n_rings - 1, j), bottom, at(n_rings - 1, j + 1));
}

}  // namespace

float SignedDistanceToCapsule(const Eigen::Vector3f& p, const Capsule& capsule) {
  const Eigen::Vector3f ab = capsule.b_m - capsule.a_m;
  const float length_sq = ab.squaredNorm();
  const float t = length_sq > 0.0F ? std::clamp((p - capsule.a_m).dot(ab) / length_sq, 0.0F, 1.0F) : 0.0F;
  return (p - (capsule.a_m + t * ab)).norm() - capsule.radius_m;
}

std::vector<Capsule> HandCapsules(const HandParams& params) {
  CheckParams(params);
  const float r = params.finger_radius_m;
  const float knuckle_z = params.finger_length_m - r;  // the knuckle joint's centre
  const float scale = params.finger_length_m / kReferenceFingerLength_m;
  std::vector<Capsule> capsules;

  // The index finger, straight along +z: distal, middle and proximal phalanges, slightly
  // thicker towards the knuckle.
  const float joint1_z = 0.27F * knuckle_z;
  const float joint2_z = 0.55F * knuckle_z;
  capsules.push_back({Eigen::Vector3f::Zero(), Vec(0.0F, 0.0F, joint1_z), r});
  capsules.push_back({Vec(0.0F, 0.0F, joint1_z), Vec(0.0F, 0.0F, joint2_z), 1.05F * r});
  capsules.push_back({Vec(0.0F, 0.0F, joint2_z), Vec(0.0F, 0.0F, knuckle_z), 1.1F * r});

  // The palm: four metacarpals side by side (index at y = 0, little finger at +y) from the
  // knuckles to the wrist, and one capsule across each end to fill the grooves.
  const float palm_r = 0.5F * params.palm_thickness_m;
  const float spacing = (params.palm_width_m - 2.0F * palm_r) / 3.0F;
  const float wrist_z = knuckle_z + params.palm_length_m - 2.0F * palm_r;
  for (int k = 0; k < 4; ++k) {
    const float y = spacing * static_cast<float>(k);
    capsules.push_back({Vec(0.0F, y, knuckle_z), Vec(0.0F, y, wrist_z), palm_r});
  }
  capsules.push_back({Vec(0.0F, 0.0F, knuckle_z), Vec(0.0F, 3.0F * spacing, knuckle_z), palm_r});
  capsules.push_back({Vec(0.0F, 0.0F, wrist_z), Vec(0.0F, 3.0F * spacing, wrist_z), palm_r});

  // Middle, ring and little fingers curled into a fist on the palm side (-x): the proximal
  // phalanx down from the knuckle, the middle one back towards the wrist, the distal one
  // back up towards the palm.
  const float curled_r = params.other_finger_radius_m;
  const float length_factors[3] = {1.0F, 0.93F, 0.78F};
  for (int k = 1; k <= 3; ++k) {
    const float f = scale * length_factors[k - 1];
    const float y = spacing * static_cast<float>(k);
    const Eigen::Vector3f knuckle = Vec(0.0F, y, knuckle_z);
    const Eigen::Vector3f p1 = knuckle + Vec(-0.040F * f, 0.0F, 0.0F);
    const Eigen::Vector3f p2 = p1 + Vec(0.0F, 0.0F, 0.025F * f);
    const Eigen::Vector3f p3 = p2 + Vec(0.014F * f, 0.0F, 0.014F * f);
    capsules.push_back({knuckle, p1, curled_r});
    capsules.push_back({p1, p2, curled_r});
    capsules.push_back({p2, p3, curled_r});
  }

  // The thumb on the index side (-y), from the palm near the wrist, its tip tucked over the
  // curled middle finger.
  const float thumb_r = params.thumb_radius_m;
  const Eigen::Vector3f t0 = Vec(-0.3F * palm_r, -0.2F * spacing, knuckle_z + 0.75F * params.palm_length_m);
  const Eigen::Vector3f t1 = Vec(-palm_r - thumb_r, -0.1F * spacing, knuckle_z + 0.4F * params.palm_length_m);
  const Eigen::Vector3f t2 = Vec(-palm_r - thumb_r - 0.010F * scale, 0.8F * spacing, knuckle_z + 0.25F * params.palm_length_m);
  capsules.push_back({t0, t1, thumb_r});
  capsules.push_back({t1, t2, thumb_r});
  return capsules;
}

Mesh MakeHandMesh(const HandParams& params) {
  const std::vector<Capsule> capsules = HandCapsules(params);
  const Rgb8 skin{static_cast<std::uint8_t>(std::clamp(params.color_r, 0, 255)),
                  static_cast<std::uint8_t>(std::clamp(params.color_g, 0, 255)),
                  static_cast<std::uint8_t>(std::clamp(params.color_b, 0, 255))};
  Mesh mesh;
  for (const Capsule& capsule : capsules) AddCapsule(mesh, capsule, params.n_segments, params.n_cap_rings, skin);
  return mesh;
}

Pose HandPoseForFingertip(const Eigen::Vector3f& fingertip_target, const Eigen::Vector3f& approach_direction,
                          float gap_m, const HandParams& params, const Eigen::Vector3f& back_of_hand_hint) {
  CheckParams(params);
  const float norm = approach_direction.norm();
  Check(std::isfinite(norm) && norm > 1e-6F, "approach direction (" + Text(approach_direction.x()) + ", " +
                                                 Text(approach_direction.y()) + ", " + Text(approach_direction.z()) +
                                                 ") has no direction; expected a non-zero vector");
  Check(fingertip_target.allFinite(), "the fingertip target is not finite");
  Check(std::isfinite(gap_m), "gap_m " + Text(gap_m) + " is not finite");
  const Eigen::Vector3f d = approach_direction / norm;
  // The finger points along -z_hand, so z_hand = -d; x_hand (back of the hand) towards the hint.
  const Eigen::Vector3f z_axis = -d;
  Eigen::Vector3f x_axis = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& hint : {back_of_hand_hint, Eigen::Vector3f(Eigen::Vector3f::UnitX()),
                                      Eigen::Vector3f(Eigen::Vector3f::UnitY())}) {
    if (!hint.allFinite()) continue;
    const Eigen::Vector3f projected = hint - hint.dot(z_axis) * z_axis;
    if (projected.norm() > 1e-3F * std::max(hint.norm(), std::numeric_limits<float>::min())) {
      x_axis = projected.normalized();
      break;
    }
  }
  const Eigen::Vector3f y_axis = z_axis.cross(x_axis);
  Pose frame_T_hand = Pose::Identity();
  frame_T_hand.linear().col(0) = x_axis;
  frame_T_hand.linear().col(1) = y_axis;
  frame_T_hand.linear().col(2) = z_axis;
  frame_T_hand.translation() = fingertip_target - (params.finger_radius_m + gap_m) * d;
  return frame_T_hand;
}

Eigen::Vector3f FingertipCentre(const Pose& frame_T_hand, const HandParams& /*params*/) {
  return frame_T_hand.translation();  // the hand frame's origin is the fingertip's centre
}

float SignedDistanceToHand(const Eigen::Vector3f& p_frame, const Pose& frame_T_hand, const HandParams& params) {
  const Eigen::Vector3f p_hand = frame_T_hand.inverse(Eigen::Isometry) * p_frame;
  float best = std::numeric_limits<float>::infinity();
  for (const Capsule& capsule : HandCapsules(params)) best = std::min(best, SignedDistanceToCapsule(p_hand, capsule));
  return best;
}

}  // namespace touchtrack
