// Touch events from the per-frame touch results: touch_down when `touching` starts,
// touch_hold every hold_interval_s while it lasts, touch_up when it ends.
//
// The zone of a touch is the zone at touch_down, kept by its holds and its up: a touch is
// one event on one zone, as the thesis counts them (the finger may slide a little while it
// is held; the first contact is what the user meant). The contact point is the latest one
// (touch_down: the first; touch_up: the last seen).
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/params.h"
#include "touchtrack/touch/touch.h"

namespace touchtrack {

struct TouchEvent {
  enum class Type { kDown, kHold, kUp };
  Type type = Type::kDown;
  int zone_id = kNoZone;
  Eigen::Vector3f contact_model_m = Eigen::Vector3f::Zero();  // model frame
  double timestamp_s = 0.0;
  double duration_s = 0.0;  // since touch_down
};

// "touch_down", "touch_hold", "touch_up".
[[nodiscard]] std::string_view TouchEventTypeName(TouchEvent::Type type);

struct TouchEventParams {
  static constexpr std::string_view kStage = "touch.events";

  double hold_interval_s = 0.5;  // a touch_hold this often while a touch lasts

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("hold_interval_s", hold_interval_s, ParamRange{0.001, 3600.0},
      "a touch_hold event this often while a touch lasts: smaller reports more");
  }
};

class TouchEventGenerator {
 public:
  // Throws Error when hold_interval_s is out of range.
  explicit TouchEventGenerator(const TouchEventParams& params = {});

  // The events of one frame (at most a down, or a hold, or an up).
  [[nodiscard]] std::vector<TouchEvent> Update(const TouchResult& result, double timestamp_s);
  // Ends a touch still under way (the sequence ended): its touch_up, or nothing.
  [[nodiscard]] std::vector<TouchEvent> Finish(double timestamp_s);
  void Reset();

  [[nodiscard]] bool touching() const { return touching_; }

 private:
  [[nodiscard]] TouchEvent Make(TouchEvent::Type type, double timestamp_s) const;

  TouchEventParams params_;
  bool touching_ = false;
  int zone_id_ = kNoZone;
  Eigen::Vector3f contact_model_m_ = Eigen::Vector3f::Zero();
  double down_s_ = 0.0;
  double last_hold_s_ = 0.0;
};

}  // namespace touchtrack
