// `touchtrack eval --estimate E --truth T [--align PAIRS]`: the thesis' chapter 4 tracking
// error (Table 4.2 columns per axis of the truth's frame, θ of Eq. 4.2, the angle, and
// ADD / ADD-S with --model) of an estimated trajectory against the ground truth.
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
#include "touchtrack/eval/absolute_orientation.h"
#include "touchtrack/eval/error_curves.h"
#include "touchtrack/eval/pose_matching.h"
#include "touchtrack/eval/tracking_error.h"
#include "touchtrack/io/atomic_file.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/io/trajectory.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/svg_plot.h"

namespace touchtrack::app {
namespace {

// Poses in millimetres (the thesis' unit and Table 4.1's).
Eigen::Isometry3d ToMillimetres(const Pose& pose_m) {
  Eigen::Isometry3d pose = pose_m.cast<double>();
  pose.translation() *= 1000.0;
  return pose;
}

std::vector<TimedPose> ReadTumMm(const std::filesystem::path& file) {
  std::vector<TimedPose> poses;
  for (const TumPose& sample : ReadTumTrajectory(file)) poses.push_back({sample.timestamp_s, ToMillimetres(sample.ToPose())});
  return poses;
}

// A BOP scene's ground truth of obj_id (0: the first object of the first frame with any).
// Its images are not needed (a scene of `simulate --truth-only` is scored too).
std::vector<TimedPose> ReadBopTruthMm(const std::filesystem::path& folder, int& obj_id) {
  const SequenceGroundTruth truths = ReadBopGroundTruth(folder);
  std::vector<TimedPose> poses;
  for (std::size_t i = 0; i < truths.objects.size(); ++i) {
    for (const GroundTruthPose& truth : truths.objects[i]) {
      if (obj_id == 0) obj_id = truth.obj_id;
      if (truth.obj_id != obj_id) continue;
      poses.push_back({truths.timestamps_s[i], ToMillimetres(truth.camera_T_model)});
      break;
    }
  }
  if (poses.empty()) throw FileError(folder, "has no ground truth" + (obj_id != 0 ? " of obj_id " + std::to_string(obj_id) : ""));
  return poses;
}

nlohmann::json StatsJson(const ErrorStats& s) {
  return {{"mean_abs", s.mean_abs}, {"sd_abs", s.sd_abs}, {"max_abs", s.max_abs}, {"accuracy_eq_4_1", s.accuracy}, {"n", s.n}};
}

nlohmann::json BinsJson(const std::vector<ErrorBin>& bins) {
  nlohmann::json out = nlohmann::json::array();
  for (const ErrorBin& b : bins) {
    out.push_back({{"low", b.low},
                   {"high", b.high},
                   {"n", b.n},
                   {"mean_abs", {b.mean_abs_axis[0], b.mean_abs_axis[1], b.mean_abs_axis[2]}},
                   {"mean_abs_distance", b.mean_abs_distance},
                   {"mean_angle_deg", b.mean_angle_deg}});
  }
  return out;
}

// Per variable: the position error per axis and the rotation error, binned (lines) over
// the per-frame |position error| (dots).
void WriteErrorPlots(const std::vector<ErrorSample>& samples, int n_bins, const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  const struct {
    ErrorVariable variable;
    const char* name;
    const char* label;
    double scale;  // of the samples' unit to the plot's
  } variables[] = {{ErrorVariable::kDistance, "distance", "distance from the camera (mm)", 1.0},
                   {ErrorVariable::kAngularSpeed, "angular_speed", "angular speed seen from the camera (rad/s)", 1.0}};
  for (const auto& v : variables) {
    const std::vector<ErrorBin> bins = BinErrors(samples, v.variable, n_bins);
    PlotSeries frames{"|error|, frames", "#999999", {}, {}, true};
    for (const ErrorSample& s : samples) {
      frames.x.push_back(v.variable == ErrorVariable::kDistance ? s.distance : s.angular_speed_rad_s);
      frames.y.push_back(s.position_error.norm());
    }
    std::vector<PlotSeries> position = {frames};
    const char* axes[] = {"X", "Y", "Z"};
    const char* colors[] = {"#d62728", "#2ca02c", "#1f77b4"};
    PlotSeries angle{"rotation", "#9467bd", {}, {}, false};
    for (std::size_t k = 0; k < 3; ++k) {
      PlotSeries axis{std::string("mean |") + axes[k] + "|", colors[k], {}, {}, false};
      for (const ErrorBin& b : bins) {
        if (b.n == 0) continue;
        axis.x.push_back(0.5 * (b.low + b.high) * v.scale);
        axis.y.push_back(b.mean_abs_axis[k]);
      }
      position.push_back(std::move(axis));
    }
    for (const ErrorBin& b : bins) {
      if (b.n == 0) continue;
      angle.x.push_back(0.5 * (b.low + b.high) * v.scale);
      angle.y.push_back(b.mean_angle_deg);
    }
    WriteFileAtomically(folder / (std::string("position_error_vs_") + v.name + ".svg"),
                        LinePlotSvg(std::string("Position error against ") + v.label, v.label, "error (mm)", position),
                        FileSync::kToDisk);
    WriteFileAtomically(folder / (std::string("rotation_error_vs_") + v.name + ".svg"),
                        LinePlotSvg(std::string("Rotation error against ") + v.label, v.label, "mean angle (°)", {angle}),
                        FileSync::kToDisk);
  }
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  struct Options {
    std::string estimate;
    std::string truth;
    std::string align;
    std::string model;
    std::string json;
    std::string plots;
    int n_bins = 10;
    int obj_id = 0;
    double max_gap_s = 0.02;
  };
  auto o = std::make_shared<Options>();
  CLI::App* eval = app.add_subcommand("eval", "Tracking error against ground truth (the thesis' Table 4.2, Eq. 4.2, ADD)");
  eval->add_option("--estimate", o->estimate, "TUM trajectory of camera_T_model (camera frame, metres), as track --tum writes")
      ->required();
  eval->add_option("--truth", o->truth,
                   "a BOP scene folder (scene_gt.json, camera frame; its images are not needed: a scene of simulate "
                   "--truth-only too) or a TUM trajectory (e.g. a motion capture's)")
      ->required();
  eval->add_option("--align", o->align,
                   "point pairs 'camera_xyz_mm truth_xyz_mm' (camera in the thesis' space): compare in the truth's frame");
  eval->add_option("--model", o->model, "mug, duck or a model file: adds ADD and ADD-S");
  eval->add_option("--obj-id", o->obj_id, "the BOP object (default: the first with ground truth)");
  eval->add_option("--max-gap", o->max_gap_s, "seconds: an estimate farther in time from a truth sample is no match")
      ->default_str("0.02");
  eval->add_option("--json", o->json, "write the figures as JSON to this file");
  eval->add_option("--plots", o->plots,
                   "write the error against distance and against angular speed (the thesis' Figures 4.6-4.12) as SVG files "
                   "into this folder");
  eval->add_option("--bins", o->n_bins, "bins of distance and of angular speed")->default_str("10")->check(CLI::Range(1, 1000));
  eval->callback([o] {
    const std::filesystem::path truth_path(o->truth);
    const bool truth_is_bop = std::filesystem::is_directory(truth_path);
    std::vector<TimedPose> truth = truth_is_bop ? ReadBopTruthMm(truth_path, o->obj_id) : ReadTumMm(truth_path);
    std::vector<TimedPose> estimate = ReadTumMm(o->estimate);

    // Into the truth's frame: through the thesis' space (OpenCV turned 180° about x) and
    // the alignment of the calibration pairs.
    std::optional<AbsoluteOrientation> alignment;
    Eigen::Isometry3d camera_T_truth_frame = Eigen::Isometry3d::Identity();
    if (!o->align.empty()) {
      alignment = AlignPointPairs(ReadPointPairs(o->align));
      Eigen::Isometry3d thesis_T_camera = Eigen::Isometry3d::Identity();
      thesis_T_camera.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
      for (TimedPose& sample : estimate) sample.pose = alignment->b_T_a * thesis_T_camera * sample.pose;
      camera_T_truth_frame = (alignment->b_T_a * thesis_T_camera).inverse();
    } else if (!truth_is_bop) {
      throw Error("eval: --truth " + o->truth + " is a trajectory in its own frame; give --align PAIRS to compare in it");
    }
    const MatchedPoses matched = MatchByTime(estimate, truth, o->max_gap_s);
    if (matched.truth.empty()) {
      throw Error("eval: no estimate within " + std::to_string(o->max_gap_s) + " s of any of the " +
                  std::to_string(truth.size()) + " truth samples; expected overlapping timestamps");
    }
    const TrackingErrorSummary summary = SummariseTracking(matched.estimate, matched.truth);

    std::printf("matched %zu of %zu truth samples (%zu without an estimate, %zu estimates unused)\n", matched.truth.size(),
                truth.size(), matched.n_truth_without_estimate, matched.n_estimate_unused);
    if (alignment) {
      std::printf("aligned to the truth's frame by %zu point pairs: rms residual %.2f mm, max %.2f mm\n",
                  alignment->n_pairs, alignment->rms_residual, alignment->max_residual);
    } else {
      std::printf("in the camera frame (OpenCV: x right, y down, z forward)\n");
    }
    std::printf("axis  mean |error| ± SD (mm)  max (mm)  accuracy Eq. 4.1 (mm)\n");
    const char* axes[] = {"x", "y", "z"};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const ErrorStats& s = summary.position[axis];
      std::printf("%-4s  %8.2f ± %-8.2f       %8.2f  %8.2f\n", axes[axis], s.mean_abs, s.sd_abs, s.max_abs, s.accuracy);
    }
    std::printf("rotation θ (Eq. 4.2): %.4f ± %.4f, max %.4f; angle %.2f ± %.2f°, max %.2f°\n", summary.theta.mean_abs,
                summary.theta.sd_abs, summary.theta.max_abs, summary.angle_deg.mean_abs, summary.angle_deg.sd_abs,
                summary.angle_deg.max_abs);
    nlohmann::json report = {{"format", "touchtrack eval"},
                             {"version", 1},
                             {"unit", "mm"},
                             {"frame", alignment ? "truth (aligned by point pairs)" : "camera (OpenCV)"},
                             {"n_truth", truth.size()},
                             {"n_matched", matched.truth.size()},
                             {"n_truth_without_estimate", matched.n_truth_without_estimate},
                             {"position", {{"x", StatsJson(summary.position[0])},
                                           {"y", StatsJson(summary.position[1])},
                                           {"z", StatsJson(summary.position[2])},
                                           {"distance", StatsJson(summary.distance)}}},
                             {"theta_eq_4_2", StatsJson(summary.theta)},
                             {"angle_deg", StatsJson(summary.angle_deg)}};
    if (alignment) report["alignment_rms_residual_mm"] = alignment->rms_residual;
    // The rotation error of every matched sample, for plots over time (the viewer's results page).
    nlohmann::json over_time = nlohmann::json::array();
    for (std::size_t i = 0; i < matched.truth.size(); ++i) {
      over_time.push_back({matched.timestamps_s[i], RotationErrorDeg(matched.estimate[i].linear(), matched.truth[i].linear())});
    }
    report["rotation_error_over_time"] = {{"columns", {"timestamp_s", "angle_deg"}}, {"rows", std::move(over_time)}};
    if (!o->model.empty()) {
      const Mesh mesh = LoadModelArgument(o->model).mesh;
      std::vector<Eigen::Vector3d> points_mm;
      for (const Eigen::Vector3f& v : mesh.vertices) points_mm.push_back(1000.0 * v.cast<double>());
      const ModelDistance distance(points_mm);
      const double threshold_mm = 100.0 * Diameter(mesh.vertices);  // 10 % of the diameter, in mm
      std::vector<double> add, add_s;
      std::size_t n_add_ok = 0, n_add_s_ok = 0;
      for (std::size_t i = 0; i < matched.truth.size(); ++i) {
        add.push_back(distance.Add(matched.estimate[i], matched.truth[i]));
        add_s.push_back(distance.AddS(matched.estimate[i], matched.truth[i]));
        n_add_ok += add.back() < threshold_mm ? 1 : 0;
        n_add_s_ok += add_s.back() < threshold_mm ? 1 : 0;
      }
      const ErrorStats add_stats = SummariseErrors(add), add_s_stats = SummariseErrors(add_s);
      const double n = static_cast<double>(matched.truth.size());
      std::printf("ADD %.2f mm (%.1f %% below 10 %% of the diameter), ADD-S %.2f mm (%.1f %%)\n", add_stats.mean_abs,
                  100.0 * static_cast<double>(n_add_ok) / n, add_s_stats.mean_abs, 100.0 * static_cast<double>(n_add_s_ok) / n);
      report["add"] = StatsJson(add_stats);
      report["add_s"] = StatsJson(add_s_stats);
      report["add_success"] = static_cast<double>(n_add_ok) / n;
      report["add_s_success"] = static_cast<double>(n_add_s_ok) / n;
    }
    const std::vector<ErrorSample> samples =
        ErrorSamples(matched.timestamps_s, matched.estimate, matched.truth, camera_T_truth_frame);
    report["vs_distance_mm"] = BinsJson(BinErrors(samples, ErrorVariable::kDistance, o->n_bins));
    report["vs_angular_speed_rad_s"] = BinsJson(BinErrors(samples, ErrorVariable::kAngularSpeed, o->n_bins));
    if (!o->plots.empty()) {
      WriteErrorPlots(samples, o->n_bins, o->plots);
      std::printf("wrote the error plots into %s\n", o->plots.c_str());
    }
    if (!o->json.empty()) WriteFileAtomically(o->json, report.dump(2) + "\n", FileSync::kToDisk);
  });
}

}  // namespace touchtrack::app
