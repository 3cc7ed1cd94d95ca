#include "touchtrack/live_viewer.h"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "touchtrack/param_settings.h"

namespace touchtrack::app {
namespace {

template <typename Params>
void AddParams(const Params& params, std::initializer_list<std::string_view> names,
               std::vector<std::pair<std::string, std::string>>& out) {
  for (const ParamInfo& info : DescribeParams(params)) {
    if (std::find(names.begin(), names.end(), info.name) != names.end()) out.emplace_back(info.stage + "." + info.name, info.default_value);
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> EditableParams(const PipelineParams& params) {
  std::vector<std::pair<std::string, std::string>> out;
  AddParams(params.detect, {"max_occlusion", "max_iterations"}, out);
  AddParams(params.icp, {"max_distance_m", "max_iterations"}, out);
  AddParams(params.touch, {"enter_gap_m", "leave_gap_m"}, out);
  return out;
}

void ApplyPageSettings(PipelineParams& p, const std::vector<std::string>& settings, std::string_view flag) {
  ApplyStageSettings(settings, flag, p.tracker, p.icp, p.thesis, p.detect, p.ground, p.touch, p.touch_thesis, p.touch_events,
                     p.gestures);
}

LiveViewer::LiveViewer(const ViewerServerParams& server, const std::vector<ViewerObject>& objects, const PipelineParams& params,
                       bool waiting, OutputFrame space)
    : server_(server), waiting_(waiting), space_(space) {
  server_.SetJson("/api/model", ModelJson(objects));
  nlohmann::json editable = nlohmann::json::object();
  for (const auto& [key, value] : EditableParams(params)) editable[key] = value;
  server_.SetJson("/api/info", nlohmann::json{{"mode", "live"}, {"space", OutputFrameName(space)}, {"params", editable}}.dump());
  server_.SetCommandCheck([params](const ViewerCommand& command) {
    if (command.type != ViewerCommandType::kSetParams) return;
    std::vector<std::string> settings;
    for (const auto& [key, value] : command.settings) settings.push_back(key + "=" + value);
    PipelineParams copy = params;
    ApplyPageSettings(copy, settings, "set_params");
  });
  std::fprintf(stderr, "touchtrack: viewer at %s\n", server_.url().c_str());
  std::fflush(stderr);
}

LiveViewer::~LiveViewer() = default;

ViewerActions LiveViewer::TakeActions() {
  ViewerActions actions;
  for (ViewerCommand& command : server_.DrainCommands()) {
    switch (command.type) {
      case ViewerCommandType::kSetPlane:
        actions.plane = command.plane_camera;
        message_ = "ground plane set from three points";
        break;
      case ViewerCommandType::kClearPlane:
        actions.plane = std::optional<Plane>();
        message_ = "ground plane cleared";
        break;
      case ViewerCommandType::kTrack:
      case ViewerCommandType::kDetectAgain:
        actions.restart = true;
        waiting_ = false;
        message_ = command.type == ViewerCommandType::kTrack ? "tracking started" : "detecting again";
        break;
      case ViewerCommandType::kSetParams:
        for (const auto& [key, value] : command.settings) actions.settings.push_back(key + "=" + value);
        actions.restart = !waiting_;
        message_ = "parameters set";
        break;
    }
  }
  return actions;
}

void LiveViewer::Publish(const RgbdFrame& frame, const FrameResult* result, const std::vector<const ZoneSet*>& zones,
                         const std::optional<Plane>& plane, const std::string& plane_source) {
  const auto start = std::chrono::steady_clock::now();
  if (last_frame_) {
    const double dt_s = std::chrono::duration<double>(start - *last_frame_).count();
    mean_frame_s_ = mean_frame_s_ == 0.0 ? dt_s : 0.9 * mean_frame_s_ + 0.1 * dt_s;  // smooth the interval, not its inverse
    fps_ = mean_frame_s_ > 0.0 ? 1.0 / mean_frame_s_ : 0.0;
  }
  last_frame_ = start;
  ViewerSnapshot snapshot;
  snapshot.frame = &frame;
  snapshot.result = result;
  snapshot.zones = &zones;
  snapshot.state = waiting_ ? "waiting for Track"
                            : (result != nullptr && !result->objects.empty() ? std::string(TrackStateName(result->objects.front().track.state))
                                                                              : std::string("detecting"));
  snapshot.plane_camera = plane;
  snapshot.plane_source = plane ? plane_source : "";
  snapshot.fps = fps_;
  snapshot.space = space_;
  snapshot.message = message_;
  std::string json = SnapshotJson(snapshot);
  bytes_total_ += json.size();
  server_.Publish(std::move(json));
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  publish_total_us_ += us;
  publish_max_us_ = std::max(publish_max_us_, us);
  ++n_published_;
}

void LiveViewer::PrintSummary() const {
  const ViewerStreamStats s = server_.stats();
  const double n = static_cast<double>(std::max<std::size_t>(n_published_, 1));
  std::fprintf(stderr,
               "touchtrack: viewer: %zu updates published (%.0f µs mean, %.0f µs max to build and publish, %.1f kB mean), "
               "%llu sent, %llu dropped, %llu commands\n",
               n_published_, publish_total_us_ / n, publish_max_us_, static_cast<double>(bytes_total_) / n / 1000.0,
               static_cast<unsigned long long>(s.n_sent), static_cast<unsigned long long>(s.n_dropped),
               static_cast<unsigned long long>(s.n_commands));
}

}  // namespace touchtrack::app
