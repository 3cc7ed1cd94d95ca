// Runs a touch detector over a simulated touch study (full sensor model, the mug's TRUE pose
// per frame so nothing depends on tracking) and measures it against the scenario's truth:
// per trial the zone of the first touch_down within the trial, hover frames reported as
// touching, touch_down latency in frames, contact-point error, spurious down/up pairs.
// Diagnostics: TOUCH_TRIALS=1 prints every trial with its touch_downs; TOUCH_FRAMES=1 every
// frame whose raw contact disagrees with the truth.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/touch/touch.h"
#include "touchtrack/touch/touch_events.h"

namespace touchtrack::testing {

struct ZoneCountStats {
  int n_trials = 0;
  int n_correct = 0;
  int n_none = 0;       // no touch_down in the trial
  int n_wrong = 0;      // a touch_down on another zone
};

struct TouchStudyStats {
  std::map<int, ZoneCountStats> by_zone_count;
  int n_hover_frames = 0;
  int n_hover_touching = 0;
  int n_touch_frames = 0;
  int n_touch_frames_touching = 0;
  int n_extra_downs = 0;            // touch_downs in a trial after its first (flicker)
  int n_false_downs = 0;            // touch_downs outside any trial's touching span ± 5 frames
  std::vector<int> latency_frames;  // first touch_down − truth touch_start, per detected trial
  std::vector<float> contact_error_m;  // per touching frame with both contacts
  std::vector<double> time_ms;
  std::vector<float> gap_touch_m;   // the detector's gap on touching frames (diagnostics)
  std::vector<float> gap_hover_m;

  [[nodiscard]] double Accuracy(int n_zones) const {
    const auto it = by_zone_count.find(n_zones);
    return it == by_zone_count.end() || it->second.n_trials == 0
               ? 0.0
               : static_cast<double>(it->second.n_correct) / it->second.n_trials;
  }
  [[nodiscard]] int TotalTrials() const {
    int n = 0;
    for (const auto& [k, s] : by_zone_count) n += s.n_trials;
    return n;
  }
  [[nodiscard]] double OverallAccuracy() const {
    int n = 0;
    int c = 0;
    for (const auto& [k, s] : by_zone_count) {
      n += s.n_trials;
      c += s.n_correct;
    }
    return n == 0 ? 0.0 : static_cast<double>(c) / n;
  }
  [[nodiscard]] double HoverShare() const {
    return n_hover_frames == 0 ? 0.0 : static_cast<double>(n_hover_touching) / n_hover_frames;
  }
  template <typename T>
  [[nodiscard]] static double Median(std::vector<T> values) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    return static_cast<double>(values[values.size() / 2]);
  }
  [[nodiscard]] double ShareLatencyWithin(int frames) const {
    if (latency_frames.empty()) return 0.0;
    const auto n = std::count_if(latency_frames.begin(), latency_frames.end(), [&](int l) { return std::abs(l) <= frames; });
    return static_cast<double>(n) / static_cast<double>(latency_frames.size());
  }

  void Print(const char* label) const {
    std::printf("[touch study] %s\n", label);
    for (const auto& [k, s] : by_zone_count) {
      std::printf("  %d zones: %d trials, accuracy %.1f %%, none %d, wrong zone %d\n", k, s.n_trials,
                  100.0 * s.n_correct / std::max(1, s.n_trials), s.n_none, s.n_wrong);
    }
    std::printf("  hover frames touching: %d / %d (%.2f %%)\n", n_hover_touching, n_hover_frames, 100.0 * HoverShare());
    std::printf("  touch frames touching: %d / %d\n", n_touch_frames_touching, n_touch_frames);
    std::printf("  touch_down latency: median %.1f frames, within 2 frames %.1f %%\n", Median(latency_frames),
                100.0 * ShareLatencyWithin(2));
    std::printf("  extra downs in trials: %d, false downs outside touches: %d\n", n_extra_downs, n_false_downs);
    std::printf("  contact error: median %.1f mm over %zu frames\n", 1000.0 * Median(contact_error_m), contact_error_m.size());
    std::printf("  stage time: median %.3f ms, p90 %.3f ms\n", Median(time_ms),
                time_ms.empty() ? 0.0 : [&] { auto v = time_ms; std::sort(v.begin(), v.end()); return v[v.size() * 9 / 10]; }());
    std::printf("  gap on touch frames: median %.1f mm; on hover frames: median %.1f mm\n", 1000.0 * Median(gap_touch_m),
                1000.0 * Median(gap_hover_m));
    std::fflush(stdout);
  }
};

struct TouchStudyRunOptions {
  TouchKind kind = TouchKind::kDefault;
  TouchParams params;
  ThesisTouchParams thesis;
  bool two_colour = false;         // recolour the mug's upper half (z above half its height) red
  bool give_ground_plane = true;   // pass the table's plane (the pipeline fits one)
  bool give_object_color = true;
  float max_simulated_distance_m = 0.06F;
};

// The mug with its vertices above half its height recoloured (a two-colour mug).
inline Mesh TwoColourMug(const Mesh& mug, Rgb8 upper = Rgb8{200, 40, 30}) {
  Mesh out = mug;
  const AxisAlignedBox box = BoundingBox(out.vertices);
  const float half = 0.5F * (box.min.z() + box.max.z());
  for (std::size_t i = 0; i < out.colors.size(); ++i) {
    if (out.vertices[i].z() > half) out.colors[i] = upper;
  }
  return out;
}

// Every option set's detector on the same simulated frames (simulated once); the mug's
// colours (two_colour) are those of the first.
inline std::vector<TouchStudyStats> RunTouchStudy(const TouchStudyParams& study,
                                                  const std::vector<TouchStudyRunOptions>& all_options) {
  const TouchStudyScenario scenario(study, MugParams{}, HandParams{});
  const Mesh& scenario_mesh = scenario.models().front().mesh_m;
  const bool two_colour = all_options.front().two_colour;
  const Mesh mesh = two_colour ? TwoColourMug(scenario_mesh) : scenario_mesh;
  const PreparedModel model = Prepare(mesh);
  const float max_distance_m = all_options.front().max_simulated_distance_m;
  std::vector<TouchStudyStats> all_stats(all_options.size());
  ScenarioFrame world;
  RgbdFrame frame;
  struct Down {
    std::int64_t frame = 0;
    int zone = kNoZone;
  };
  for (std::size_t scene = 0; scene < scenario.scenes().size(); ++scene) {
    const TouchTruth truth = scenario.Truth(scene);
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(scene, KinectSensorParams{}));
    std::vector<std::unique_ptr<TouchDetector>> detectors;
    std::vector<TouchEventGenerator> events(all_options.size());
    std::vector<std::vector<Down>> downs(all_options.size());
    for (const TouchStudyRunOptions& options : all_options) {
      detectors.push_back(MakeTouchDetector(options.kind, options.params, options.thesis));
    }
    const int n_frames = scenario.scenes()[scene].n_frames;
    for (int i = 0; i < n_frames; ++i) {
      // Frames with the fingertip farther than max_simulated_distance_m from the mug are not
      // simulated (the hand is at rest or on its way; nothing there can touch): time.
      const TouchTruthFrame& t = truth.frames.at(static_cast<std::size_t>(i));
      if (t.fingertip_distance_m > max_distance_m) continue;
      scenario.Frame(scene, i, world);
      if (two_colour) world.objects.at(0).mesh = &mesh;
      simulator.SimulateInto(world.objects, world.planes, i, world.timestamp_s, frame);
      for (std::size_t k = 0; k < all_options.size(); ++k) {
        const TouchStudyRunOptions& options = all_options[k];
        TouchStudyStats& stats = all_stats[k];
        TouchInput input;
        input.frame = &frame;
        input.model = &model;
        input.mesh = &mesh;
        input.camera_T_model = world.truth.at(0).camera_T_model;
        input.zones = &scenario.zones_of(scene);
        if (options.give_object_color) input.object_color = MeanVertexColor(mesh);
        if (options.give_ground_plane) input.ground_camera = Plane{world.planes.at(0).n_camera, world.planes.at(0).d_m};
        const TouchResult result = detectors[k]->Update(input);
        if (std::getenv("TOUCH_FRAMES") != nullptr && result.contact != t.touching) {
          std::printf("  scene %zu frame %d: contact, truth distance %.1f mm, gap %.1f mm, finger px %d, tip (%.0f, %.0f)\n", scene, i,
                      1000.0 * t.fingertip_distance_m, 1000.0 * result.gap_m, result.n_finger_px,
                      static_cast<double>(result.fingertip_px.x()), static_cast<double>(result.fingertip_px.y()));
        }
        stats.time_ms.push_back(1000.0 * result.time_s);
        if (t.hovering) {
          ++stats.n_hover_frames;
          if (result.touching) ++stats.n_hover_touching;
          if (result.finger_found) stats.gap_hover_m.push_back(result.gap_m);
        }
        if (t.touching) {
          ++stats.n_touch_frames;
          if (result.touching) ++stats.n_touch_frames_touching;
          if (result.finger_found) stats.gap_touch_m.push_back(result.gap_m);
          if (result.touching && result.contact_model_m && t.contact_model_m) {
            stats.contact_error_m.push_back((*result.contact_model_m - *t.contact_model_m).norm());
          }
        }
        for (const TouchEvent& e : events[k].Update(result, world.timestamp_s)) {
          if (e.type == TouchEvent::Type::kDown) downs[k].push_back({i, e.zone_id});
        }
      }
    }
    const int n_zones = scenario.n_zones_of(scene);
    for (std::size_t k = 0; k < all_options.size(); ++k) {
      TouchStudyStats& stats = all_stats[k];
      if (std::getenv("TOUCH_TRIALS") != nullptr) {
        for (const TouchTrial& trial : truth.trials) {
          std::printf("scene %zu trial %d zone %d frames %lld [%lld %lld) %lld hovers %d:", scene, trial.trial_index, trial.zone_id,
                      static_cast<long long>(trial.start_im_id), static_cast<long long>(trial.touch_start_im_id),
                      static_cast<long long>(trial.touch_end_im_id), static_cast<long long>(trial.end_im_id), trial.hovers);
          for (const Down& d : downs[k]) {
            if (d.frame >= trial.start_im_id && d.frame < trial.end_im_id) std::printf(" down %lld z%d", static_cast<long long>(d.frame), d.zone);
          }
          std::printf("\n");
        }
      }
      for (const TouchTrial& trial : truth.trials) {
        ZoneCountStats& s = stats.by_zone_count[n_zones];
        ++s.n_trials;
        bool first = true;
        for (const Down& d : downs[k]) {
          if (d.frame < trial.start_im_id || d.frame >= trial.end_im_id) continue;
          if (first) {
            stats.latency_frames.push_back(static_cast<int>(d.frame - trial.touch_start_im_id));
            if (d.zone == trial.zone_id) {
              ++s.n_correct;
            } else {
              ++s.n_wrong;
            }
            first = false;
          } else {
            ++stats.n_extra_downs;
          }
        }
        if (first) ++s.n_none;
      }
      for (const Down& d : downs[k]) {
        const bool in_touch = std::any_of(truth.trials.begin(), truth.trials.end(), [&](const TouchTrial& trial) {
          return d.frame >= trial.touch_start_im_id - 5 && d.frame < trial.touch_end_im_id + 5;
        });
        if (!in_touch) ++stats.n_false_downs;
      }
    }
  }
  return all_stats;
}

inline TouchStudyStats RunTouchStudy(const TouchStudyParams& study, const TouchStudyRunOptions& options) {
  return RunTouchStudy(study, std::vector<TouchStudyRunOptions>{options}).front();
}

}  // namespace touchtrack::testing
