// `touchtrack detect --model M --input SRC [--frame N|--all-frames] [--plane auto|none|PIXELS]
// [--preview out.png] [--bop-csv FILE] [--json FILE]`: finds the object in depth frames
// (detect/detector.h) and prints each pose in the output space with its score.
#include <algorithm>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/io/atomic_file.h"
#include "touchtrack/io/image_file.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/object_options.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/preview.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/scene/output_space.h"

namespace touchtrack::app {
namespace {

struct Options {
  std::string model;
  std::string input;
  std::optional<std::int64_t> frame_id;
  bool all_frames = false;
  std::string plane = "auto";
  std::string preview;
  std::string bop_csv;
  std::string json;
  std::string space = "thesis";
  CacheOptions cache;
  std::optional<int> obj_id;
  std::optional<int> scene_id;
  std::vector<std::string> settings;
};

nlohmann::json InstanceJson(const DetectInstance& instance, OutputFrame space) {
  nlohmann::json entry = PoseJson(instance.camera_T_model, space);
  entry.update(nlohmann::json{{"score", instance.score},
                              {"support", instance.support},
                              {"penalty", instance.penalty},
                              {"contour_penalty", instance.contour_penalty},
                              {"unexplained", instance.unexplained},
                              {"n_visible", instance.n_visible},
                              {"icp_rms_mm", 1000.0F * instance.icp_rms_m}});
  return entry;
}

void PrintResult(std::int64_t frame_id, const std::string& model, const DetectResult& result, OutputFrame space) {
  const double ms = 1000.0 * result.timings.total_s;
  if (!result.valid) {
    std::printf("frame %" PRId64 ": no %s found (%s), %.0f ms\n", frame_id, model.c_str(), result.reason.c_str(), ms);
    return;
  }
  const DetectInstance& best = result.instances.front();
  const OutputPose pose = CameraPoseToOutput(best.camera_T_model, space);
  const Eigen::AngleAxisf turn(pose.rotation);
  std::printf("frame %" PRId64 ": %s at x %.1f y %.1f z %.1f mm, turned %.1f° about (%.3f %.3f %.3f); score %.2f "
              "(support %.2f, penalty %.2f), %.0f ms%s\n",
              frame_id, model.c_str(), static_cast<double>(pose.translation_mm.x()),
              static_cast<double>(pose.translation_mm.y()), static_cast<double>(pose.translation_mm.z()),
              static_cast<double>(turn.angle()) * 180.0 / 3.14159265358979323846, static_cast<double>(turn.axis().x()),
              static_cast<double>(turn.axis().y()), static_cast<double>(turn.axis().z()),
              static_cast<double>(best.score), static_cast<double>(best.support), static_cast<double>(best.penalty), ms,
              result.instances.size() > 1 ? (" (+" + std::to_string(result.instances.size() - 1) + " more)").c_str() : "");
}

std::vector<std::size_t> SelectFrames(const SequenceReader& reader, const Options& o) {
  const std::vector<std::int64_t>& ids = reader.info().frame_ids;
  if (ids.empty()) throw FileError(o.input, "has no frames");
  if (o.all_frames) {
    std::vector<std::size_t> all(ids.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }
  if (!o.frame_id) return {0};
  const auto found = std::find(ids.begin(), ids.end(), *o.frame_id);
  if (found == ids.end()) {
    throw Error("--frame " + std::to_string(*o.frame_id) + ": " + o.input + " has no frame of that id; its ids run from " +
                std::to_string(ids.front()) + " to " + std::to_string(ids.back()) + " (" + std::to_string(ids.size()) +
                " frames)");
  }
  return {static_cast<std::size_t>(found - ids.begin())};
}

void Run(const Options& o) {
  DetectParams detect_params;
  PrepareParams prepare_params;
  PlaneFromPixelsParams pixel_params;
  ApplyStageSettings(o.settings, "--set", detect_params, prepare_params, pixel_params);
  const PlaneChoice plane = ParsePlane(o.plane);
  if (plane.kind == PlaneChoice::Kind::kNone) detect_params.fit_ground_plane = false;
  const OutputFrame space = ParseOutputFrame(o.space, "--space");
  if (!o.preview.empty() && o.all_frames) throw Error("--preview draws one frame; give --frame N instead of --all-frames");

  const ModelArgument model = LoadModelArgument(o.model);
  const std::unique_ptr<SequenceReader> reader = OpenSequence(o.input);
  const std::vector<std::size_t> positions = SelectFrames(*reader, o);
  const PreparedModel prepared = PrepareModel(model, prepare_params, o.cache);
  Detector detector(prepared, detect_params);

  const int obj_id = o.obj_id.value_or(TrailingNumber(model.name, 1));
  const int scene_id = o.scene_id.value_or(TrailingNumber(reader->info().path.filename().string(), 0));
  std::string csv = kBopResultsHeader;
  std::string json_lines;
  std::size_t n_found = 0;
  for (const std::size_t position : positions) {
    const RgbdFrame frame = reader->ReadFrame(position);
    std::optional<Plane> ground;
    if (plane.kind == PlaneChoice::Kind::kPixels) ground = PlaneFromPixels(frame, plane.pixels, pixel_params);
    const DetectResult result = detector.Detect(frame, ground);
    n_found += result.valid ? 1U : 0U;
    PrintResult(frame.frame_index, model.name, result, space);
    for (const DetectInstance& instance : result.instances) {
      csv += BopResultLine(scene_id, frame.frame_index, obj_id, instance.score, instance.camera_T_model, result.timings.total_s);
    }
    if (!o.json.empty()) {
      nlohmann::json record = {{"frame", frame.frame_index},   {"timestamp_s", frame.timestamp_s},
                               {"valid", result.valid},        {"space", OutputFrameName(space)},
                               {"time_s", result.timings.total_s}, {"instances", nlohmann::json::array()}};
      if (!result.valid) record["reason"] = result.reason;
      if (result.has_ground_plane) {
        const Plane& g = result.ground_plane;
        record["ground_plane_camera"] = {{"n", {g.n_camera.x(), g.n_camera.y(), g.n_camera.z()}}, {"d_m", g.d_m}};
      }
      record["n_scene_points"] = result.n_scene_points;
      record["n_above_ground"] = result.n_candidate_points;
      record["n_iterations"] = result.n_iterations;
      record["n_hypotheses"] = result.n_hypotheses;
      for (const DetectInstance& instance : result.instances) record["instances"].push_back(InstanceJson(instance, space));
      json_lines += record.dump() + "\n";
    }
    if (!o.preview.empty()) {
      ColorImage picture = FramePicture(frame);
      if (result.valid) {
        DrawModel(picture, frame.intrinsics, model.mesh, result.instances.front().camera_T_model, Rgb8{40, 230, 60});
      }
      SaveColorPng(o.preview, picture);
    }
  }
  if (positions.size() > 1) std::printf("found the %s in %zu of %zu frames\n", model.name.c_str(), n_found, positions.size());
  if (!o.bop_csv.empty()) WriteFileAtomically(o.bop_csv, csv, FileSync::kToDisk);
  if (!o.json.empty()) WriteFileAtomically(o.json, json_lines, FileSync::kToDisk);
}

}  // namespace

void AddDetectCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* detect = app.add_subcommand("detect", "Find the object in depth frames: its pose and score (initial pose)");
  detect->add_option("--model", o->model, "mug, duck or a model file (PLY, STL, OBJ)")->required();
  detect->add_option("--input", o->input, "a BOP scene folder or a TUM sequence folder")->required();
  detect->add_option("--frame", o->frame_id, "the frame of this id (BOP im_id, TUM position); default: the first");
  detect->add_flag("--all-frames", o->all_frames, "every frame of the input")->excludes("--frame");
  detect->add_option("--plane", o->plane,
                     "the ground plane: auto (fitted), none, or three pixels on it x1,y1,x2,y2,x3,y3")
      ->default_str("auto");
  detect->add_option("--preview", o->preview, "PNG of the frame with the found model drawn over it");
  detect->add_option("--bop-csv", o->bop_csv, "write the results in the BOP challenge format (OpenCV frame, mm, s)");
  detect->add_option("--json", o->json, "write every frame's instances as JSON lines");
  detect->add_option("--space", o->space, "output space of printed and JSON poses: thesis or opencv")->default_str("thesis");
  detect->add_option("--obj-id", o->obj_id, "obj_id in --bop-csv (default: the number in the model file's name, else 1)");
  detect->add_option("--scene-id", o->scene_id, "scene_id in --bop-csv (default: the scene folder's number, else 0)");
  AddCacheOptions(*detect, o->cache);
  detect->add_option("--set", o->settings,
                     "a parameter, stage.name=value, of detect, detect.prepare or scene.plane_from_pixels "
                     "(see touchtrack params detect)");
  detect->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
