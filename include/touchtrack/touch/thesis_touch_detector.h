// The thesis' touch detector (TouchKind::kThesis, §3.2.2 "Surface Touch Detection", §3.3.3,
// defaults §3.3.4), as a baseline:
//  1. crop the scene to the model's box at the pose grown by crop_tolerance_m; remove the
//     points on or below the ground plane (its plane segmentation);
//  2. points whose HSV colour differs from the object's solid colour by more than the
//     tolerances (H 0.1, S 0.2; B 0 = not compared) are the hand;
//  3. keep the hand points within finger_width_m (15 mm) in depth of the one nearest the camera;
//  4. project them to a binary image (the crop scaled to the thesis' 480 × 640 projection);
//     the largest region's convex hull, if at least min_hull_px (1000) pixels, is the finger;
//  5. the hull's centre is the mean of its pixels; the fingertip the hull vertex farthest from
//     the centre and from the crop's edges (largest sum of the two distances);
//  6. the model rendered over the crop the same way; a touch when the fingertip's depth and
//     the model's depth at its pixel differ by less than touch_threshold_m.
// No hysteresis: touching = contact. The contact point is the model's surface at the
// fingertip's pixel.
//
// Interpretations (the thesis is silent or inconsistent): the projection's size and scaling
// (its 1000-pixel hull only makes sense for a crop scaled up to 640 × 480 — a finger 1 m
// away covers a few hundred camera pixels); the threshold, printed as 0.11 mm, far below the
// Kinect's depth step at 1 m (about 3 mm), where literally no touch would ever be reported
// (the fingertip's front is a finger's thickness in front of the surface it touches): the
// default here, 11 mm, reads the printed "0.11" as 0.11 of the thesis' centimetre-scale
// drawings... in short, it is our choice, a typical finger thickness; set
// touch.thesis.touch_threshold_m=0.00011 for the literal value. Colour tolerance B = 0 is
// read as "brightness not compared" (an exact brightness match would make every point hand).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/touch/crop_render.h"
#include "touchtrack/touch/touch.h"

namespace touchtrack {

class ThesisTouchDetector final : public TouchDetector {
 public:
  explicit ThesisTouchDetector(const ThesisTouchParams& params);

  [[nodiscard]] TouchResult Update(const TouchInput& input) override;
  void Reset() override {}

 private:
  ThesisTouchParams params_;
  CropDepth model_depth_;
  std::vector<Eigen::Vector3f> vertices_camera_;
  std::vector<float> finger_depth_;  // per crop pixel: depth of a kept finger point, 0 = none
  std::vector<int> component_;
  std::vector<int> queue_;
};

}  // namespace touchtrack
