#include "touchtrack/output/event_output.h"

#include <cstdio>
#include <string>

#include <Eigen/Geometry>
#include <lo/lo.h>
#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

using nlohmann::ordered_json;

ordered_json Triple(const Eigen::Vector3f& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

// A direction (unit, camera frame) in the output space's axes.
Eigen::Vector3f OutputDirection(const Eigen::Vector3f& v_camera, OutputFrame space) {
  return CameraToOutputMm(v_camera, space).normalized();
}

}  // namespace

std::vector<NamedGesture> NameGestures(const FrameResult& frame, const std::vector<const ZoneSet*>& zones,
                                       const ActionMap& actions, const std::vector<Pose>& last_camera_T_model) {
  std::vector<NamedGesture> named;
  for (const ObjectTrack& object : frame.objects) {
    const auto index = static_cast<std::size_t>(object.id - 1);
    for (const GestureEvent& event : object.gestures) {
      NamedGesture g;
      g.object_id = object.id;
      g.model = object.name;
      g.event = event;
      if (index < zones.size() && zones[index] != nullptr) {
        if (const Zone* zone = zones[index]->Find(event.zone_id)) g.zone = zone->name;
      }
      g.camera_T_model = last_camera_T_model[index];
      g.actions = actions.ActionsFor(event, g.model, g.zone);
      named.push_back(std::move(g));
    }
  }
  return named;
}

// ---- EventLog

EventLog::EventLog(const std::filesystem::path& file, OutputFrame space) : space_(space), lines_(file) {
  ordered_json header;
  header["format"] = kEventLogFormat;
  header["version"] = kEventLogVersion;
  header["space"] = OutputFrameName(space);
  header["length_unit"] = "mm";
  header["angle_unit"] = "deg";
  header["time_unit"] = "s";
  lines_.Write(header.dump());
}

std::string EventLog::Line(std::int64_t frame_index, double timestamp_s, const NamedGesture& gesture, OutputFrame space) {
  const GestureEvent& e = gesture.event;
  ordered_json line;
  line["frame"] = frame_index;
  line["timestamp_s"] = timestamp_s;
  line["object"] = gesture.object_id;
  line["model"] = gesture.model;
  line["gesture"] = GestureTypeName(e.type);
  switch (e.type) {
    case GestureType::kRotate:
      line["direction"] = e.direction > 0 ? "counter_clockwise" : "clockwise";
      line["angle_deg"] = e.angle_deg;
      break;
    case GestureType::kTilt:
    case GestureType::kFlip:
    case GestureType::kUpright:
      line["angle_deg"] = e.angle_deg;
      if (e.vector_camera.norm() > 0.0F) line["lean_direction"] = Triple(OutputDirection(e.vector_camera, space));
      break;
    case GestureType::kLift:
    case GestureType::kPutDown:
      line["height_mm"] = 1000.0F * e.height_m;
      break;
    case GestureType::kMove:
      line["displacement_mm"] = Triple(CameraToOutputMm(e.vector_camera, space));
      break;
    case GestureType::kPoint:
      line["pointing_direction"] = Triple(OutputDirection(e.vector_camera, space));
      break;
    case GestureType::kTouchDown:
    case GestureType::kTouchHold:
    case GestureType::kTouchUp:
      line["zone_id"] = e.zone_id;
      line["zone"] = gesture.zone.empty() ? ordered_json(nullptr) : ordered_json(gesture.zone);
      line["contact_model_mm"] = Triple(1000.0F * e.contact_model_m);
      line["contact_mm"] = Triple(CameraToOutputMm(gesture.camera_T_model * e.contact_model_m, space));
      line["duration_s"] = e.duration_s;
      break;
  }
  line["actions"] = gesture.actions;
  return line.dump();
}

void EventLog::Write(std::int64_t frame_index, double timestamp_s, const std::vector<NamedGesture>& gestures) {
  for (const NamedGesture& g : gestures) lines_.Write(Line(frame_index, timestamp_s, g, space_));
}

// ---- OscOutput

struct OscOutput::Impl {
  lo_address address = nullptr;
  OscParams params;
  OutputFrame space = OutputFrame::kThesis;
  int next_session = 1;
  std::vector<int> object_sessions;  // per object: its session id while tracked, 0 when not
  std::vector<int> touch_sessions;   // per object: the touch's session id while touching, 0 when not

  // The camera point normalised as TUIO wants it: x, y over the image, z over the depth range.
  [[nodiscard]] Eigen::Vector3f Normalised(const Eigen::Vector3f& p_camera, const CameraIntrinsics& k) const {
    const float u = k.fx_px * p_camera.x() / p_camera.z() + k.cx_px;
    const float v = k.fy_px * p_camera.y() / p_camera.z() + k.cy_px;
    return {u / static_cast<float>(k.width_px), v / static_cast<float>(k.height_px),
            (p_camera.z() - params.depth_min_m) / (params.depth_max_m - params.depth_min_m)};
  }
};

OscOutput::OscOutput(const std::string& target, const OscParams& params, OutputFrame space) : impl_(std::make_unique<Impl>()) {
  CheckParamRanges(params);
  if (params.depth_max_m <= params.depth_min_m) {
    throw Error("output.osc.depth_max_m: " + std::to_string(params.depth_max_m) + " is not beyond depth_min_m " +
                std::to_string(params.depth_min_m));
  }
  const std::size_t colon = target.rfind(':');
  const std::string host = colon == std::string::npos ? "127.0.0.1" : target.substr(0, colon);
  const std::string port = colon == std::string::npos ? target : target.substr(colon + 1);
  const bool numeric = !port.empty() && port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos;
  if (host.empty() || !numeric || std::stoi(port) < 1 || std::stoi(port) > 65535) {
    throw Error("--osc: '" + target + "' is not an address; expected HOST:PORT or PORT (1 to 65535), e.g. 127.0.0.1:3333");
  }
  impl_->address = lo_address_new(host.c_str(), port.c_str());
  if (impl_->address == nullptr) throw Error("--osc: cannot make an OSC address of '" + target + "'");
  impl_->params = params;
  impl_->space = space;
}

OscOutput::~OscOutput() {
  if (impl_ && impl_->address != nullptr) lo_address_free(impl_->address);
}

void OscOutput::Send(const FrameResult& frame, const CameraIntrinsics& intrinsics, const std::vector<NamedGesture>& gestures) {
  Impl& s = *impl_;
  s.object_sessions.resize(frame.objects.size(), 0);
  s.touch_sessions.resize(frame.objects.size(), 0);
  const auto count = [this](int result) { n_send_errors_ += result < 0 ? 1U : 0U; };

  // Sessions: an object's lasts while it is tracked, a touch's while it is held.
  for (std::size_t i = 0; i < frame.objects.size(); ++i) {
    const ObjectTrack& object = frame.objects[i];
    s.object_sessions[i] = object.track.valid ? (s.object_sessions[i] != 0 ? s.object_sessions[i] : s.next_session++) : 0;
    const bool touching = object.track.valid && object.touch && object.touch->touching && object.touch->contact_model_m;
    s.touch_sessions[i] = touching ? (s.touch_sessions[i] != 0 ? s.touch_sessions[i] : s.next_session++) : 0;
  }

  if (s.params.tuio) {
    lo_timetag now;
    lo_timetag_now(&now);
    lo_bundle bundle = lo_bundle_new(LO_TT_IMMEDIATE);
    lo_message frm = lo_message_new();
    lo_message_add_int32(frm, static_cast<std::int32_t>(frame.frame_index));
    lo_message_add_timetag(frm, now);
    lo_message_add_int32(frm, (intrinsics.width_px << 16) | (intrinsics.height_px & 0xFFFF));
    lo_message_add_string(frm, "touchtrack");
    lo_bundle_add_message(bundle, "/tuio2/frm", frm);
    lo_message alive = lo_message_new();
    for (std::size_t i = 0; i < frame.objects.size(); ++i) {
      const ObjectTrack& object = frame.objects[i];
      if (!object.track.valid) continue;
      const Pose& pose = object.track.camera_T_model;
      const Eigen::Vector3f centre = s.Normalised(pose.translation(), intrinsics);
      const Eigen::AngleAxisf rotation(pose.linear());
      lo_message t3d = lo_message_new();
      lo_message_add_int32(t3d, s.object_sessions[i]);
      lo_message_add_int32(t3d, object.id << 16);  // tu_id: type = the object's id, user 0
      lo_message_add_int32(t3d, object.id);        // c_id
      lo_message_add_float(t3d, centre.x());
      lo_message_add_float(t3d, centre.y());
      lo_message_add_float(t3d, centre.z());
      lo_message_add_float(t3d, rotation.angle());
      lo_message_add_float(t3d, rotation.axis().x());
      lo_message_add_float(t3d, rotation.axis().y());
      lo_message_add_float(t3d, rotation.axis().z());
      lo_bundle_add_message(bundle, "/tuio2/t3d", t3d);
      lo_message_add_int32(alive, s.object_sessions[i]);
      if (s.touch_sessions[i] == 0) continue;
      const TouchResult& touch = *object.touch;
      const Eigen::Vector3f contact_camera = pose * *touch.contact_model_m;
      const Eigen::Vector3f contact = s.Normalised(contact_camera, intrinsics);
      const Eigen::Vector3f towards_finger = (touch.fingertip_camera_m - contact_camera).normalized();
      lo_message p3d = lo_message_new();
      lo_message_add_int32(p3d, s.touch_sessions[i]);
      lo_message_add_int32(p3d, 1 << 16);      // tu_id: type 1 (a finger), user 0
      lo_message_add_int32(p3d, touch.zone_id);  // c_id: the zone (-1: none)
      lo_message_add_float(p3d, contact.x());
      lo_message_add_float(p3d, contact.y());
      lo_message_add_float(p3d, contact.z());
      lo_message_add_float(p3d, towards_finger.x());
      lo_message_add_float(p3d, towards_finger.y());
      lo_message_add_float(p3d, towards_finger.z());
      lo_message_add_float(p3d, 0.0F);  // radius: not measured
      lo_bundle_add_message(bundle, "/tuio2/p3d", p3d);
      lo_message_add_int32(alive, s.touch_sessions[i]);
    }
    lo_bundle_add_message(bundle, "/tuio2/alv", alive);
    count(lo_send_bundle(s.address, bundle));
    lo_bundle_free_recursive(bundle);
  }

  if (s.params.poses) {
    for (const ObjectTrack& object : frame.objects) {
      if (!object.track.valid) continue;
      const OutputPose pose = CameraPoseToOutput(object.track.camera_T_model, s.space);
      const Eigen::Quaternionf q(pose.rotation);
      count(lo_send(s.address, "/touchtrack/pose", "isffffffff", object.id, object.name.c_str(),
                    static_cast<double>(pose.translation_mm.x()), static_cast<double>(pose.translation_mm.y()),
                    static_cast<double>(pose.translation_mm.z()), static_cast<double>(q.x()), static_cast<double>(q.y()),
                    static_cast<double>(q.z()), static_cast<double>(q.w()), static_cast<double>(object.track.quality)));
    }
  }
  for (const NamedGesture& g : gestures) {
    const GestureEvent& e = g.event;
    const float value = e.type == GestureType::kLift || e.type == GestureType::kPutDown ? 1000.0F * e.height_m
                        : e.type == GestureType::kMove                                  ? 1000.0F * e.vector_camera.norm()
                        : e.type == GestureType::kTouchDown || e.type == GestureType::kTouchHold ||
                                e.type == GestureType::kTouchUp
                            ? static_cast<float>(e.duration_s)
                            : e.angle_deg;
    const std::string gesture(GestureTypeName(e.type));
    count(lo_send(s.address, "/touchtrack/gesture", "sisifs", gesture.c_str(), g.object_id, g.model.c_str(), e.direction,
                  static_cast<double>(value), g.zone.c_str()));
    for (const std::string& action : g.actions) {
      count(lo_send(s.address, "/touchtrack/action", "ssiss", action.c_str(), gesture.c_str(), g.object_id,
                    g.model.c_str(), g.zone.c_str()));
    }
  }
}

}  // namespace touchtrack
