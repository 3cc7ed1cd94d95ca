// What leaves the process (issue 7, ARCHITECTURE.md "output"): each frame's gestures with
// the actions an action map gives them, as JSON lines (EventLog) and as OSC over UDP
// (OscOutput: TUIO 2.0 bundles and plain /touchtrack/... messages). Formats in
// docs/formats.md ("Events", "OSC and TUIO 2.0").
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/params.h"
#include "touchtrack/interpret/action_map.h"
#include "touchtrack/interpret/gestures.h"
#include "touchtrack/output/json_lines.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/scene/output_space.h"

namespace touchtrack {

inline constexpr const char* kEventLogFormat = "touchtrack-events";
inline constexpr int kEventLogVersion = 1;

// One gesture of one object, with what it means.
struct NamedGesture {
  int object_id = 0;
  std::string model;
  GestureEvent event;
  std::string zone;                  // touch gestures: the zone's name ("" for none)
  Pose camera_T_model = Pose::Identity();  // the object's pose (its last one when it was not tracked)
  std::vector<std::string> actions;  // from the action map, in its order
};

// The frame's gestures of every object, named by `zones` (per object, may be null) and
// mapped by `actions`; their contact points are placed at `last_camera_T_model` (per object:
// its pose this frame, or the last one it was tracked at).
[[nodiscard]] std::vector<NamedGesture> NameGestures(const FrameResult& frame, const std::vector<const ZoneSet*>& zones,
                                                     const ActionMap& actions, const std::vector<Pose>& last_camera_T_model);

// JSON lines: a header line, then one line per gesture, flushed line by line so that a
// stopped run keeps every complete line. "-" is standard output.
class EventLog {
 public:
  // Throws FileError when the file cannot be written.
  EventLog(const std::filesystem::path& file, OutputFrame space);

  void Write(std::int64_t frame_index, double timestamp_s, const std::vector<NamedGesture>& gestures);

  // One gesture as its JSON line (no newline).
  [[nodiscard]] static std::string Line(std::int64_t frame_index, double timestamp_s, const NamedGesture& gesture,
                                        OutputFrame space);

 private:
  OutputFrame space_;
  JsonLinesFile lines_;
};

struct OscParams {
  static constexpr std::string_view kStage = "output.osc";

  float depth_min_m = 0.4F;  // TUIO's z 0 (positions are normalised: x, y over the image, z over this range)
  float depth_max_m = 4.0F;  // TUIO's z 1
  bool tuio = true;          // send the TUIO 2.0 bundle each frame
  bool poses = true;         // send /touchtrack/pose per tracked object each frame

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("depth_min_m", depth_min_m, ParamRange{0.0, 20.0}, "depth of TUIO's normalised z = 0");
    v("depth_max_m", depth_max_m, ParamRange{0.01, 50.0}, "depth of TUIO's normalised z = 1");
    v("tuio", tuio, ParamRange{}, "send a TUIO 2.0 bundle (frm, t3d, p3d, alv) every frame");
    v("poses", poses, ParamRange{}, "send /touchtrack/pose (output space, mm) per tracked object every frame");
  }
};

// OSC over UDP through liblo. Per frame: the TUIO 2.0 bundle (/tuio2/frm, a /tuio2/t3d
// token per tracked object, a /tuio2/p3d pointer per touch, /tuio2/alv), /touchtrack/pose
// per tracked object, then /touchtrack/gesture per gesture and /touchtrack/action per
// action. Sending never waits for a receiver (UDP).
class OscOutput {
 public:
  // `target`: "HOST:PORT" or "PORT" (then 127.0.0.1). Throws Error naming the flag's value
  // when it is not of that form or the address cannot be made.
  OscOutput(const std::string& target, const OscParams& params, OutputFrame space);
  ~OscOutput();
  OscOutput(const OscOutput&) = delete;
  OscOutput& operator=(const OscOutput&) = delete;

  void Send(const FrameResult& frame, const CameraIntrinsics& intrinsics, const std::vector<NamedGesture>& gestures);

  [[nodiscard]] std::size_t n_send_errors() const { return n_send_errors_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t n_send_errors_ = 0;
};

}  // namespace touchtrack
