#include "touchtrack/sim/hand_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr double kPi = std::numbers::pi;

struct Approach {
  Eigen::Vector3f target;
  Eigen::Vector3f direction;  // not necessarily unit
};

// Targets and directions in an arbitrary frame (a camera's, about half a metre away).
std::vector<Approach> Approaches() {
  return {
      {Eigen::Vector3f(0.0F, 0.0F, 0.6F), Eigen::Vector3f(1.0F, 0.0F, 0.0F)},
      {Eigen::Vector3f(0.1F, -0.05F, 0.7F), Eigen::Vector3f(0.0F, 0.0F, -1.0F)},  // towards the camera
      {Eigen::Vector3f(-0.2F, 0.1F, 0.5F), Eigen::Vector3f(0.0F, 0.0F, 2.0F)},    // along the hint (fallback roll)
      {Eigen::Vector3f(0.03F, 0.2F, 0.9F), Eigen::Vector3f(-0.3F, 0.8F, 0.5F)},
      {Eigen::Vector3f(0.0F, 0.0F, 0.0F), Eigen::Vector3f(0.2F, -0.4F, -0.9F)},
  };
}

std::vector<Capsule> CapsulesInFrame(const Pose& frame_T_hand, const HandParams& params) {
  std::vector<Capsule> capsules = HandCapsules(params);
  for (Capsule& capsule : capsules) {
    capsule.a_m = frame_T_hand * capsule.a_m;
    capsule.b_m = frame_T_hand * capsule.b_m;
  }
  return capsules;
}

TEST(HandModelTest, TouchPutsTheFingertipSurfaceExactlyOnTheTarget) {
  const HandParams params;
  for (const Approach& approach : Approaches()) {
    const Pose frame_T_hand = HandPoseForFingertip(approach.target, approach.direction, 0.0F, params);
    EXPECT_NEAR(SignedDistanceToHand(approach.target, frame_T_hand, params), 0.0F, 1e-6F)
        << "target " << approach.target.transpose();
    const Eigen::Vector3f d = approach.direction.normalized();
    EXPECT_LT((FingertipCentre(frame_T_hand, params) - (approach.target - params.finger_radius_m * d)).norm(), 1e-6F);
    // Just in front of the target is outside the hand, just behind it inside.
    EXPECT_GT(SignedDistanceToHand(approach.target + 0.001F * d, frame_T_hand, params), 0.0F);
    EXPECT_LT(SignedDistanceToHand(approach.target - 0.001F * d, frame_T_hand, params), 0.0F);
  }
}

TEST(HandModelTest, HoveringKeepsTheFingertipSurfaceAtTheGap) {
  const HandParams params;
  for (const float gap_m : {0.002F, 0.01F, 0.05F}) {
    for (const Approach& approach : Approaches()) {
      const Pose frame_T_hand = HandPoseForFingertip(approach.target, approach.direction, gap_m, params);
      EXPECT_NEAR(SignedDistanceToHand(approach.target, frame_T_hand, params), gap_m, 1e-6F);
      // The nearest point of the fingertip is straight back along the approach.
      const Eigen::Vector3f d = approach.direction.normalized();
      EXPECT_NEAR(SignedDistanceToHand(approach.target - gap_m * d, frame_T_hand, params), 0.0F, 1e-6F);
    }
  }
  // Pressing (negative gap) puts the target inside the fingertip.
  const Approach approach = Approaches().front();
  EXPECT_NEAR(SignedDistanceToHand(approach.target, HandPoseForFingertip(approach.target, approach.direction, -0.003F, params),
                                   params),
              -0.003F, 1e-6F);
}

TEST(HandModelTest, TheFingerPointsAlongTheApproachAndTheBackOfTheHandTowardsTheHint) {
  const HandParams params;
  for (const Approach& approach : Approaches()) {
    const Pose frame_T_hand = HandPoseForFingertip(approach.target, approach.direction, 0.01F, params);
    const Eigen::Matrix3f rotation = frame_T_hand.linear();
    EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3f::Identity()).norm(), 1e-5F);
    EXPECT_NEAR(rotation.determinant(), 1.0F, 1e-5F);
    const Eigen::Vector3f d = approach.direction.normalized();
    EXPECT_LT((rotation * -Eigen::Vector3f::UnitZ() - d).norm(), 1e-6F);
    // The knuckle is finger_length_m - radius straight back from the fingertip's centre.
    const Eigen::Vector3f knuckle = HandCapsules(params)[2].b_m;
    EXPECT_LT((frame_T_hand * knuckle - (FingertipCentre(frame_T_hand, params) -
                                         (params.finger_length_m - params.finger_radius_m) * d)).norm(),
              1e-6F);
    // Back of the hand towards the default hint (+z), unless the finger is along it.
    const Eigen::Vector3f back = rotation.col(0);
    EXPECT_NEAR(back.dot(d), 0.0F, 1e-6F);
    if (std::abs(d.z()) < 0.99F) {
      EXPECT_GT(back.z(), 0.0F);
    }
  }
  // Another hint rolls the hand about the finger, keeping the fingertip where it was.
  const Eigen::Vector3f target(0.0F, 0.0F, 0.6F);
  const Eigen::Vector3f d = Eigen::Vector3f::UnitX();
  const Pose hint_y = HandPoseForFingertip(target, d, 0.0F, params, Eigen::Vector3f::UnitY());
  EXPECT_GT(hint_y.linear().col(0).y(), 0.999F);
  EXPECT_LT((FingertipCentre(hint_y, params) - FingertipCentre(HandPoseForFingertip(target, d, 0.0F, params), params)).norm(),
            1e-7F);
}

TEST(HandModelTest, TheRestOfTheHandIsBehindTheFingertip) {
  const HandParams params;
  for (const Approach& approach : Approaches()) {
    const Pose frame_T_hand = HandPoseForFingertip(approach.target, approach.direction, 0.0F, params);
    const std::vector<Capsule> capsules = CapsulesInFrame(frame_T_hand, params);
    const Eigen::Vector3f d = approach.direction.normalized();
    const float tip_along = d.dot(FingertipCentre(frame_T_hand, params));
    ASSERT_NEAR(SignedDistanceToCapsule(approach.target, capsules.front()), 0.0F, 1e-6F);
    for (std::size_t i = 1; i < capsules.size(); ++i) {
      // Every other part is at least a centimetre farther from the target than the tip...
      EXPECT_GT(SignedDistanceToCapsule(approach.target, capsules[i]), 0.01F) << "capsule " << i;
      // ...and wholly behind the fingertip's centre along the approach.
      EXPECT_LT(d.dot(capsules[i].a_m), tip_along) << "capsule " << i;
      EXPECT_LT(d.dot(capsules[i].b_m), tip_along) << "capsule " << i;
    }
  }
}

TEST(HandModelTest, MeshVerticesLieOnTheCapsulesWithRadialNormals) {
  const HandParams params;
  const Mesh hand = MakeHandMesh(params);
  const std::vector<Capsule> capsules = HandCapsules(params);
  ASSERT_EQ(hand.normals.size(), hand.vertices.size());
  ASSERT_EQ(hand.colors.size(), hand.vertices.size());
  for (std::size_t i = 0; i < hand.vertices.size(); ++i) {
    const Eigen::Vector3f& p = hand.vertices[i];
    float nearest = 1e9F;
    for (const Capsule& capsule : capsules) nearest = std::min(nearest, std::abs(SignedDistanceToCapsule(p, capsule)));
    ASSERT_LE(nearest, 1e-6F) << "vertex " << i << " at " << p.transpose();
    ASSERT_NEAR(hand.normals[i].norm(), 1.0F, 1e-5F);
    // Just outside along the normal is outside that capsule (and just inside, inside it).
    bool on_one = false;
    for (const Capsule& capsule : capsules) {
      if (std::abs(SignedDistanceToCapsule(p, capsule)) <= 1e-6F) {
        on_one = on_one || (SignedDistanceToCapsule(p + 1e-4F * hand.normals[i], capsule) > 0.9e-4F &&
                            SignedDistanceToCapsule(p - 1e-4F * hand.normals[i], capsule) < -0.9e-4F);
      }
    }
    EXPECT_TRUE(on_one) << "vertex " << i << " normal " << hand.normals[i].transpose();
    ASSERT_EQ(hand.colors[i], (Rgb8{225, 170, 140}));
  }
  // The hand is roughly hand-sized: finger plus palm along z, the palm's width across.
  const AxisAlignedBox box = BoundingBox(hand.vertices);
  EXPECT_NEAR(box.min.z(), -params.finger_radius_m, 1e-6F);  // the fingertip
  EXPECT_NEAR(box.max.z(), params.finger_length_m - params.finger_radius_m + params.palm_length_m - 0.5F * params.palm_thickness_m,
              1e-3F);
  EXPECT_NEAR(box.Size().y(), params.palm_width_m, 0.012F);
}

TEST(HandModelTest, EveryCapsuleIsAClosedOutwardPartOfTheRightVolume) {
  const HandParams params;
  const Mesh hand = MakeHandMesh(params);
  const std::vector<Capsule> capsules = HandCapsules(params);
  const std::size_t n_per_part = 2 + 2 * static_cast<std::size_t>(params.n_cap_rings * params.n_segments);
  ASSERT_EQ(hand.vertices.size(), capsules.size() * n_per_part);
  std::vector<double> volume(capsules.size(), 0.0);
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& f : hand.faces) {
    const std::size_t part = static_cast<std::size_t>(f[0]) / n_per_part;
    for (int e = 0; e < 3; ++e) {
      ASSERT_EQ(static_cast<std::size_t>(f[e]) / n_per_part, part) << "a face joins two parts";
      ++directed[{f[e], f[(e + 1) % 3]}];
    }
    const Eigen::Vector3d a = hand.vertices[static_cast<std::size_t>(f[0])].cast<double>();
    const Eigen::Vector3d b = hand.vertices[static_cast<std::size_t>(f[1])].cast<double>();
    const Eigen::Vector3d c = hand.vertices[static_cast<std::size_t>(f[2])].cast<double>();
    volume[part] += a.dot(b.cross(c)) / 6.0;
  }
  int n_bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++n_bad;
  }
  EXPECT_EQ(n_bad, 0) << "edges not used exactly once in each direction";
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    const double r = capsules[i].radius_m;
    const double length = (capsules[i].b_m - capsules[i].a_m).norm();
    const double exact = kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r;
    EXPECT_GT(volume[i], 0.93 * exact) << "capsule " << i;  // inscribed polygons lose a few per cent
    EXPECT_LT(volume[i], exact) << "capsule " << i;
  }
}

TEST(HandModelTest, TheFingerRadiusParameterIsRespected) {
  for (const float radius_m : {0.006F, 0.008F, 0.0105F}) {
    HandParams params;
    params.finger_radius_m = radius_m;
    const Pose hand_T_hand = Pose::Identity();
    EXPECT_NEAR(SignedDistanceToHand(Eigen::Vector3f::Zero(), hand_T_hand, params), -radius_m, 1e-7F);
    EXPECT_EQ(HandCapsules(params).front().radius_m, radius_m);
    // Beside the fingertip, the surface is radius_m off the axis.
    const Eigen::Vector3f beside(radius_m, 0.0F, 0.005F);
    EXPECT_NEAR(SignedDistanceToHand(beside, hand_T_hand, params), 0.0F, 1e-7F);
    // The fingertip's mesh is radius_m wide around the axis near the tip.
    const Mesh hand = MakeHandMesh(params);
    float widest = 0.0F;
    for (const Eigen::Vector3f& p : hand.vertices) {
      if (p.z() < 0.004F) widest = std::max(widest, p.head<2>().norm());
    }
    EXPECT_NEAR(widest, radius_m, 1e-6F);
    // Touching puts the centre radius_m back from the target.
    const Pose frame_T_hand = HandPoseForFingertip(Eigen::Vector3f(0.0F, 0.0F, 0.5F), Eigen::Vector3f::UnitZ(), 0.0F, params);
    EXPECT_NEAR(FingertipCentre(frame_T_hand, params).z(), 0.5F - radius_m, 1e-6F);
  }
}

TEST(HandModelTest, BadInputIsAnError) {
  const HandParams params;
  EXPECT_THROW((void)HandPoseForFingertip(Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), 0.0F, params), Error);
  EXPECT_THROW((void)HandPoseForFingertip(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), std::nanf(""), params), Error);
  HandParams negative;
  negative.finger_radius_m = -0.008F;
  EXPECT_THROW((void)MakeHandMesh(negative), Error);
  HandParams stubby;
  stubby.finger_length_m = 0.015F;
  EXPECT_THROW((void)HandCapsules(stubby), Error);
  HandParams coarse;
  coarse.n_segments = 3;
  EXPECT_THROW((void)MakeHandMesh(coarse), Error);
}

TEST(HandModelTest, ParametersDescribeThemselves) {
  const std::vector<ParamInfo> info = DescribeParams<HandParams>();
  EXPECT_EQ(info.size(), 12U);
  for (const ParamInfo& field : info) {
    EXPECT_EQ(field.stage, "sim.hand");
    EXPECT_FALSE(field.doc.empty());
  }
  HandParams params;
  SetParam(params, "finger_radius_m", "0.01", "test");
  EXPECT_EQ(params.finger_radius_m, 0.01F);
  EXPECT_THROW(SetParam(params, "finger_radius_m", "0.5", "test"), Error);
}

}  // namespace
}  // namespace touchtrack
