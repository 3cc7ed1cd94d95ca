#include "touchtrack/touch/touch_events.h"

#include <string>

#include "touchtrack/core/error.h"

namespace touchtrack {

std::string_view TouchEventTypeName(TouchEvent::Type type) {
  switch (type) {
    case TouchEvent::Type::kDown: return "touch_down";
    case TouchEvent::Type::kHold: return "touch_hold";
    case TouchEvent::Type::kUp: return "touch_up";
  }
  return "touch_down";
}

TouchEventGenerator::TouchEventGenerator(const TouchEventParams& params) : params_(params) {
  if (!(params_.hold_interval_s >= 0.001 && params_.hold_interval_s <= 3600.0)) {
    throw Error("touch.events.hold_interval_s: " + std::to_string(params_.hold_interval_s) +
                " is out of range; expected a value in [0.001, 3600]");
  }
}

void TouchEventGenerator::Reset() {
  touching_ = false;
  zone_id_ = kNoZone;
  contact_model_m_ = Eigen::Vector3f::Zero();
}

TouchEvent TouchEventGenerator::Make(TouchEvent::Type type, double timestamp_s) const {
  TouchEvent event;
  event.type = type;
  event.zone_id = zone_id_;
  event.contact_model_m = contact_model_m_;
  event.timestamp_s = timestamp_s;
  event.duration_s = timestamp_s - down_s_;
  return event;
}

std::vector<TouchEvent> TouchEventGenerator::Update(const TouchResult& result, double timestamp_s) {
  std::vector<TouchEvent> events;
  if (result.touching && result.contact_model_m) contact_model_m_ = *result.contact_model_m;
  if (result.touching && !touching_) {
    touching_ = true;
    zone_id_ = result.zone_id;
    down_s_ = timestamp_s;
    last_hold_s_ = timestamp_s;
    events.push_back(Make(TouchEvent::Type::kDown, timestamp_s));
  } else if (result.touching) {
    // A small tolerance so that 0.5 s at 30 Hz (15 frames of 1/30 s) is not one frame late.
    if (timestamp_s - last_hold_s_ >= params_.hold_interval_s - 1e-6) {
      last_hold_s_ = timestamp_s;
      events.push_back(Make(TouchEvent::Type::kHold, timestamp_s));
    }
  } else if (touching_) {
    events.push_back(Make(TouchEvent::Type::kUp, timestamp_s));
    Reset();
  }
  return events;
}

std::vector<TouchEvent> TouchEventGenerator::Finish(double timestamp_s) {
  std::vector<TouchEvent> events;
  if (touching_) {
    events.push_back(Make(TouchEvent::Type::kUp, timestamp_s));
    Reset();
  }
  return events;
}

}  // namespace touchtrack
