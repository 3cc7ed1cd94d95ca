// `touchtrack track --model M [--model M2 …] --input SRC [--plane …] [--zones Z …] [--out FILE]
// [--tum FILE] [--bop-csv FILE] [--events FILE] [--osc HOST:PORT] [--actions MAP]`: follows the
// objects through a recorded sequence, a simulated scene read as one (sim:// --sim-unpaced) or
// a live source (pipeline/pipeline.h): per frame and object the pose, state and quality, and
// on objects given zones the touch and its events, as JSON lines;
// the gestures (with their actions) as JSON lines and OSC (output/event_output.h). Ctrl-C
// stops it with every output complete up to the last frame.
#include <unistd.h>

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

#include "touchtrack/color_option.h"
#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/atomic_file.h"
#include "touchtrack/io/frame_prefetcher.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/io/trajectory.h"
#include "touchtrack/io/zone_file.h"
#include "touchtrack/live_source.h"
#include "touchtrack/live_viewer.h"
#include "touchtrack/output/event_output.h"
#include "touchtrack/output/json_lines.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/object_options.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/scene/output_space.h"
#include "touchtrack/stop_signal.h"
#include "touchtrack/web/viewer_server.h"

namespace touchtrack::app {
namespace {

struct Options {
  std::vector<std::string> models;
  std::string input;
  std::string plane = "auto";
  std::string out;
  std::string tum;
  std::string bop_csv;
  std::string space = "thesis";
  std::string init = "detect";
  std::string tracker = "default";
  std::vector<std::string> zones;  // one per --model, in order
  std::vector<std::string> colors;  // likewise
  std::string touch = "default";
  std::string events;   // gestures as JSON lines ("-": standard output)
  std::string osc;      // HOST:PORT
  std::string actions;  // action map
  std::optional<int> scene_id;
  CacheOptions cache;
  std::vector<std::string> settings;
  std::string serve;        // [HOST:]PORT of the web viewer
  bool no_wait = false;     // with --serve: search for the objects at once, not after Track
  std::optional<std::string> calibration;  // live cameras
  std::vector<std::string> sim_settings;   // sim:// scenario settings
  std::optional<int> sim_scene;            // sim:// scene id (1, 2, …)
  bool sim_unpaced = false;                // sim:// read as a recorded sequence
  bool overwrite = false;                  // replace existing --out, --events, --tum, --bop-csv files
};

#ifndef TOUCHTRACK_WEB_DIR
#define TOUCHTRACK_WEB_DIR ""
#endif

// With several objects, object `name`'s own file beside `path`: "poses.txt" → "poses.mug.txt".
std::filesystem::path PerObjectPath(const std::filesystem::path& path, const std::string& name, std::size_t n_objects) {
  if (n_objects == 1) return path;
  return path.parent_path() / (path.stem().string() + "." + name + path.extension().string());
}

// A track's outputs may be the only record of a live session: each must be a new file (unless
// --overwrite), and no two name the same one. Checked before the input is opened (a camera can take
// seconds to start).
void CheckOutputs(const Options& o, const std::vector<ModelArgument>& models) {
  std::vector<std::pair<std::string, std::filesystem::path>> outputs;
  if (!o.out.empty() && o.out != "-") outputs.emplace_back("--out", o.out);
  if (!o.events.empty() && o.events != "-") outputs.emplace_back("--events", o.events);
  if (!o.tum.empty()) {
    for (const ModelArgument& model : models) outputs.emplace_back("--tum", PerObjectPath(o.tum, model.name, models.size()));
  }
  if (!o.bop_csv.empty()) outputs.emplace_back("--bop-csv", o.bop_csv);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, path] = outputs[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (std::filesystem::absolute(outputs[j].second).lexically_normal() == std::filesystem::absolute(path).lexically_normal()) {
        throw FileError(path, std::string("is given to both ") + outputs[j].first + " and " + flag + "; expected a file for each");
      }
    }
    std::error_code error;
    if (!o.overwrite && std::filesystem::exists(path, error)) {
      throw FileError(path, std::string("(") + flag + ") exists; expected a new file (nothing is overwritten; --overwrite replaces it)");
    }
  }
}

// A model-frame point as [x, y, z] mm, and the same point in the output space.
nlohmann::json ModelMm(const Eigen::Vector3f& p_model_m) {
  return {1000.0F * p_model_m.x(), 1000.0F * p_model_m.y(), 1000.0F * p_model_m.z()};
}
nlohmann::json OutputMm(const Pose& camera_T_model, const Eigen::Vector3f& p_model_m, OutputFrame space) {
  const Eigen::Vector3f p = CameraToOutputMm(camera_T_model * p_model_m, space);
  return {p.x(), p.y(), p.z()};
}

// The object's touch this frame (docs/formats.md).
nlohmann::json TouchJson(const TouchResult& touch, const ZoneSet& zones, const TrackResult& track, OutputFrame space) {
  const Zone* zone = zones.Find(touch.zone_id);
  nlohmann::json entry = {{"touching", touch.touching},
                          {"contact", touch.contact},
                          {"finger_found", touch.finger_found},
                          {"zone_id", touch.zone_id},
                          {"zone", zone != nullptr ? nlohmann::json(zone->name) : nlohmann::json(nullptr)},
                          {"contact_model_mm", nullptr},
                          {"contact_mm", nullptr}};
  if (touch.contact_model_m && track.valid) {
    entry["contact_model_mm"] = ModelMm(*touch.contact_model_m);
    entry["contact_mm"] = OutputMm(track.camera_T_model, *touch.contact_model_m, space);
  }
  if (touch.finger_found) {
    entry["gap_mm"] = 1000.0F * touch.gap_m;
    const Eigen::Vector3f tip = CameraToOutputMm(touch.fingertip_camera_m, space);
    entry["fingertip_mm"] = {tip.x(), tip.y(), tip.z()};
  }
  if (!touch.valid && !touch.problem.empty()) entry["reason"] = touch.problem;
  entry["time_ms"] = 1000.0 * touch.time_s;
  return entry;
}

// The touch events of one object, appended to `events`.
void AppendTouchEvents(const ObjectTrack& object, const ZoneSet& zones, const Pose& camera_T_model, OutputFrame space,
                       nlohmann::json& events) {
  for (const TouchEvent& event : object.touch_events) {
    const Zone* zone = zones.Find(event.zone_id);
    events.push_back({{"type", TouchEventTypeName(event.type)},
                      {"object", object.id},
                      {"zone_id", event.zone_id},
                      {"zone", zone != nullptr ? nlohmann::json(zone->name) : nlohmann::json(nullptr)},
                      {"contact_model_mm", ModelMm(event.contact_model_m)},
                      {"contact_mm", OutputMm(camera_T_model, event.contact_model_m, space)},
                      {"timestamp_s", event.timestamp_s},
                      {"duration_s", event.duration_s}});
  }
}

// One JSON line: the frame, then per object its state and (when valid) pose and quality,
// its touch when it has zones, and the frame's touch events.
nlohmann::json FrameResultJson(const FrameResult& result, const std::vector<ZoneSet>& zones,
                               const std::vector<Pose>& last_camera_T_model, OutputFrame space) {
  nlohmann::json objects = nlohmann::json::array();
  nlohmann::json events = nlohmann::json::array();
  for (const ObjectTrack& object : result.objects) {
    const TrackResult& t = object.track;
    nlohmann::json entry = {{"id", object.id},
                            {"model", object.name},
                            {"state", TrackStateName(t.state)},
                            {"valid", t.valid},
                            {"detected", t.detected}};
    if (t.valid) {
      entry.update(PoseJson(t.camera_T_model, space));
      entry["quality"] = t.quality;
      entry["rms_mm"] = 1000.0F * t.rms_m;
      entry["n_occluded"] = t.n_occluded;
      entry["ambiguous"] = t.ambiguous;
      entry["turned"] = t.turned;
      entry["jumped"] = t.jumped;
    }
    entry["time_ms"] = 1000.0 * t.time_s;
    const auto index = static_cast<std::size_t>(object.id - 1);
    if (object.touch) entry["touch"] = TouchJson(*object.touch, zones[index], t, space);
    // A touch_up after the object was lost: its contact where the object was last seen.
    AppendTouchEvents(object, zones[index], last_camera_T_model[index], space, events);
    objects.push_back(std::move(entry));
  }
  return {{"frame", result.frame_index},
          {"timestamp_s", result.timestamp_s},
          {"space", OutputFrameName(space)},
          {"objects", std::move(objects)},
          {"events", std::move(events)},
          {"timings_ms", {{"ground_plane", 1000.0 * result.timings.ground_plane_s},
                          {"track", 1000.0 * result.timings.track_s},
                          {"touch", 1000.0 * result.timings.touch_s},
                          {"interpret", 1000.0 * result.timings.interpret_s},
                          {"total", 1000.0 * result.timings.total_s}}}};
}

// The page's commands at the start of a frame: a plane, parameters, a fresh pipeline (which
// detects again). True when the pipeline was replaced.
bool ApplyViewerActions(const ViewerActions& actions, const std::vector<PipelineObject>& objects, PipelineParams& params,
                        std::unique_ptr<Pipeline>& pipeline) {
  if (actions.plane) {
    params.ground_camera = *actions.plane;
    pipeline->set_ground_camera(params.ground_camera);
  }
  if (!actions.settings.empty()) ApplyPageSettings(params, actions.settings, "set_params");
  if (!actions.restart) return false;
  pipeline = std::make_unique<Pipeline>(objects, params);
  return true;
}

// What a sim:// scenario is built from: its --sim-set, and the tracked models as its objects
// when it takes objects (touch-study has its own mug, which --model tracks).
ScenarioOptions SimScenarioOptions(const Options& o) {
  return {SimulatedScenarioTakesObjects(o.input) ? o.models : std::vector<std::string>{}, o.sim_settings};
}

void Run(const Options& o) {
  PipelineParams params;
  PrepareParams prepare;
  PlaneFromPixelsParams pixel_params;
  OscParams osc_params;
  ApplyStageSettings(o.settings, "--set", params.tracker, params.icp, params.thesis, params.detect, params.ground, prepare,
                     pixel_params, params.touch, params.touch_thesis, params.touch_events, params.gestures, osc_params);
  params.tracker_kind = ParseTrackerKind(o.tracker, "--tracker");
  params.touch_kind = ParseTouchKind(o.touch, "--touch");
  for (const auto& [flag, values] : {std::pair{"--zones", &o.zones}, std::pair{"--color", &o.colors}}) {
    if (values->size() > o.models.size()) {
      throw Error(std::string(flag) + ": given " + std::to_string(values->size()) + " times for " +
                  std::to_string(o.models.size()) + " models; expected at most once per --model, in the same order");
    }
  }
  const PlaneChoice plane = ParsePlane(o.plane);
  params.fit_ground_plane = plane.kind == PlaneChoice::Kind::kAuto;
  const OutputFrame space = ParseOutputFrame(o.space, "--space");
  if (o.init != "detect" && o.init != "truth") {
    throw Error("--init: '" + o.init + "' is not a start; expected detect (find the objects) or truth (the sequence's ground truth)");
  }

  std::vector<ModelArgument> models;
  for (const std::string& name : o.models) models.push_back(LoadModelArgument(name));
  CheckOutputs(o, models);

  // A sequence on disk or simulated (read ahead by a FramePrefetcher), or a live source (its newest frame).
  const bool simulated = IsSimulatedUri(o.input);
  if (!simulated) {
    for (const auto& [flag, given] : {std::pair{"--sim-scene", o.sim_scene.has_value()}, std::pair{"--sim-unpaced", o.sim_unpaced},
                                      std::pair{"--sim-set", !o.sim_settings.empty()}}) {
      if (given) throw Error(std::string(flag) + ": only for a simulated --input sim://SCENARIO, not '" + o.input + "'");
    }
  }
  std::unique_ptr<SequenceReader> reader;
  std::unique_ptr<LatestFrameSource> live;
  if (IsLiveSourceUri(o.input) && !o.sim_unpaced) {
    const std::string expected = simulated ? "expected a sequence folder, or --sim-unpaced (the scene as a recorded sequence)"
                                           : "expected a sequence folder";
    if (o.init == "truth") throw Error("--init truth: a live source (" + o.input + ") has no ground truth; " + expected);
    if (params.tracker_kind == TrackerKind::kTruth) {
      throw Error("--tracker truth: a live source (" + o.input + ") has no ground truth; " + expected);
    }
    live = std::make_unique<LatestFrameSource>(OpenLiveSource(o.input, o.calibration, SimScenarioOptions(o), o.sim_scene.value_or(1)));
  } else if (simulated) {
    reader = OpenSimulatedSequence(o.input, SimScenarioOptions(o), o.sim_scene.value_or(1));
  } else {
    reader = OpenSequence(o.input);
  }
  JsonLinesFile json_out(o.out, JsonLinesFile::IfUnwritten::kRemove);  // standard output without --out
  std::vector<PreparedModel> prepared;
  prepared.reserve(o.models.size());  // the pipeline points into it
  std::vector<PipelineObject> objects;
  for (const ModelArgument& model : models) prepared.push_back(PrepareModel(model, prepare, o.cache));
  std::vector<ZoneSet> zones(models.size());
  for (std::size_t i = 0; i < o.zones.size(); ++i) zones[i] = LoadZones(o.zones[i], models[i].mesh);
  for (std::size_t i = 0; i < models.size(); ++i) {
    const std::optional<Rgb8> color = i < o.colors.size() ? ParseColor(o.colors[i], "--color") : models[i].color;
    if (i < o.zones.size() && params.touch_kind == TouchKind::kThesis && !color) {
      throw Error("--touch thesis: the thesis segments the hand by the object's solid colour; give " + models[i].name +
                  "'s with --color R,G,B");
    }
    objects.push_back({&prepared[i], models[i].name, &models[i].mesh, i < o.zones.size() ? &zones[i] : nullptr, color});
  }
  auto pipeline = std::make_unique<Pipeline>(objects, params);
  std::vector<Pose> last_camera_T_model(objects.size(), Pose::Identity());
  std::vector<const ZoneSet*> object_zones;
  for (const PipelineObject& object : objects) object_zones.push_back(object.zones);
  const ActionMap actions = o.actions.empty() ? ActionMap() : ActionMap::Read(o.actions);
  std::optional<EventLog> event_log;
  if (!o.events.empty()) event_log.emplace(o.events, space);
  std::optional<OscOutput> osc;
  if (!o.osc.empty()) osc.emplace(o.osc, osc_params, space);
  const auto emit = [&](const FrameResult& result, const CameraIntrinsics& intrinsics) {
    const std::vector<NamedGesture> gestures = NameGestures(result, object_zones, actions, last_camera_T_model);
    if (event_log) event_log->Write(result.frame_index, result.timestamp_s, gestures);
    if (osc) osc->Send(result, intrinsics, gestures);
  };

  std::optional<LiveViewer> viewer;
  if (!o.serve.empty()) {
    ViewerServerParams server = ParseServeAddress(o.serve, "--serve");
    server.web_dir = FindWebDir(TOUCHTRACK_WEB_DIR);
    std::vector<ViewerObject> shown;
    for (std::size_t i = 0; i < objects.size(); ++i) shown.push_back({static_cast<int>(i) + 1, objects[i].name, objects[i].mesh, objects[i].zones});
    viewer.emplace(server, shown, params, !o.no_wait && o.init != "truth", space);
  }
  const int scene_id = o.scene_id.value_or(reader ? TrailingNumber(reader->info().path.filename().string(), 0) : 0);
  std::string csv = kBopResultsHeader;
  std::vector<std::vector<TumPose>> trajectories(objects.size());
  std::vector<std::size_t> n_tracking(objects.size(), 0);
  std::vector<double> frame_ms;
  const bool progress = isatty(STDERR_FILENO) != 0 && !o.out.empty();
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;

  const std::size_t n_frames = reader ? reader->size() : SIZE_MAX;
  // Read before the prefetcher owns the reader.
  // The ground truth of the first frame (--init truth) or of every frame by its time (--tracker truth).
  std::map<double, std::vector<GroundTruthPose>> truth_at_time_s;
  if (reader && (o.init == "truth" || params.tracker_kind == TrackerKind::kTruth)) {
    const std::size_t n_truth = params.tracker_kind == TrackerKind::kTruth ? n_frames : std::min<std::size_t>(n_frames, 1);
    for (std::size_t i = 0; i < n_truth; ++i) truth_at_time_s[reader->TimestampS(i)] = reader->ObjectGroundTruth(i);
  }
  // Starts (or, for --tracker truth, sets) each object's pose from its ground truth at that
  // time: the object whose obj_id is its model's trailing number (obj_000002.ply: 2), else its place.
  const auto start_from_truth = [&](const RgbdFrame& frame, bool required) {
    const auto at = truth_at_time_s.find(frame.timestamp_s);
    const std::vector<GroundTruthPose> none;
    const std::vector<GroundTruthPose>& truth = at == truth_at_time_s.end() ? none : at->second;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const int obj_id = TrailingNumber(models[i].name, static_cast<int>(i) + 1);
      const auto found = std::find_if(truth.begin(), truth.end(), [obj_id](const GroundTruthPose& t) { return t.obj_id == obj_id; });
      if (found != truth.end()) {
        pipeline->StartTracking(static_cast<int>(i) + 1, found->camera_T_model, frame.timestamp_s);
      } else if (required) {
        throw FileError(o.input, "has no ground truth of obj_id " + std::to_string(obj_id) + " in its first frame for " +
                                     (params.tracker_kind == TrackerKind::kTruth ? "--tracker truth" : "--init truth"));
      }
    }
  };
  double last_timestamp_s = 0.0;
  std::int64_t last_frame_index = 0;
  CameraIntrinsics last_intrinsics;
  std::size_t n_done = 0;
  const StopSignal stop;
  std::optional<FramePrefetcher> prefetched;  // decodes the next frames on a background thread
  if (reader) prefetched.emplace(*reader);
  for (std::size_t position = 0; position < n_frames && !stop.requested(); ++position) {
    const std::optional<RgbdFrame> next = prefetched ? prefetched->Next() : live->Next();
    if (prefetched) {
      for (const SkippedFrame& skipped : prefetched->TakeSkipped()) json_out.Write(SkippedFrameJsonLine(skipped));
    }
    if (!next) break;
    const RgbdFrame& frame = *next;
    if (viewer && ApplyViewerActions(viewer->TakeActions(), objects, params, pipeline)) {
      last_camera_T_model.assign(objects.size(), Pose::Identity());
    }
    if (viewer && viewer->waiting()) {  // the thesis' workflow: the scene is shown until Track
      viewer->Publish(frame, nullptr, object_zones, params.ground_camera, "clicked");
      continue;
    }
    if (params.tracker_kind == TrackerKind::kTruth || (position == 0 && o.init == "truth")) {
      start_from_truth(frame, /*required=*/n_done == 0);
    }
    if (plane.kind == PlaneChoice::Kind::kPixels && position == 0) {
      params.ground_camera = PlaneFromPixels(frame, plane.pixels, pixel_params);
      pipeline->set_ground_camera(params.ground_camera);
    }
    const FrameResult result = pipeline->Process(frame);
    frame_ms.push_back(1000.0 * result.timings.total_s);
    for (const ObjectTrack& object : result.objects) {
      if (object.track.valid) last_camera_T_model[static_cast<std::size_t>(object.id - 1)] = object.track.camera_T_model;
    }
    json_out.Write(FrameResultJson(result, zones, last_camera_T_model, space).dump());
    emit(result, frame.intrinsics);
    if (viewer) {
      viewer->Publish(frame, &result, object_zones, result.has_ground_plane ? std::optional<Plane>(result.ground_camera) : params.ground_camera,
                      params.ground_camera ? "clicked" : "fitted");
    }
    last_timestamp_s = frame.timestamp_s;
    last_frame_index = frame.frame_index;
    last_intrinsics = frame.intrinsics;
    ++n_done;
    for (std::size_t i = 0; i < result.objects.size(); ++i) {
      const TrackResult& track = result.objects[i].track;
      n_tracking[i] += track.state == TrackState::kTracking ? 1U : 0U;
      if (!track.valid) continue;
      trajectories[i].push_back(TumPose::FromPose(frame.timestamp_s, track.camera_T_model));
      const int obj_id = TrailingNumber(models[i].name, static_cast<int>(i) + 1);
      csv += BopResultLine(scene_id, frame.frame_index, obj_id, track.quality, track.camera_T_model, result.timings.total_s);
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress && (now - last_progress > std::chrono::milliseconds(500) || position + 1 == n_frames)) {
      last_progress = now;
      const double seconds = std::chrono::duration<double>(now - start).count();
      std::fprintf(stderr, "\rframe %zu/%zu  %.1f fps  %s   ", position + 1, reader ? n_frames : position + 1,
                   static_cast<double>(position + 1) / std::max(seconds, 1e-9),
                   std::string(TrackStateName(result.objects.front().track.state)).c_str());
    }
  }
  if (progress) std::fputc('\n', stderr);
  if (n_frames == 0) throw FileError(o.input, "has no frames");
  if (viewer && !stop.requested()) {
    std::fprintf(stderr, "touchtrack: the input has ended; the viewer stays up until Ctrl-C\n");
    while (!stop.requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (viewer) viewer->PrintSummary();
  if (stop.requested() && reader) std::fprintf(stderr, "touchtrack: stopped after %zu of %zu frames; the outputs hold them all\n", n_done, n_frames);
  if (stop.requested() && !reader) std::fprintf(stderr, "touchtrack: stopped after %zu frames; the outputs hold them all\n", n_done);
  // Touches still held when the sequence ends get their touch_up, in a line of their own.
  const std::vector<ObjectTrack> finished = pipeline->FinishTouches(last_timestamp_s);
  if (!finished.empty()) {
    nlohmann::json events = nlohmann::json::array();
    for (const ObjectTrack& object : finished) {
      const auto index = static_cast<std::size_t>(object.id - 1);
      AppendTouchEvents(object, zones[index], last_camera_T_model[index], space, events);
    }
    json_out.Write(nlohmann::json{{"end_of_sequence", true}, {"timestamp_s", last_timestamp_s}, {"events", std::move(events)}}
                   .dump());
    FrameResult end;
    end.frame_index = last_frame_index;
    end.timestamp_s = last_timestamp_s;
    end.objects = finished;
    emit(end, last_intrinsics);
  }

  if (!o.tum.empty()) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      WriteTumTrajectory(PerObjectPath(o.tum, objects[i].name, objects.size()), trajectories[i],
                         "touchtrack track: camera_T_model of " + objects[i].name + " (camera frame, metres)");
    }
  }
  if (!o.bop_csv.empty()) WriteFileAtomically(o.bop_csv, csv, FileSync::kToDisk);
  std::sort(frame_ms.begin(), frame_ms.end());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "tracked %zu frames in %.1f s (%.1f fps with reading; median %.1f ms a frame)", n_done, seconds,
               static_cast<double>(n_done) / std::max(seconds, 1e-9), frame_ms.empty() ? 0.0 : frame_ms[frame_ms.size() / 2]);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::fprintf(stderr, "%s %s tracking in %zu", i == 0 ? ";" : ",", objects[i].name.c_str(), n_tracking[i]);
  }
  std::fprintf(stderr, " of %zu frames\n", n_done);
  if (osc && osc->n_send_errors() > 0) std::fprintf(stderr, "touchtrack: --osc: %zu messages could not be sent\n", osc->n_send_errors());
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* track = app.add_subcommand("track", "Follow objects through a sequence: pose, state and quality per frame");
  track->add_option("--model", o->models, "mug, duck or a model file; repeat for several objects (ids 1, 2, …)")->required();
  track->add_option("--input", o->input,
                    "a BOP scene folder, a TUM sequence folder, or a live source: openni2://[DEVICE], freenect://[INDEX], "
                    "sim://SCENARIO (a simulated camera of --model's objects; with --sim-unpaced a recorded sequence)")
      ->required();
  track->add_option("--serve", o->serve,
                    "serve the web viewer on [HOST:]PORT (default host 127.0.0.1; port 0: any free one, printed): the scene, "
                    "the model at its pose, three clicks for the ground plane, Track, Detect again, parameters");
  track->add_flag("--no-wait", o->no_wait, "with --serve: search for the objects at once instead of waiting for Track");
  track->add_option("--calibration", o->calibration, "live cameras: a camera.json (fx, fy, cx, cy, width, height) replacing the device's intrinsics");
  track->add_option("--sim-set", o->sim_settings, "sim:// only: stage.name=value of the scenario, sim.render or sim.kinect");
  track->add_option("--sim-scene", o->sim_scene,
                    "sim:// only: the scene to play, by its number (test/NNNNNN of touchtrack simulate with the same --set; default 1)");
  track->add_flag("--sim-unpaced", o->sim_unpaced,
                  "sim:// only: read the scene as a recorded sequence instead of a live camera: every frame in order, as fast "
                  "as it is tracked, none dropped, with ground truth (--tracker truth, --init truth); the frames simulate writes");
  track->add_option("--plane", o->plane, "the ground plane: auto (fitted), none, or three pixels of the first frame x1,y1,x2,y2,x3,y3")
      ->default_str("auto");
  track->add_option("--out", o->out, "write the JSON lines to this file (default: standard output)");
  track->add_option("--tum", o->tum, "write each object's trajectory (TUM: camera_T_model, metres; per object with several)");
  track->add_option("--bop-csv", o->bop_csv, "write every frame's poses in the BOP results format (score = quality)");
  track->add_flag("--overwrite", o->overwrite,
                  "replace the --out, --events, --tum and --bop-csv files if they exist (without it an existing one is an "
                  "error: a live session's output is never lost)");
  track->add_option("--space", o->space, "output space of the JSON poses: thesis or opencv")->default_str("thesis");
  track->add_option("--tracker", o->tracker, "default (ours), thesis (the thesis' crop and point-to-point ICP) or truth (the sequence's ground-truth pose in every frame: touch and gestures measured apart from tracking)")
      ->default_str("default");
  track->add_option("--zones", o->zones,
                    "touch zones (a zone file) of the --model in the same position: touches on it are detected and "
                    "reported as events");
  track->add_option("--color", o->colors,
                    "the solid colour (R,G,B or #rrggbb) of the --model in the same position, for --touch thesis "
                    "(built-in models have theirs)");
  track->add_option("--touch", o->touch, "touch detection with --zones: default (ours) or thesis (colour, hull, fingertip)")
      ->default_str("default");
  track->add_option("--events", o->events,
                    "write the gestures (rotate, tilt, flip, lift, move, point, touch) as JSON lines to this file (-: standard output)");
  track->add_option("--osc", o->osc, "send TUIO 2.0 bundles, poses, gestures and actions as OSC to HOST:PORT (UDP)");
  track->add_option("--actions", o->actions, "an action map (JSON): which gesture on which object is which named action");
  track->add_option("--init", o->init, "detect (find the objects) or truth (start from the first frame's ground truth)")
      ->default_str("detect");
  track->add_option("--scene-id", o->scene_id, "scene_id in --bop-csv (default: the scene folder's number, else 0)");
  AddCacheOptions(*track, o->cache);
  track->add_option("--set", o->settings,
                    "a parameter, stage.name=value, of track.tracker, track.icp, track.thesis, detect, scene.ground_plane, detect.prepare, "
                    "scene.plane_from_pixels, touch, touch.thesis, touch.events, interpret or output.osc (see touchtrack params)");
  track->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
