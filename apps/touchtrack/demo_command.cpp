// `touchtrack demo`: the built-in example, needing nothing outside the repository. The
// procedural mug rides the thesis' oval track (§4.2, sim/track_study.h) in front of a
// simulated Kinect v1; each frame goes straight from the simulator to the pipeline (found by
// the detector, then tracked), and the run is scored as the thesis' Table 4.2 is, with the
// speed of each part. Then a simulated participant touches the mug's four zones (the
// thesis' chapter 5, sim/touch_study.h), and the touches are scored as Table 5.1 is.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/eval/touch_eval.h"
#include "touchtrack/eval/tracking_error.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/object_options.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/scene/output_space.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/sim/track_study.h"

namespace touchtrack::app {
namespace {

struct Options {
  std::string object = "mug";
  float laps = 0.5F;
  bool ideal = false;
  std::uint64_t seed = 1;
  std::string tracker = "default";
  int touches_per_zone = 2;
  CacheOptions cache;
};

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point from) { return std::chrono::duration<double>(Clock::now() - from).count(); }

double Percentile(std::vector<double> values, double share) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<std::size_t>(share * static_cast<double>(values.size())))];
}

// A pose in the thesis' space (mm, X right, Y up, Z back) for the error tables.
Eigen::Isometry3d ThesisMm(const Pose& camera_T_model) {
  const OutputPose pose = CameraPoseToOutput(camera_T_model, OutputFrame::kThesis);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = pose.rotation.cast<double>();
  out.translation() = pose.translation_mm.cast<double>();
  return out;
}

// The touch part: one participant touches each of the mug's four zones (Table 5.1) and holds
// it; the pipeline finds and tracks the mug with the hand in view and reports the touches.
void RunTouches(const Options& o, const ModelArgument& model, const PreparedModel& prepared) {
  TouchStudyParams study;
  study.n_participants = 1;
  study.touches_per_zone = o.touches_per_zone;
  study.condition_1_zone = false;
  study.condition_2_zones = false;
  study.condition_6_zones = false;
  study.hold_s = 1.0F;
  study.seed = o.seed;
  const TouchStudyScenario scenario(study, MugParams{}, HandParams{});
  const ScenarioScene& scene = scenario.scenes().front();
  KinectSensorParams sensor = o.ideal ? KinectSensorParams::Ideal() : KinectSensorParams{};
  sensor.seed = o.seed;
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, sensor));
  const ZoneSet& zones = scenario.zones_of(0);
  std::printf("\ntouches: a simulated participant touches the mug's %zu zones (Table 5.1) %d times each, "
              "%d frames at %.0f Hz\n", zones.size(), o.touches_per_zone, scene.n_frames, scene.rate_hz);

  PipelineParams params;
  params.tracker_kind = ParseTrackerKind(o.tracker, "--tracker");
  Pipeline pipeline({{&prepared, model.name, &model.mesh, &zones, model.color}}, params);
  ScenarioFrame world;
  RgbdFrame frame;
  TouchEvalScene evaluated{{}, scenario.Truth(0)};
  std::vector<double> touch_ms;
  for (int i = 0; i < scene.n_frames; ++i) {
    scenario.Frame(0, i, world);
    if (world.light_camera_m) simulator.set_light_camera_m(*world.light_camera_m);
    simulator.SimulateInto(world.objects, world.planes, i, world.timestamp_s, frame);
    const FrameResult result = pipeline.Process(frame);
    const ObjectTrack& object = result.objects.front();
    TouchFrameRecord record;
    record.frame = frame.frame_index;
    record.timestamp_s = frame.timestamp_s;
    if (object.touch) {
      record.touching = object.touch->touching;
      record.zone_id = object.touch->zone_id;
      record.contact_model_m = object.touch->contact_model_m;
      if (object.touch->valid) touch_ms.push_back(1000.0 * result.timings.touch_s);
    }
    for (const TouchEvent& event : object.touch_events) {
      const TouchEventType type = event.type == TouchEvent::Type::kDown   ? TouchEventType::kDown
                                  : event.type == TouchEvent::Type::kHold ? TouchEventType::kHold
                                                                          : TouchEventType::kUp;
      record.events.push_back({type, event.zone_id, event.contact_model_m, event.duration_s});
    }
    evaluated.detected.push_back(std::move(record));
  }
  const TouchConditionResult r = EvaluateTouches({evaluated}).overall;
  std::printf("zone accuracy %.0f %% of %zu touches (the thesis: 51–82 %%); missed %zu, wrong zone %zu\n",
              100.0 * r.Accuracy(), r.n_trials, r.n_none, r.n_wrong_zone);
  const SummaryStats latency = r.Latency();
  const SummaryStats contact = r.ContactError();
  std::printf("touch-down %.0f frames after contact (median), contact point %.1f mm off (median); "
              "false touches in %zu of %zu hover frames\n",
              latency.median, contact.median, r.n_hover_false_touches, r.n_hover_frames);
  std::printf("speed: touch detection %.2f ms a frame median\n", Percentile(touch_ms, 0.5));
}

// The camera's azimuth about the mug's axis from its handle (+x of the model), degrees in
// (−180, 180]: the handle is in view up to about ±148° (beyond, the cup hides it).
double HandleAzimuthDeg(const Pose& camera_T_model) {
  const Eigen::Vector3f camera_model = camera_T_model.inverse().translation();
  return std::atan2(static_cast<double>(camera_model.y()), static_cast<double>(camera_model.x())) * 180.0 / 3.14159265358979;
}

// Frames from each reappearance of the handle (the camera's azimuth from it back within
// 120° after at least 15 frames beyond 150°) until the rotation error is below 10°; a
// reappearance the run ends before recovering counts as the frames left.
std::vector<int> HandleRecoveryFrames(const std::vector<double>& azimuth_deg, const std::vector<double>& angle_error_deg) {
  std::vector<int> recoveries;
  int hidden_frames = 0;
  for (std::size_t i = 0; i < azimuth_deg.size(); ++i) {
    const double away = std::abs(azimuth_deg[i]);
    if (away >= 150.0) {
      ++hidden_frames;
      continue;
    }
    if (away > 120.0 || hidden_frames < 15) {
      if (away <= 120.0) hidden_frames = 0;
      continue;
    }
    hidden_frames = 0;
    std::size_t j = i;
    while (j < angle_error_deg.size() && !(angle_error_deg[j] < 10.0)) ++j;  // NaN (no pose) is not recovered
    recoveries.push_back(static_cast<int>(j - i));
  }
  return recoveries;
}

void Run(const Options& o) {
  if (o.object != "mug" && o.object != "duck") throw Error("--object: '" + o.object + "' is not built in; expected mug or duck");
  ModelArgument model = LoadModelArgument(o.object);
  TrackStudyParams study;
  study.n_orientations = 1;
  study.n_directions = 1;
  study.laps = o.laps;
  study.seed = o.seed;
  const TrackStudyScenario scenario({ScenarioModel{1, model.name, model.mesh}}, study);
  KinectSensorParams sensor = o.ideal ? KinectSensorParams::Ideal() : KinectSensorParams{};
  sensor.seed = o.seed;
  sensor = scenario.SensorFor(0, sensor);
  const ScenarioScene& scene = scenario.scenes().front();
  std::printf("touchtrack demo: the %s on the thesis' track (§4.2), %.2f laps, %d frames at %.0f Hz, %s%s\n",
              model.name.c_str(), static_cast<double>(o.laps), scene.n_frames, scene.rate_hz,
              o.ideal ? "ideal sensor" : "full Kinect v1 sensor model",
              o.tracker == "thesis" ? ", the thesis' tracker" : "");

  const Clock::time_point prepare_start = Clock::now();
  const PreparedModel prepared = PrepareModel(model, PrepareParams{}, o.cache);
  const double prepare_s = Seconds(prepare_start);
  PipelineParams pipeline_params;
  pipeline_params.tracker_kind = ParseTrackerKind(o.tracker, "--tracker");
  Pipeline pipeline({{&prepared, model.name}}, pipeline_params);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, sensor);

  ScenarioFrame world;
  RgbdFrame frame;
  std::vector<Eigen::Isometry3d> estimate_mm, truth_mm;
  std::vector<double> simulate_ms, track_ms, detect_ms;
  std::vector<double> angle_seen_deg, angle_ambiguous_deg;  // rotation error, turn determined or not
  std::vector<double> handle_azimuth_deg, angle_error_deg;  // per frame (NaN error: no pose)
  int n_tracking = 0;
  int first_found = -1;
  for (int i = 0; i < scene.n_frames; ++i) {
    scenario.Frame(0, i, world);
    if (world.light_camera_m) simulator.set_light_camera_m(*world.light_camera_m);
    const Clock::time_point simulate_start = Clock::now();
    simulator.SimulateInto(world.objects, world.planes, i, world.timestamp_s, frame);
    simulate_ms.push_back(1000.0 * Seconds(simulate_start));
    const FrameResult result = pipeline.Process(frame);
    const TrackResult& track = result.objects.front().track;
    (track.detected ? detect_ms : track_ms).push_back(1000.0 * result.timings.total_s);
    n_tracking += track.state == TrackState::kTracking ? 1 : 0;
    handle_azimuth_deg.push_back(HandleAzimuthDeg(world.truth.front().camera_T_model));
    angle_error_deg.push_back(std::numeric_limits<double>::quiet_NaN());
    if (!track.valid) continue;
    if (first_found < 0) first_found = i;
    estimate_mm.push_back(ThesisMm(track.camera_T_model));
    const double angle_deg = RotationAngleBetweenRad(track.camera_T_model, world.truth.front().camera_T_model) * 180.0 / 3.14159265358979;
    (track.ambiguous ? angle_ambiguous_deg : angle_seen_deg).push_back(angle_deg);
    angle_error_deg.back() = angle_deg;
    truth_mm.push_back(ThesisMm(world.truth.front().camera_T_model));
  }

  std::printf("tracked in %d of %d frames; found by the detector in frame %d", n_tracking, scene.n_frames, first_found);
  if (!detect_ms.empty()) std::printf(" (%.0f ms)", detect_ms.front());
  std::printf("\n");
  if (estimate_mm.empty()) {
    std::printf("no pose in any frame: nothing to score\n");
    return;
  }
  const TrackingErrorSummary summary = SummariseTracking(estimate_mm, truth_mm);
  std::printf("\nerror against the ground truth in the thesis' space (mm; X right, Y up, Z back), %zu frames:\n",
              summary.n_frames);
  std::printf("axis   mean |error| ± SD    max     accuracy (Eq. 4.1)\n");
  const char* axes[] = {"X", "Y", "Z"};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const ErrorStats& s = summary.position[axis];
    std::printf("%-5s %7.2f ± %-7.2f  %7.2f  %7.2f\n", axes[axis], s.mean_abs, s.sd_abs, s.max_abs, s.accuracy);
  }
  std::printf("rotation θ (Eq. 4.2) %.4f ± %.4f; angle %.2f ± %.2f°, max %.2f°\n", summary.theta.mean_abs,
              summary.theta.sd_abs, summary.angle_deg.mean_abs, summary.angle_deg.sd_abs, summary.angle_deg.max_abs);
  if (pipeline_params.tracker_kind == TrackerKind::kDefault) {
    std::printf("rotation error median %.1f° in the %zu frames where the turn was determined (handle in view), "
              "%.1f° in the %zu where it was not\n",
              Percentile(angle_seen_deg, 0.5), angle_seen_deg.size(), Percentile(angle_ambiguous_deg, 0.5),
              angle_ambiguous_deg.size());
  }
  if (o.object == "mug") {
    const std::vector<int> recoveries = HandleRecoveryFrames(handle_azimuth_deg, angle_error_deg);
    if (!recoveries.empty()) {
      std::printf("the handle came back into view %zu time%s; the rotation was within 10° %d frames after it at most\n",
                  recoveries.size(), recoveries.size() == 1 ? "" : "s",
                  *std::max_element(recoveries.begin(), recoveries.end()));
    }
  }
  const double track_median = Percentile(track_ms, 0.5);
  std::printf("\nspeed (this machine): tracking %.2f ms a frame median (%.0f fps), %.2f ms p90; detection %.0f ms; "
              "model preparation %.2f s; simulating %.2f ms a frame\n",
              track_median, track_median > 0.0 ? 1000.0 / track_median : 0.0, Percentile(track_ms, 0.9),
              detect_ms.empty() ? 0.0 : Percentile(detect_ms, 0.5), prepare_s, Percentile(simulate_ms, 0.5));
  std::printf("(the thesis, Table 4.2: 4–29 mm mean per-axis errors at 4 frames per second)\n");
  if (o.object == "mug" && o.touches_per_zone > 0) RunTouches(o, model, prepared);
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* demo = app.add_subcommand("demo", "The built-in example: the mug on the thesis' track, simulated, tracked, scored");
  demo->add_option("--object", o->object, "mug or duck")->default_str("mug");
  demo->add_option("--laps", o->laps, "laps of the track (one is about 21 s)")->default_str("0.5")->check(CLI::Range(0.01, 10.0));
  demo->add_option("--tracker", o->tracker, "default (ours) or thesis (the thesis' crop and point-to-point ICP)")
      ->default_str("default");
  demo->add_option("--touches", o->touches_per_zone, "touches of each of the mug's four zones after tracking (0: none)")
      ->default_str("2")->check(CLI::Range(0, 100));
  demo->add_flag("--ideal", o->ideal, "an ideal sensor: every effect of the sensor model off");
  demo->add_option("--seed", o->seed, "seed of the sensor noise and the motion capture's jitter")->default_str("1");
  AddCacheOptions(*demo, o->cache);
  demo->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
