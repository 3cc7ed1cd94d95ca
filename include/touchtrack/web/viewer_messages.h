// What the web viewer sends and receives (docs/viewer.md): the model's mesh with per-vertex
// zones (fetched once), a snapshot per frame (pose in the output space and camera_T_model,
// tracker state, fps, per-stage latency, touch, ground plane, a decimated point cloud), and
// the page's commands. JSON text in and out; nlohmann-json stays inside src/web.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/core/zones.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/scene/output_space.h"

namespace touchtrack {

// --- Commands from the page ---------------------------------------------------------------

enum class ViewerCommandType {
  kSetPlane,     // the ground plane through three clicked points
  kClearPlane,   // back to the automatic fit (or none)
  kTrack,        // start the initial pose estimation
  kDetectAgain,  // forget the poses and detect again
  kSetParams,    // "stage.name" = value settings (core/params.h), then detect again
};
[[nodiscard]] std::string_view ViewerCommandName(ViewerCommandType type);

struct ViewerCommand {
  ViewerCommandType type = ViewerCommandType::kTrack;
  std::optional<Plane> plane_camera;                          // kSetPlane
  std::array<Eigen::Vector3f, 3> points_camera_m{};           // kSetPlane: the clicked points
  std::vector<std::pair<std::string, std::string>> settings;  // kSetParams: "stage.name", value
};

// The plane through three camera-frame points, oriented towards the camera (d < 0). Throws
// Error when they are not finite, coincide or are (nearly) collinear (smallest angle of the
// triangle below min_angle_deg).
[[nodiscard]] Plane PlaneFromPoints(const std::array<Eigen::Vector3f, 3>& points_camera_m, float min_angle_deg = 2.0F);

// {"type": "set_plane", "points_camera_m": [[x,y,z] ×3]} | {"type": "clear_plane"} |
// {"type": "track"} | {"type": "detect_again"} | {"type": "set_params", "settings": {"stage.name": value}}.
// Throws Error with one line naming the field and what was expected.
[[nodiscard]] ViewerCommand ParseViewerCommand(const std::string& body);

// --- The model, once ----------------------------------------------------------------------

struct ViewerObject {
  int id = 0;
  std::string name;
  const Mesh* mesh = nullptr;      // model frame, metres
  const ZoneSet* zones = nullptr;  // may be null
};
// {"objects": [{"id", "name", "vertices_m": [x,y,z,…], "triangles": [i,j,k,…], "vertex_zone": [id|-1,…],
//   "zones": [{"id", "name", "color"}]}]}
[[nodiscard]] std::string ModelJson(const std::vector<ViewerObject>& objects);

// --- A snapshot per frame -----------------------------------------------------------------

struct CloudParams {
  int max_points = 6000;  // the decimated cloud's size at most (a regular pixel grid)
};

struct ViewerSnapshot {
  const RgbdFrame* frame = nullptr;          // the cloud's source; null: no cloud
  const FrameResult* result = nullptr;       // null while waiting for Track
  const std::vector<const ZoneSet*>* zones = nullptr;  // per object, may hold nulls
  std::string state;                         // "waiting for Track", "tracking", "replay", …
  std::optional<Plane> plane_camera;         // the plane in use
  std::string plane_source;                  // "clicked", "fitted", "given" or ""
  double fps = 0.0;                          // the frame loop's rate
  OutputFrame space = OutputFrame::kThesis;
  std::string message;                       // the last command's outcome, for people
};

// One SSE message body (docs/viewer.md): the cloud as base64 little-endian int16 mm (x, y, z,
// camera frame) and, with colour, base64 RGB bytes.
[[nodiscard]] std::string SnapshotJson(const ViewerSnapshot& snapshot, const CloudParams& cloud = {});

}  // namespace touchtrack
