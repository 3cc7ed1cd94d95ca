#include "touchtrack/web/viewer_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"
#include "touchtrack/track/tracker.h"

namespace touchtrack {
namespace {

constexpr float kPi = 3.14159265358979F;

std::string Base64(const std::uint8_t* data, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t b0 = data[i];
    const std::uint32_t b1 = i + 1 < n ? data[i + 1] : 0U;
    const std::uint32_t b2 = i + 2 < n ? data[i + 2] : 0U;
    const std::uint32_t triple = (b0 << 16U) | (b1 << 8U) | b2;
    out.push_back(kAlphabet[(triple >> 18U) & 63U]);
    out.push_back(kAlphabet[(triple >> 12U) & 63U]);
    out.push_back(i + 1 < n ? kAlphabet[(triple >> 6U) & 63U] : '=');
    out.push_back(i + 2 < n ? kAlphabet[triple & 63U] : '=');
  }
  return out;
}

nlohmann::json Vec3(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Vector3f ParsePoint(const nlohmann::json& value, std::size_t index) {
  const std::string where = "points_camera_m[" + std::to_string(index) + "]";
  if (!value.is_array() || value.size() != 3) throw Error(where + ": expected [x, y, z] in metres");
  Eigen::Vector3f p;
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json& c = value[static_cast<std::size_t>(k)];
    if (!c.is_number() || !std::isfinite(c.get<double>())) throw Error(where + ": expected three finite numbers");
    p[k] = c.get<float>();
  }
  return p;
}

std::string SettingValue(const std::string& key, const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  if (value.is_number()) return value.dump();
  throw Error("settings." + key + ": expected a number, a bool or a string");
}

// "#rrggbb" of zone `index` of `n`, evenly spaced hues.
std::string ZoneColor(std::size_t index, std::size_t n) {
  const float hue = 6.0F * static_cast<float>(index) / static_cast<float>(std::max<std::size_t>(n, 1));
  const float x = 1.0F - std::abs(std::fmod(hue, 2.0F) - 1.0F);
  float r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0: r = 1; g = x; break;
    case 1: r = x; g = 1; break;
    case 2: g = 1; b = x; break;
    case 3: g = x; b = 1; break;
    case 4: r = x; b = 1; break;
    default: r = 1; b = x; break;
  }
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", static_cast<unsigned>(40 + 200 * r), static_cast<unsigned>(40 + 200 * g),
                static_cast<unsigned>(40 + 200 * b));
  return text;
}

nlohmann::json CloudJson(const RgbdFrame& frame, const CloudParams& params) {
  const int width = frame.depth.width;
  const int height = frame.depth.height;
  const double n_pixels = static_cast<double>(width) * static_cast<double>(height);
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(n_pixels / std::max(params.max_points, 1)))));
  const CameraIntrinsics& k = frame.intrinsics;
  std::vector<std::int16_t> xyz_mm;
  std::vector<std::uint8_t> rgb;
  xyz_mm.reserve(static_cast<std::size_t>(3 * params.max_points));
  const bool color = frame.HasColor();
  for (int y = step / 2; y < height; y += step) {
    for (int x = step / 2; x < width; x += step) {
      const float z_m = frame.DepthAtM(x, y);
      if (z_m <= 0.0F || z_m > 30.0F) continue;
      const Eigen::Vector3f p = k.Unproject(static_cast<float>(x), static_cast<float>(y), z_m);
      for (const float v : {p.x(), p.y(), p.z()}) {
        xyz_mm.push_back(static_cast<std::int16_t>(std::clamp(std::lround(1000.0F * v), -32767L, 32767L)));
      }
      if (color) {
        const Rgb8& c = frame.color.at(x, y);
        rgb.insert(rgb.end(), {c.r, c.g, c.b});
      }
    }
  }
  // int16 little-endian, as the page reads it (x86 and ARM are little-endian).
  std::vector<std::uint8_t> bytes(xyz_mm.size() * 2);
  for (std::size_t i = 0; i < xyz_mm.size(); ++i) {
    const auto u = static_cast<std::uint16_t>(xyz_mm[i]);
    bytes[2 * i] = static_cast<std::uint8_t>(u & 0xFFU);
    bytes[2 * i + 1] = static_cast<std::uint8_t>(u >> 8U);
  }
  nlohmann::json out = {{"n", xyz_mm.size() / 3}, {"step_px", step}, {"xyz_mm", Base64(bytes.data(), bytes.size())}};
  if (color) out["rgb"] = Base64(rgb.data(), rgb.size());
  return out;
}

nlohmann::json ObjectJson(const ObjectTrack& object, const ZoneSet* zones, OutputFrame space) {
  const TrackResult& t = object.track;
  nlohmann::json entry = {{"id", object.id}, {"model", object.name}, {"state", TrackStateName(t.state)},
                          {"valid", t.valid}, {"detected", t.detected}, {"time_ms", 1000.0 * t.time_s}};
  if (t.valid) {
    const Eigen::Matrix4f m = t.camera_T_model.matrix();
    entry["camera_T_model"] = std::vector<float>(m.data(), m.data() + 16);  // column-major, metres
    const OutputPose pose = CameraPoseToOutput(t.camera_T_model, space);
    nlohmann::json rotation = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) rotation.push_back(pose.rotation(r, c));
    }
    entry["translation_mm"] = Vec3(pose.translation_mm);
    entry["rotation"] = rotation;
    entry["quality"] = t.quality;
    entry["rms_mm"] = 1000.0F * t.rms_m;
  }
  if (object.touch) {
    const TouchResult& touch = *object.touch;
    const Zone* zone = zones != nullptr ? zones->Find(touch.zone_id) : nullptr;
    nlohmann::json tj = {{"touching", touch.touching}, {"contact", touch.contact}, {"finger_found", touch.finger_found},
                         {"zone_id", touch.zone_id}, {"zone", zone != nullptr ? nlohmann::json(zone->name) : nlohmann::json()}};
    if (touch.contact_model_m) tj["contact_model_m"] = Vec3(*touch.contact_model_m);
    if (touch.finger_found) tj["fingertip_camera_m"] = Vec3(touch.fingertip_camera_m);
    entry["touch"] = std::move(tj);
  }
  return entry;
}

}  // namespace

std::string_view ViewerCommandName(ViewerCommandType type) {
  switch (type) {
    case ViewerCommandType::kSetPlane: return "set_plane";
    case ViewerCommandType::kClearPlane: return "clear_plane";
    case ViewerCommandType::kTrack: return "track";
    case ViewerCommandType::kDetectAgain: return "detect_again";
    case ViewerCommandType::kSetParams: return "set_params";
  }
  return "?";
}

Plane PlaneFromPoints(const std::array<Eigen::Vector3f, 3>& p, float min_angle_deg) {
  for (const Eigen::Vector3f& q : p) {
    if (!q.allFinite()) throw Error("plane: a point is not finite; expected three measured points");
  }
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3f u = p[static_cast<std::size_t>((i + 1) % 3)] - p[static_cast<std::size_t>(i)];
    const Eigen::Vector3f v = p[static_cast<std::size_t>((i + 2) % 3)] - p[static_cast<std::size_t>(i)];
    if (u.norm() < 1e-4F || v.norm() < 1e-4F) throw Error("plane: two of the three points coincide; expected three distinct points");
    const float angle_deg = std::acos(std::clamp(u.normalized().dot(v.normalized()), -1.0F, 1.0F)) * 180.0F / kPi;
    if (angle_deg < min_angle_deg) {
      throw Error("plane: the three points are (nearly) on a line (an angle of " + std::to_string(angle_deg) +
                  "°); expected a triangle with every angle ≥ " + std::to_string(min_angle_deg) + "°");
    }
  }
  Plane plane;
  plane.n_camera = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
  plane.d_m = plane.n_camera.dot(p[0]);
  if (plane.d_m > 0.0F) {  // the camera (origin) must be on the positive side
    plane.n_camera = -plane.n_camera;
    plane.d_m = -plane.d_m;
  }
  return plane;
}

ViewerCommand ParseViewerCommand(const std::string& body) {
  const nlohmann::json json = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) throw Error("command: not JSON; expected an object such as {\"type\": \"track\"}");
  if (!json.is_object() || !json.contains("type") || !json["type"].is_string()) {
    throw Error("command: no \"type\"; expected one of set_plane, clear_plane, track, detect_again, set_params");
  }
  const std::string type = json["type"].get<std::string>();
  ViewerCommand command;
  if (type == "set_plane") {
    command.type = ViewerCommandType::kSetPlane;
    if (!json.contains("points_camera_m") || !json["points_camera_m"].is_array() || json["points_camera_m"].size() != 3) {
      throw Error("set_plane: points_camera_m: expected three points [[x, y, z], …] in the camera frame (metres)");
    }
    for (std::size_t i = 0; i < 3; ++i) command.points_camera_m[i] = ParsePoint(json["points_camera_m"][i], i);
    command.plane_camera = PlaneFromPoints(command.points_camera_m);
  } else if (type == "clear_plane") {
    command.type = ViewerCommandType::kClearPlane;
  } else if (type == "track") {
    command.type = ViewerCommandType::kTrack;
  } else if (type == "detect_again") {
    command.type = ViewerCommandType::kDetectAgain;
  } else if (type == "set_params") {
    command.type = ViewerCommandType::kSetParams;
    if (!json.contains("settings") || !json["settings"].is_object() || json["settings"].empty()) {
      throw Error("set_params: settings: expected an object {\"stage.name\": value, …}");
    }
    for (const auto& [key, value] : json["settings"].items()) command.settings.emplace_back(key, SettingValue(key, value));
  } else {
    throw Error("command: type '" + type + "' is unknown; expected set_plane, clear_plane, track, detect_again or set_params");
  }
  return command;
}

std::string ModelJson(const std::vector<ViewerObject>& objects) {
  nlohmann::json list = nlohmann::json::array();
  for (const ViewerObject& object : objects) {
    std::vector<float> vertices;
    std::vector<int> vertex_zone;
    std::vector<int> triangles;
    if (object.mesh != nullptr) {
      for (const Eigen::Vector3f& v : object.mesh->vertices) {
        vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
        vertex_zone.push_back(object.zones != nullptr ? object.zones->ZoneIdAt(v) : kNoZone);
      }
      for (const Eigen::Vector3i& f : object.mesh->faces) triangles.insert(triangles.end(), {f.x(), f.y(), f.z()});
    }
    nlohmann::json zones = nlohmann::json::array();
    if (object.zones != nullptr) {
      for (std::size_t i = 0; i < object.zones->size(); ++i) {
        const Zone& zone = object.zones->zones()[i];
        zones.push_back({{"id", zone.id}, {"name", zone.name}, {"color", ZoneColor(i, object.zones->size())}});
      }
    }
    list.push_back({{"id", object.id}, {"name", object.name}, {"vertices_m", std::move(vertices)},
                    {"triangles", std::move(triangles)}, {"vertex_zone", std::move(vertex_zone)}, {"zones", std::move(zones)}});
  }
  return nlohmann::json{{"objects", std::move(list)}}.dump();
}

std::string SnapshotJson(const ViewerSnapshot& s, const CloudParams& cloud) {
  nlohmann::json out = {{"state", s.state}, {"fps", s.fps}, {"space", OutputFrameName(s.space)}, {"message", s.message},
                        {"plane", nullptr}, {"plane_source", s.plane_source}, {"objects", nlohmann::json::array()}};
  if (s.plane_camera) out["plane"] = {{"n_camera", Vec3(s.plane_camera->n_camera)}, {"d_m", s.plane_camera->d_m}};
  if (s.frame != nullptr) {
    out["frame"] = s.frame->frame_index;
    out["timestamp_s"] = s.frame->timestamp_s;
    out["cloud"] = CloudJson(*s.frame, cloud);
  }
  if (s.result != nullptr) {
    const FrameResult& r = *s.result;
    out["frame"] = r.frame_index;
    out["timestamp_s"] = r.timestamp_s;
    out["latency_ms"] = {{"ground_plane", 1000.0 * r.timings.ground_plane_s}, {"track", 1000.0 * r.timings.track_s},
                         {"touch", 1000.0 * r.timings.touch_s}, {"interpret", 1000.0 * r.timings.interpret_s},
                         {"total", 1000.0 * r.timings.total_s}};
    for (const ObjectTrack& object : r.objects) {
      const auto index = static_cast<std::size_t>(object.id - 1);
      const ZoneSet* zones = s.zones != nullptr && index < s.zones->size() ? (*s.zones)[index] : nullptr;
      out["objects"].push_back(ObjectJson(object, zones, s.space));
    }
  }
  return out.dump();
}

}  // namespace touchtrack
