// A pointing hand made of capsules: a straight index finger (three phalanges), a palm,
// the other three fingers curled into the palm and a tucked thumb. For the touch study
// (thesis chapter 5): a participant's index finger approaches a point on the mug, hovers,
// touches it and retreats.
//
// Hand frame: origin at the centre of the fingertip's end sphere; +z along the index
// finger from the tip towards the knuckle (the finger points along -z); +x out of the back
// of the hand (the palm and the curled fingers are on -x); +y across the knuckles from the
// index finger towards the little finger. Metres.
#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"

namespace touchtrack {

struct HandParams {
  static constexpr std::string_view kStage = "sim.hand";

  float finger_radius_m = 0.008F;        // index finger (participants differ); the fingertip's end sphere
  float finger_length_m = 0.080F;        // index finger from the knuckle joint's centre to the fingertip's surface
  float palm_width_m = 0.085F;           // across the knuckles (y)
  float palm_length_m = 0.090F;          // from the knuckles to the wrist (z)
  float palm_thickness_m = 0.025F;       // back of the hand to the palm (x)
  float other_finger_radius_m = 0.0085F; // the curled middle, ring and little fingers
  float thumb_radius_m = 0.010F;         // the tucked thumb
  int n_segments = 24;                   // vertices around each capsule: rounder but heavier
  int n_cap_rings = 6;                   // rings on each capsule's hemispherical end
  int color_r = 225;                     // skin
  int color_g = 170;
  int color_b = 140;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("finger_radius_m", finger_radius_m, ParamRange{0.003, 0.02}, "index finger's radius (= the fingertip's)");
    v("finger_length_m", finger_length_m, ParamRange{0.03, 0.15}, "index finger from the knuckle to the tip's surface");
    v("palm_width_m", palm_width_m, ParamRange{0.04, 0.15}, "palm's width across the knuckles");
    v("palm_length_m", palm_length_m, ParamRange{0.04, 0.15}, "palm's length from the knuckles to the wrist");
    v("palm_thickness_m", palm_thickness_m, ParamRange{0.01, 0.05}, "palm's thickness from back to front");
    v("other_finger_radius_m", other_finger_radius_m, ParamRange{0.003, 0.02}, "radius of the curled fingers");
    v("thumb_radius_m", thumb_radius_m, ParamRange{0.003, 0.02}, "radius of the tucked thumb");
    v("n_segments", n_segments, ParamRange{6, 256}, "vertices around each capsule: rounder but heavier");
    v("n_cap_rings", n_cap_rings, ParamRange{2, 128}, "rings on each capsule end: rounder but heavier");
    v("color_r", color_r, ParamRange{0, 255}, "red of the skin colour");
    v("color_g", color_g, ParamRange{0, 255}, "green of the skin colour");
    v("color_b", color_b, ParamRange{0, 255}, "blue of the skin colour");
  }
};

// The set of points within radius_m of the segment a_m–b_m.
struct Capsule {
  Eigen::Vector3f a_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f b_m = Eigen::Vector3f::Zero();
  float radius_m = 0.0F;
};

// Distance from p to the capsule's surface: negative inside.
[[nodiscard]] float SignedDistanceToCapsule(const Eigen::Vector3f& p, const Capsule& capsule);

// The hand's capsules in the hand frame. The first is the index finger's distal phalanx,
// from the fingertip centre (the origin) towards the knuckle, of radius finger_radius_m.
// Throws Error when the dimensions do not make a hand.
[[nodiscard]] std::vector<Capsule> HandCapsules(const HandParams& params);

// Every capsule tessellated as its own closed, outward-wound surface (hemispherical ends,
// vertices exactly on the capsule's surface, analytic normals), in the hand frame, skin
// colour per vertex. The parts overlap (a union, not a boolean merge).
[[nodiscard]] Mesh MakeHandMesh(const HandParams& params = {});

// frame_T_hand (for any frame: world, camera or an object's model frame) such that the index
// finger points along approach_direction (from the hand towards the target; normalised
// here) and the fingertip's surface is gap_m short of fingertip_target along it: gap 0
// touches the target, gap > 0 hovers, gap < 0 presses into it. The roll about the finger
// turns the back of the hand (+x_hand) towards back_of_hand_hint (projected perpendicular
// to the finger); when the hint is (nearly) parallel to the finger, the frame's +x, else +y.
// Throws Error for a zero or non-finite direction or a non-finite target or gap.
[[nodiscard]] Pose HandPoseForFingertip(const Eigen::Vector3f& fingertip_target, const Eigen::Vector3f& approach_direction,
                                        float gap_m, const HandParams& params,
                                        const Eigen::Vector3f& back_of_hand_hint = Eigen::Vector3f::UnitZ());

// The centre of the fingertip's end sphere in the frame.
[[nodiscard]] Eigen::Vector3f FingertipCentre(const Pose& frame_T_hand, const HandParams& params);

// Distance from p_frame to the hand's surface (the minimum over the capsules of the
// distance to the segment minus the radius): negative inside the hand.
[[nodiscard]] float SignedDistanceToHand(const Eigen::Vector3f& p_frame, const Pose& frame_T_hand,
                                         const HandParams& params);

}  // namespace touchtrack
