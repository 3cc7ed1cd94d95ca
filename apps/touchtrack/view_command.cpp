// `touchtrack view DIR [--track FILE] [--model M …] [--serve [HOST:]PORT]`: the web viewer
// (docs/viewer.md) on what is on disk. DIR is a recording (a BOP or TUM sequence folder:
// its frames replayed at --rate, over and over, with the poses of a `track --out` JSON lines
// file when given) or a results folder (the JSON files of `eval --json` and `eval-touch
// --json`: the chapter 4 error plots and the chapter 5 contingency tables). Ctrl-C stops.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/io/zone_file.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/stop_signal.h"
#include "touchtrack/web/viewer_server.h"

#ifndef TOUCHTRACK_WEB_DIR
#define TOUCHTRACK_WEB_DIR ""
#endif

namespace touchtrack::app {
namespace {

struct Options {
  std::string dir;
  std::string track;
  std::vector<std::string> models;
  std::vector<std::string> zones;
  std::string serve = "127.0.0.1:0";
  double rate_hz = 30.0;
};

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot be read");
  nlohmann::json json = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) throw FileError(path, "is not JSON");
  return json;
}

// The eval and eval-touch reports in `dir`, by file name; other JSON files are skipped.
nlohmann::json ResultsJson(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json touch = nlohmann::json::array();
  for (const std::filesystem::path& file : files) {
    nlohmann::json report = ReadJsonFile(file);
    const std::string format = report.is_object() ? report.value("format", "") : "";
    if (format == "touchtrack eval") runs.push_back({{"file", file.filename().string()}, {"report", std::move(report)}});
    if (format == "touchtrack eval-touch") touch.push_back({{"file", file.filename().string()}, {"report", std::move(report)}});
  }
  return {{"runs", std::move(runs)}, {"touch", std::move(touch)}};
}

bool IsResultsFolder(const std::filesystem::path& dir) {
  const nlohmann::json results = ResultsJson(dir);
  return !results["runs"].empty() || !results["touch"].empty();
}

// camera_T_model from a pose in an output space (translation_mm, rotation row-major).
Pose PoseFromOutput(const nlohmann::json& entry, OutputFrame space) {
  Eigen::Matrix3f output_R_model;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) output_R_model(r, c) = entry["rotation"][static_cast<std::size_t>(3 * r + c)].get<float>();
  }
  const Eigen::Vector3f t_mm(entry["translation_mm"][0].get<float>(), entry["translation_mm"][1].get<float>(),
                             entry["translation_mm"][2].get<float>());
  const Eigen::Vector3f flip = space == OutputFrame::kThesis ? Eigen::Vector3f(1.0F, -1.0F, -1.0F) : Eigen::Vector3f::Ones();
  Pose camera_T_model = Pose::Identity();
  camera_T_model.linear() = flip.asDiagonal() * output_R_model;
  camera_T_model.translation() = flip.asDiagonal() * (0.001F * t_mm);
  return camera_T_model;
}

// The objects of each frame of a `track --out` file, by frame index.
std::map<std::int64_t, std::vector<ObjectTrack>> ReadTrackLines(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot be read");
  std::map<std::int64_t, std::vector<ObjectTrack>> frames;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const nlohmann::json json = nlohmann::json::parse(line, nullptr, false);
    if (json.is_discarded() || !json.is_object()) throw FileError(path, "line " + std::to_string(number) + " is not a JSON object");
    if (!json.contains("frame") || !json.contains("objects")) continue;  // end_of_sequence
    const OutputFrame space = ParseOutputFrame(json.value("space", "thesis"), "space");
    std::vector<ObjectTrack> objects;
    for (const nlohmann::json& o : json["objects"]) {
      ObjectTrack object;
      object.id = o.value("id", 1);
      object.name = o.value("model", "");
      object.track.valid = o.value("valid", false) && o.contains("rotation") && o.contains("translation_mm");
      object.track.state = o.value("state", "") == "tracking" ? TrackState::kTracking
                           : o.value("state", "") == "lost"   ? TrackState::kLost
                                                              : TrackState::kDetecting;
      object.track.quality = o.value("quality", 0.0F);
      if (object.track.valid) object.track.camera_T_model = PoseFromOutput(o, space);
      objects.push_back(std::move(object));
    }
    frames[json["frame"].get<std::int64_t>()] = std::move(objects);
  }
  return frames;
}

void ServeResults(const Options& o, const ViewerServerParams& server_params) {
  ViewerServer server(server_params);
  server.SetJson("/api/info", nlohmann::json{{"mode", "results"}, {"folder", o.dir}}.dump());
  server.SetJson("/api/results", ResultsJson(o.dir).dump());
  std::fprintf(stderr, "touchtrack: viewer at %s\n", server.url().c_str());
  std::fflush(stderr);
  const StopSignal stop;
  while (!stop.requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

void ServeReplay(const Options& o, const ViewerServerParams& server_params) {
  std::unique_ptr<SequenceReader> reader = OpenSequence(o.dir);
  if (reader->size() == 0) throw FileError(o.dir, "has no frames");
  std::vector<ModelArgument> models;
  for (const std::string& name : o.models) models.push_back(LoadModelArgument(name));
  std::vector<ZoneSet> zones(models.size());
  for (std::size_t i = 0; i < o.zones.size() && i < models.size(); ++i) zones[i] = LoadZones(o.zones[i], models[i].mesh);
  std::vector<ViewerObject> shown;
  std::vector<const ZoneSet*> object_zones;
  for (std::size_t i = 0; i < models.size(); ++i) {
    shown.push_back({static_cast<int>(i) + 1, models[i].name, &models[i].mesh, i < o.zones.size() ? &zones[i] : nullptr});
    object_zones.push_back(shown.back().zones);
  }
  const std::map<std::int64_t, std::vector<ObjectTrack>> tracks =
      o.track.empty() ? std::map<std::int64_t, std::vector<ObjectTrack>>{} : ReadTrackLines(o.track);

  ViewerServer server(server_params);
  server.SetJson("/api/model", ModelJson(shown));
  server.SetJson("/api/info", nlohmann::json{{"mode", "replay"}, {"folder", o.dir}, {"n_frames", reader->size()}}.dump());
  std::fprintf(stderr, "touchtrack: viewer at %s\n", server.url().c_str());
  std::fflush(stderr);
  const StopSignal stop;
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  auto next = std::chrono::steady_clock::now();
  std::size_t n_unreadable_in_a_row = 0;
  for (std::size_t position = 0; !stop.requested(); position = (position + 1) % reader->size()) {
    (void)server.DrainCommands();  // a recording is not steered
    RgbdFrame frame;
    try {
      frame = reader->ReadFrame(position);
    } catch (const FrameReadError& error) {
      if (++n_unreadable_in_a_row >= reader->size()) throw;  // not one frame of the recording can be read
      WarnSkippedFrame(MakeSkippedFrame(*reader, position, error));
      continue;
    }
    n_unreadable_in_a_row = 0;
    FrameResult result;
    result.frame_index = frame.frame_index;
    result.timestamp_s = frame.timestamp_s;
    const auto found = tracks.find(frame.frame_index);
    if (found != tracks.end()) result.objects = found->second;
    ViewerSnapshot snapshot;
    snapshot.frame = &frame;
    snapshot.result = &result;
    snapshot.zones = &object_zones;
    snapshot.state = "replay";
    snapshot.fps = o.rate_hz;
    snapshot.message = "frame " + std::to_string(position + 1) + " of " + std::to_string(reader->size());
    server.Publish(SnapshotJson(snapshot));
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
}

}  // namespace

void AddViewCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* view = app.add_subcommand("view", "Serve the web viewer on a recording (replayed, with track poses) or eval results");
  view->add_option("dir", o->dir, "a BOP or TUM sequence folder, or a folder of eval / eval-touch JSON files")->required();
  view->add_option("--track", o->track, "a recording: the poses of this track --out file (JSON lines)");
  view->add_option("--model", o->models, "a recording: mug, duck or a model file, drawn at the --track poses (ids 1, 2, …)");
  view->add_option("--zones", o->zones, "a recording: the zone file of the --model in the same position");
  view->add_option("--serve", o->serve, "[HOST:]PORT to serve on (port 0: any free one, printed)")->default_str("127.0.0.1:0");
  view->add_option("--rate", o->rate_hz, "a recording: frames per second of the replay")->default_str("30")->check(CLI::Range(0.1, 240.0));
  view->callback([o] {
    ViewerServerParams server = ParseServeAddress(o->serve, "--serve");
    server.web_dir = FindWebDir(TOUCHTRACK_WEB_DIR);
    if (!std::filesystem::is_directory(o->dir)) throw FileError(o->dir, "is not a folder; expected a sequence or a results folder");
    if (IsResultsFolder(o->dir)) {
      ServeResults(*o, server);
    } else {
      ServeReplay(*o, server);
    }
  });
}

}  // namespace touchtrack::app
