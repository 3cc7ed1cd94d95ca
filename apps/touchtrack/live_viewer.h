// `track --serve`: the frame loop's side of the web viewer (web/viewer_server.h). It turns
// the page's commands into what the loop applies at the start of a frame (a plane, Track,
// Detect again, parameters) and publishes one snapshot per frame, never waiting for the page.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/web/viewer_server.h"

namespace touchtrack::app {

// What the page asked for since the last frame.
struct ViewerActions {
  std::optional<std::optional<Plane>> plane;  // set (a plane) or cleared (nullopt inside)
  std::vector<std::string> settings;          // "stage.name=value", to apply before restarting
  bool restart = false;                       // a fresh pipeline: detect again (Track, Detect again, parameters)
};

// The parameters the page's form edits, "stage.name" → value as text.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> EditableParams(const PipelineParams& params);
// Applies "stage.name=value" settings to the stages the page may set; throws Error naming `flag`.
void ApplyPageSettings(PipelineParams& params, const std::vector<std::string>& settings, std::string_view flag);

class LiveViewer {
 public:
  // Starts the server and prints its URL as one line on standard error. `waiting`: the
  // tracker waits for Track. `params`: to check the page's settings against and show.
  LiveViewer(const ViewerServerParams& server, const std::vector<ViewerObject>& objects, const PipelineParams& params,
             bool waiting, OutputFrame space);
  ~LiveViewer();
  LiveViewer(const LiveViewer&) = delete;
  LiveViewer& operator=(const LiveViewer&) = delete;

  [[nodiscard]] ViewerActions TakeActions();
  // Whether the loop is waiting for Track (it only shows the scene then).
  [[nodiscard]] bool waiting() const { return waiting_; }
  // This frame's snapshot; `result` null while waiting. `plane`/`plane_source`: the plane in use.
  void Publish(const RgbdFrame& frame, const FrameResult* result, const std::vector<const ZoneSet*>& zones,
               const std::optional<Plane>& plane, const std::string& plane_source);
  // One line on standard error: updates published, sent, dropped, the publishing cost.
  void PrintSummary() const;

 private:
  ViewerServer server_;
  bool waiting_;
  OutputFrame space_;
  std::string message_;
  double fps_ = 0.0;
  double mean_frame_s_ = 0.0;
  std::optional<std::chrono::steady_clock::time_point> last_frame_;
  double publish_total_us_ = 0.0;
  double publish_max_us_ = 0.0;
  std::size_t n_published_ = 0;
  std::size_t bytes_total_ = 0;
};

}  // namespace touchtrack::app
