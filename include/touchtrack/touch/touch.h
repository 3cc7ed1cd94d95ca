// Single-finger touch detection on a tracked object (thesis §3.2.2 "Surface Touch
// Detection", §3.3.3, §3.3.4; ../shared/design/ALGORITHMS.md §4). Two detectors behind one
// interface:
//
// - kDefault (DefaultTouchDetector, ours): the model's surface rendered over the object's
//   crop at the tracked pose is the main cue. Measured points in front of that surface (or
//   beside its silhouette, above the ground plane) are occluders; the finger is the
//   connected occluder region that reaches the object; the fingertip its extreme towards
//   the object (nearest the surface, then farthest along the finger); the finger near it is
//   fitted as a capsule (its cylinder's axis and line, then where along it the end sphere
//   fits the points best; its radius measured over the sequence: the median of free fits,
//   finger_radius_m until there are 10, and once touches have been held calibration_frames,
//   the radius that made their gap zero); the gap is that sphere's distance to the rendered
//   surface, and the contact point the nearest surface point, model frame, mapped to a zone.
//   Colour is a second cue only: pixels within the surface's depth band whose hue is none
//   of the model's vertex colours' hues join the finger's region (connectivity) but not the
//   fingertip fit, and a region needs min_finger_px pixels measured in front of the surface
//   (so a mug of two colours, whose blended seam is no model hue, is no finger); a region
//   mostly of a model colour (its hue and saturation) is the object itself outside its
//   rendered silhouette (the tracked pose a millimetre off), no finger. Hysteresis
//   (enter/leave gaps) and minimum frame counts turn the raw contact into `touching`; a
//   touch starts once the contact points of its first frames agree, at their median (so a
//   stray frame names no zone); while a touch is pending or held the contact is smoothed,
//   and the finger is the region near its last fingertip (finger_continuity_m), which then
//   needs only min_held_finger_px pixels (a fingertip peeking past the hand); a finger whose
//   tip reaches no surface within search_radius_m counts as none seen (max_missing_frames).
// - kThesis (ThesisTouchDetector): the thesis' pipeline as published, as a baseline.
//
// Camera frame: OpenCV; model frame of the PreparedModel; metres.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include <Eigen/Core>

#include "touchtrack/core/error.h"
#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/core/zones.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"

namespace touchtrack {

enum class TouchKind {
  kDefault,  // DefaultTouchDetector: depth against the rendered model surface, hysteresis
  kThesis,   // ThesisTouchDetector: HSV segmentation, convex hull, fingertip depth test
};
// "default" or "thesis"; Parse throws Error naming `flag` for anything else.
[[nodiscard]] std::string_view TouchKindName(TouchKind kind);
[[nodiscard]] TouchKind ParseTouchKind(std::string_view text, std::string_view flag);

struct TouchParams {
  static constexpr std::string_view kStage = "touch";

  float crop_margin_m = 0.04F;          // the crop: the model's box at the pose grown by this
  float near_m = 0.05F;                 // model geometry nearer the camera is not rendered
  float surface_tolerance_m = 0.006F;   // measured depth this close to the rendered surface is the object
  float ground_margin_m = 0.008F;       // points this close to (or below) the ground plane are the table
  float behind_margin_m = 0.03F;        // points this far behind the model's farthest depth are background
  float max_neighbour_jump_m = 0.02F;   // neighbouring pixels of one region differ in depth by less
  int min_finger_px = 12;               // smaller occluder regions are noise
  int min_held_finger_px = 4;           //   or, within finger_continuity_m of a held touch's fingertip, smaller than this
  float search_radius_m = 0.025F;       // surface points are searched this far around a finger point
  float near_band_m = 0.006F;           // finger points this much farther than the nearest are not the tip
  float tip_length_m = 0.012F;          // the tip: finger points this far from the extreme along the finger
  float finger_radius_m = 0.0085F;      // the fingertip sphere's radius (typical adult index finger)
  bool estimate_radius = true;          // measure the finger's radius over the sequence (median of free fits)
  int calibration_frames = 30;          // with estimate_radius, a held touch of this many contact frames (past its
                                        //   first and last 10) calibrates the radius: the finger lies on the
                                        //   surface, its gap is zero (0: off)
  int sphere_iterations = 5;            // Gauss-Newton steps of the fingertip fit (the capsule's: then as many trimmed)
  bool fit_cylinder = true;             // fit the fingertip as a capsule's end (else a sphere on the tip points
                                        // alone, which sits nearer the camera for a finger pointing away from it)
  float fingertip_reach_m = 0.03F;      // the finger's points this near the tip fit its cylinder and end
  float sphere_inlier_m = 0.0025F;      // the capsule fit's trimmed steps use the points this close to it
  float enter_gap_m = 0.004F;           // raw contact: the fitted sphere's gap to the surface at most this
  float enter_mean_gap_m = 0.0035F;     // or, over min_down_frames frames, the gap's mean at most this
  float enter_max_gap_m = 0.005F;       //   and each frame's at most this
  float leave_gap_m = 0.007F;           // a touch ends once the gap exceeds this (hysteresis)
  int min_down_frames = 3;              // consecutive contact frames before touching (a hover's noise rarely lasts 3)
  float max_down_spread_m = 0.01F;      // ... and their contact points this close to their median (the contact settled)
  int min_up_frames = 3;                // consecutive non-contact frames before a touch ends
  int max_missing_frames = 3;           // frames a held touch survives without a finger seen (or one reaching no
                                        //   surface within search_radius_m) or a pose
  bool use_color = true;                // colour as the second cue (needs the frame's colour and mesh colours)
  float color_hue_tolerance = 0.08F;    // hue distance (0-1 circle) beyond which a pixel is not the model's colour
  float color_min_saturation = 0.15F;   // less saturated pixels or model colours carry no usable hue
  float max_object_color_share = 0.5F;  // a region more of whose pixels than this have a model colour is the
                                        //   object itself off the pose (an edge a millimetre out), no finger
  float object_saturation_tolerance = 0.2F;  // a model colour: its hue, and its saturation within this
  float contact_smoothing = 0.5F;       // share of the previous contact point kept while touching
  float finger_continuity_m = 0.03F;    // while a touch is held or pending, the finger is the region reaching the
                                        //   object within this of the last contact's fingertip (0: off)

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("crop_margin_m", crop_margin_m, ParamRange{0.0, 0.5},
      "the crop is the model's box grown by this: larger sees fingers earlier, costs time");
    v("near_m", near_m, ParamRange{0.001, 10.0}, "model geometry nearer than this is not rendered");
    v("surface_tolerance_m", surface_tolerance_m, ParamRange{0.0005, 0.1},
      "measured depth this close to the rendered surface is the object: larger ignores noise, eats the fingertip");
    v("ground_margin_m", ground_margin_m, ParamRange{0.0, 0.1}, "points this close to or below the ground plane are the table");
    v("behind_margin_m", behind_margin_m, ParamRange{0.0, 1.0}, "points this far behind the model are background");
    v("max_neighbour_jump_m", max_neighbour_jump_m, ParamRange{0.001, 0.5},
      "neighbouring pixels of one occluder region differ in depth by less: larger merges more");
    v("min_finger_px", min_finger_px, ParamRange{1, 100000}, "occluder regions with fewer pixels are noise");
    v("min_held_finger_px", min_held_finger_px, ParamRange{1, 100000},
      "while a touch is held or about to start, a region within finger_continuity_m of its fingertip needs only this "
      "many pixels (a fingertip peeking past the hand that covers the rest of the finger showed 9-22)");
    v("search_radius_m", search_radius_m, ParamRange{0.002, 0.2},
      "surface points are searched this far around a finger point: larger finds far surfaces, costs time");
    v("near_band_m", near_band_m, ParamRange{0.0, 0.1}, "finger points farther than the nearest by this are not the tip");
    v("tip_length_m", tip_length_m, ParamRange{0.001, 0.1}, "the tip: finger points this far from its extreme along the finger");
    v("finger_radius_m", finger_radius_m, ParamRange{0.003, 0.03}, "the fingertip sphere's radius (the start, when estimated)");
    v("estimate_radius", estimate_radius, ParamRange{},
      "measure the finger's radius over the sequence (from 10 frames on; Reset forgets it), else finger_radius_m");
    v("calibration_frames", calibration_frames, ParamRange{0, 100000},
      "with estimate_radius, a touch held this many contact frames past its first and last 10 calibrates the radius to "
      "the one that makes its median gap zero (the median over the last 5 such touches is used; the free fits' median "
      "follows the frames just seen and can read a finger millimetres off, so that a low hover reads as a touch): "
      "0 turns it off");
    v("sphere_iterations", sphere_iterations, ParamRange{0, 100},
      "Gauss-Newton steps of the fingertip fit (with fit_cylinder, then as many on the points near the capsule)");
    v("fit_cylinder", fit_cylinder, ParamRange{},
      "fit the finger's cylinder and its end (else the end sphere on the tip points alone)");
    v("fingertip_reach_m", fingertip_reach_m, ParamRange{0.005, 0.2},
      "finger points this near the tip fit the fingertip's cylinder and end: longer is steadier if the finger is straight");
    v("sphere_inlier_m", sphere_inlier_m, ParamRange{0.0005, 0.05},
      "with fit_cylinder, the trimmed steps keep the points this close to the capsule: smaller ignores more noise, keeps fewer");
    v("enter_gap_m", enter_gap_m, ParamRange{-0.05, 0.1},
      "a frame is a contact when the fingertip's gap to the surface is at most this: larger reports hovers");
    v("enter_mean_gap_m", enter_mean_gap_m, ParamRange{-0.05, 0.1},
      "a touch also starts after min_down_frames frames each within enter_max_gap_m whose mean gap is at most this: "
      "one frame of the sensor's noise over enter_gap_m among clear contacts does not start the count again");
    v("enter_max_gap_m", enter_max_gap_m, ParamRange{-0.05, 0.1},
      "the largest gap a frame of a touch about to start may have (≥ enter_gap_m; equal: every frame within enter_gap_m)");
    v("leave_gap_m", leave_gap_m, ParamRange{-0.05, 0.1},
      "a touch continues while the gap is at most this (≥ enter_gap_m): larger holds through noise");
    v("min_down_frames", min_down_frames, ParamRange{1, 1000},
      "consecutive contact frames before a touch starts (see enter_mean_gap_m): more is later");
    v("max_down_spread_m", max_down_spread_m, ParamRange{0.0, 1.0},
      "a touch starts once the contact points of those frames are this close to their median (one frame's outlier or a "
      "finger still sliding over the rim waits; after 3 × min_down_frames it starts anyway), and its zone is that median's");
    v("min_up_frames", min_up_frames, ParamRange{1, 1000},
      "consecutive non-contact frames before a touch ends: a held fingertip misread for two frames does not end it "
      "(each more costs touch_up a frame)");
    v("max_missing_frames", max_missing_frames, ParamRange{0, 1000},
      "frames a touch survives with no finger seen (or one whose tip reaches no surface within search_radius_m: the tip "
      "hidden, a knuckle measured), or with the object not tracked (a moment's loss under the hand)");
    v("use_color", use_color, ParamRange{}, "colour as the second cue (hue against the model's rendered vertex colours)");
    v("color_hue_tolerance", color_hue_tolerance, ParamRange{0.0, 0.5}, "hue distance beyond which a pixel is not the model's colour");
    v("color_min_saturation", color_min_saturation, ParamRange{0.0, 1.0}, "pixels or model colours less saturated carry no hue");
    v("max_object_color_share", max_object_color_share, ParamRange{0.0, 1.0},
      "a region with more of its pixels of a model colour is the object itself seen off the tracked pose (its rim or "
      "edge a millimetre outside the rendered one), not a finger: lower rejects more, risks a finger of the object's colour; 1: never");
    v("object_saturation_tolerance", object_saturation_tolerance, ParamRange{0.0, 1.0},
      "a pixel has a model colour when its hue is within color_hue_tolerance of it and its saturation within this "
      "(skin is a paler red than a red mug)");
    v("finger_continuity_m", finger_continuity_m, ParamRange{0.0, 1.0},
      "while a touch is held or about to start, of the regions that reach the object the finger is the one with a "
      "point within this of the last contact frame's fingertip, if any (another part of the hand reaching the object "
      "as well took over every other frame, 7 cm away, and broke a held touch into several); 0: off");
    v("contact_smoothing", contact_smoothing, ParamRange{0.0, 0.99},
      "share of the previous contact point kept while touching: steadier, lags more");
  }
};

// The thesis' parameters (§3.3.4) with its defaults.
struct ThesisTouchParams {
  static constexpr std::string_view kStage = "touch.thesis";

  float crop_tolerance_m = 0.02F;     // cropping tolerance around the model's box (20 mm)
  float hue_tolerance = 0.1F;         // HSV tolerance, H in [0, 1] (0.1)
  float saturation_tolerance = 0.2F;  // S (0.2)
  float value_tolerance = 0.0F;       // B (0): 0 means brightness is not compared
  float finger_width_m = 0.015F;      // hand points within this depth of the nearest one (15 mm)
  int min_hull_px = 1000;             // the smallest convex hull, in projection pixels (1000)
  int projection_width_px = 480;      // the binary projection image (the thesis: 640 high, 480 wide)
  int projection_height_px = 640;
  float touch_threshold_m = 0.011F;   // fingertip vs model depth difference for a touch (thesis_touch_detector.h)
  float ground_margin_m = 0.005F;     // points on or below the ground plane are removed (plane segmentation)

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("crop_tolerance_m", crop_tolerance_m, ParamRange{0.0, 0.5}, "crop around the model's box (thesis: 20 mm)");
    v("hue_tolerance", hue_tolerance, ParamRange{0.0, 1.0}, "hue tolerance of the object's solid colour (thesis: 0.1)");
    v("saturation_tolerance", saturation_tolerance, ParamRange{0.0, 1.0}, "saturation tolerance (thesis: 0.2)");
    v("value_tolerance", value_tolerance, ParamRange{0.0, 1.0}, "brightness tolerance; 0 = not compared (thesis: 0)");
    v("finger_width_m", finger_width_m, ParamRange{0.001, 0.2},
      "hand points within this depth of the nearest hand point are the finger (thesis: 15 mm)");
    v("min_hull_px", min_hull_px, ParamRange{1, 10000000}, "smallest convex hull of the finger, projection pixels (thesis: 1000)");
    v("projection_width_px", projection_width_px, ParamRange{16, 8192}, "width of the binary projection the crop is scaled to");
    v("projection_height_px", projection_height_px, ParamRange{16, 8192}, "height of that projection");
    v("touch_threshold_m", touch_threshold_m, ParamRange{0.0, 1.0},
      "a touch when fingertip and model depth differ by less (thesis prints 0.11 mm, unusable; see thesis_touch_detector.h)");
    v("ground_margin_m", ground_margin_m, ParamRange{0.0, 0.1}, "points this close to or below the ground plane are removed");
  }
};

struct TouchInput {
  const RgbdFrame* frame = nullptr;
  const PreparedModel* model = nullptr;
  const Mesh* mesh = nullptr;                       // rendered when it has faces; else the model's samples are splatted
  Pose camera_T_model = Pose::Identity();           // the tracked pose this frame
  bool tracked = true;                              // false: no pose this frame (the object lost); nothing is
                                                    //   looked for, a held touch survives as without a finger
  const ZoneSet* zones = nullptr;                   // null or empty: zone_id stays kNoZone
  std::optional<Rgb8> object_color;                 // the thesis' solid colour (mean vertex colour)
  std::optional<Plane> ground_camera;               // the supporting plane, when known
};

// TouchResult::problem of a frame whose TouchInput::tracked is false (both detectors).
inline constexpr std::string_view kNotTrackedProblem = "the object is not tracked";

struct TouchResult {
  bool valid = false;           // the input was usable (a frame with depth, a model in front of the camera)
  std::string problem;          // why not, when !valid
  bool finger_found = false;    // a finger (hand points reaching the object) seen this frame
  bool contact = false;         // this frame's raw decision
  bool touching = false;        // after hysteresis / minimum duration: what events use
  Eigen::Vector2f fingertip_px = Eigen::Vector2f::Zero();
  Eigen::Vector3f fingertip_camera_m = Eigen::Vector3f::Zero();  // the fitted fingertip sphere's centre (thesis: the tip point)
  std::optional<Eigen::Vector3f> contact_model_m;  // contact on the model surface, model frame: with a finger whose tip
                                                   //   is within search_radius_m of it (while a touch is held or
                                                   //   pending, the smoothed contact of the touch)
  int zone_id = kNoZone;        // the zone of contact_model_m
  float gap_m = 0.0F;           // fingertip (sphere surface) to the model surface
  int n_finger_px = 0;          // pixels of the finger region
  double time_s = 0.0;          // this stage's work in this frame
};

class TouchDetector {
 public:
  virtual ~TouchDetector() = default;
  [[nodiscard]] virtual TouchResult Update(const TouchInput& input) = 0;
  virtual void Reset() = 0;  // forget the hysteresis state (a new sequence)
};

// Throws Error when a parameter is out of its range, leave_gap_m < enter_gap_m or enter_max_gap_m < enter_gap_m.
[[nodiscard]] std::unique_ptr<TouchDetector> MakeTouchDetector(TouchKind kind, const TouchParams& params,
                                                               const ThesisTouchParams& thesis);

// The mean vertex colour of a mesh (the thesis' solid colour), or nullopt without colours.
[[nodiscard]] std::optional<Rgb8> MeanVertexColor(const Mesh& mesh);

// HSV of an 8-bit colour, each in [0, 1] (hue a circle).
struct Hsv {
  float h = 0.0F;
  float s = 0.0F;
  float v = 0.0F;
};
[[nodiscard]] Hsv ToHsv(const Rgb8& color);
// Distance of two hues on the unit circle, in [0, 0.5].
[[nodiscard]] float HueDistance(float a, float b);

}  // namespace touchtrack
