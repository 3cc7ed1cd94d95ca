// `touchtrack track --model M [--model M2 …] --input SRC [--plane …] [--out FILE] [--tum FILE]
// [--bop-csv FILE]`: follows the objects through a recorded sequence (pipeline/pipeline.h):
// per frame and object the pose, state and quality as JSON lines.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/atomic_file.h"
#include "touchtrack/io/frame_prefetcher.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/io/trajectory.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/object_options.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/scene/output_space.h"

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
  std::optional<int> scene_id;
  CacheOptions cache;
  std::vector<std::string> settings;
};

// With several objects, object `name`'s own file beside `path`: "poses.txt" → "poses.mug.txt".
std::filesystem::path PerObjectPath(const std::filesystem::path& path, const std::string& name, std::size_t n_objects) {
  if (n_objects == 1) return path;
  return path.parent_path() / (path.stem().string() + "." + name + path.extension().string());
}

// One JSON line: the frame, then per object its state and (when valid) pose and quality.
nlohmann::json FrameResultJson(const FrameResult& result, OutputFrame space) {
  nlohmann::json objects = nlohmann::json::array();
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
    }
    entry["time_ms"] = 1000.0 * t.time_s;
    objects.push_back(std::move(entry));
  }
  return {{"frame", result.frame_index},
          {"timestamp_s", result.timestamp_s},
          {"space", OutputFrameName(space)},
          {"objects", std::move(objects)},
          {"timings_ms", {{"ground_plane", 1000.0 * result.timings.ground_plane_s},
                          {"track", 1000.0 * result.timings.track_s},
                          {"total", 1000.0 * result.timings.total_s}}}};
}

void Run(const Options& o) {
  PipelineParams params;
  PrepareParams prepare;
  PlaneFromPixelsParams pixel_params;
  ApplyStageSettings(o.settings, "--set", params.tracker, params.icp, params.thesis, params.detect, params.ground, prepare,
                     pixel_params);
  params.tracker_kind = ParseTrackerKind(o.tracker, "--tracker");
  const PlaneChoice plane = ParsePlane(o.plane);
  params.fit_ground_plane = plane.kind == PlaneChoice::Kind::kAuto;
  const OutputFrame space = ParseOutputFrame(o.space, "--space");
  if (o.init != "detect" && o.init != "truth") {
    throw Error("--init: '" + o.init + "' is not a start; expected detect (find the objects) or truth (the sequence's ground truth)");
  }

  const std::unique_ptr<SequenceReader> reader = OpenSequence(o.input);
  std::vector<ModelArgument> models;
  std::vector<PreparedModel> prepared;
  prepared.reserve(o.models.size());  // the pipeline points into it
  std::vector<PipelineObject> objects;
  for (const std::string& name : o.models) {
    models.push_back(LoadModelArgument(name));
    prepared.push_back(PrepareModel(models.back(), prepare, o.cache));
  }
  for (std::size_t i = 0; i < models.size(); ++i) objects.push_back({&prepared[i], models[i].name});
  Pipeline pipeline(objects, params);

  std::ofstream json_file;
  if (!o.out.empty()) {
    json_file.open(o.out, std::ios::binary | std::ios::trunc);
    if (!json_file) throw FileError(o.out, "cannot be written");
  }
  const int scene_id = o.scene_id.value_or(TrailingNumber(reader->info().path.filename().string(), 0));
  std::string csv = kBopResultsHeader;
  std::vector<std::vector<TumPose>> trajectories(objects.size());
  std::vector<std::size_t> n_tracking(objects.size(), 0);
  std::vector<double> frame_ms;
  const bool progress = isatty(STDERR_FILENO) != 0 && !o.out.empty();
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;

  const std::size_t n_frames = reader->size();
  // Read before the prefetcher owns the reader.
  const std::vector<GroundTruthPose> truth = o.init == "truth" && n_frames > 0 ? reader->ObjectGroundTruth(0)
                                                                               : std::vector<GroundTruthPose>{};
  FramePrefetcher frames(*reader);  // decodes the next frames on a background thread
  for (std::size_t position = 0; position < n_frames; ++position) {
    const std::optional<RgbdFrame> next = frames.Next();
    if (!next) break;
    const RgbdFrame& frame = *next;
    if (position == 0 && o.init == "truth") {
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const int obj_id = TrailingNumber(models[i].name, static_cast<int>(i) + 1);
        const auto found = std::find_if(truth.begin(), truth.end(), [obj_id](const GroundTruthPose& t) { return t.obj_id == obj_id; });
        if (found == truth.end()) {
          throw FileError(o.input, "has no ground truth of obj_id " + std::to_string(obj_id) + " in its first frame for --init truth");
        }
        pipeline.StartTracking(static_cast<int>(i) + 1, found->camera_T_model, frame.timestamp_s);
      }
    }
    if (plane.kind == PlaneChoice::Kind::kPixels && position == 0) {
      pipeline.set_ground_camera(PlaneFromPixels(frame, plane.pixels, pixel_params));
    }
    const FrameResult result = pipeline.Process(frame);
    frame_ms.push_back(1000.0 * result.timings.total_s);
    const std::string line = FrameResultJson(result, space).dump() + "\n";
    if (json_file.is_open()) {
      json_file << line;
      json_file.flush();
      if (!json_file) throw FileError(o.out, "could not be written (disk full?)");
    } else {
      std::fputs(line.c_str(), stdout);
    }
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
      std::fprintf(stderr, "\rframe %zu/%zu  %.1f fps  %s   ", position + 1, n_frames,
                   static_cast<double>(position + 1) / std::max(seconds, 1e-9),
                   std::string(TrackStateName(result.objects.front().track.state)).c_str());
    }
  }
  if (progress) std::fputc('\n', stderr);
  if (n_frames == 0) throw FileError(o.input, "has no frames");

  if (!o.tum.empty()) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      WriteTumTrajectory(PerObjectPath(o.tum, objects[i].name, objects.size()), trajectories[i],
                         "touchtrack track: camera_T_model of " + objects[i].name + " (camera frame, metres)");
    }
  }
  if (!o.bop_csv.empty()) WriteFileAtomically(o.bop_csv, csv, FileSync::kToDisk);
  std::sort(frame_ms.begin(), frame_ms.end());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "tracked %zu frames in %.1f s (%.1f fps with reading; median %.1f ms a frame)", n_frames, seconds,
               static_cast<double>(n_frames) / std::max(seconds, 1e-9), frame_ms[frame_ms.size() / 2]);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::fprintf(stderr, "%s %s tracking in %zu", i == 0 ? ";" : ",", objects[i].name.c_str(), n_tracking[i]);
  }
  std::fprintf(stderr, " of %zu frames\n", n_frames);
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* track = app.add_subcommand("track", "Follow objects through a sequence: pose, state and quality per frame");
  track->add_option("--model", o->models, "mug, duck or a model file; repeat for several objects (ids 1, 2, …)")->required();
  track->add_option("--input", o->input, "a BOP scene folder or a TUM sequence folder")->required();
  track->add_option("--plane", o->plane, "the ground plane: auto (fitted), none, or three pixels of the first frame x1,y1,x2,y2,x3,y3")
      ->default_str("auto");
  track->add_option("--out", o->out, "write the JSON lines to this file (default: standard output)");
  track->add_option("--tum", o->tum, "write each object's trajectory (TUM: camera_T_model, metres; per object with several)");
  track->add_option("--bop-csv", o->bop_csv, "write every frame's poses in the BOP results format (score = quality)");
  track->add_option("--space", o->space, "output space of the JSON poses: thesis or opencv")->default_str("thesis");
  track->add_option("--tracker", o->tracker, "default (ours) or thesis (the thesis' crop and point-to-point ICP)")
      ->default_str("default");
  track->add_option("--init", o->init, "detect (find the objects) or truth (start from the first frame's ground truth)")
      ->default_str("detect");
  track->add_option("--scene-id", o->scene_id, "scene_id in --bop-csv (default: the scene folder's number, else 0)");
  AddCacheOptions(*track, o->cache);
  track->add_option("--set", o->settings,
                    "a parameter, stage.name=value, of track.tracker, track.icp, track.thesis, detect, scene.ground_plane, detect.prepare "
                    "or scene.plane_from_pixels (see touchtrack params track)");
  track->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
