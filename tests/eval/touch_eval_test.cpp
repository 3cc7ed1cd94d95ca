// Touch evaluation: hand-made `track --out` lines against hand-made ground truth, every
// figure worked out by hand (the comments give the sums); neighbours of the thesis' grid
// layouts; the reader's one-line errors verbatim.
#include "touchtrack/eval/touch_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

constexpr float kPi = std::numbers::pi_v<float>;

std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

Eigen::Vector3f Vec(float x, float y, float z) {
  Eigen::Vector3f v;
  v.x() = x;
  v.y() = y;
  v.z() = z;
  return v;
}

CylinderSectorZone Sector(float angle_min_rad, float angle_max_rad, float height_min_m, float height_max_m) {
  CylinderSectorZone sector;
  sector.angle_min_rad = angle_min_rad;
  sector.angle_max_rad = angle_max_rad;
  sector.height_min_m = height_min_m;
  sector.height_max_m = height_max_m;
  sector.radius_min_m = 0.036F;
  sector.radius_max_m = 0.06F;
  return sector;
}

// The thesis' 6-zone grid: 3 columns × 2 rows, numbered left to right, top row first.
ZoneSet SixZoneGrid() {
  std::vector<Zone> zones;
  const float angle_edges[] = {-2.1F, -1.8F, -1.4F, -1.0F};
  const float height_edges[] = {0.0475F, 0.0075F, 0.0875F};  // top row [0.0475, 0.0875], bottom [0.0075, 0.0475]
  for (int row = 0; row < 2; ++row) {
    const float h0 = row == 0 ? height_edges[0] : height_edges[1];
    const float h1 = row == 0 ? height_edges[2] : height_edges[0];
    for (int column = 0; column < 3; ++column) {
      const int id = row * 3 + column + 1;
      zones.push_back({id, "zone " + std::to_string(id), Sector(angle_edges[column], angle_edges[column + 1], h0, h1)});
    }
  }
  return ZoneSet(std::move(zones));
}

TEST(ZonesShareEdge, NeighboursOfTheGridShareAnEdgeNotACorner) {
  const ZoneSet grid = SixZoneGrid();
  const auto neighbours = [&grid](int a, int b) { return ZonesShareEdge(grid.Find(a)->shape, grid.Find(b)->shape); };
  const std::map<int, std::vector<int>> expected = {{1, {2, 4}}, {2, {1, 3, 5}}, {3, {2, 6}},
                                                    {4, {1, 5}}, {5, {2, 4, 6}}, {6, {3, 5}}};
  for (const auto& [a, list] : expected) {
    for (int b = 1; b <= 6; ++b) {
      const bool is_neighbour = std::find(list.begin(), list.end(), b) != list.end();
      EXPECT_EQ(neighbours(a, b), is_neighbour) << a << " and " << b;
    }
  }
  // Across ±π, and a sector about another axis never.
  EXPECT_TRUE(ZonesShareEdge(Sector(3.0F, kPi, 0.0F, 0.1F), Sector(-kPi, -3.0F, 0.0F, 0.1F)));
  EXPECT_FALSE(ZonesShareEdge(Sector(3.0F, kPi, 0.0F, 0.1F), Sector(-3.0F, -2.9F, 0.0F, 0.1F)));
  CylinderSectorZone tilted = Sector(-1.8F, -1.4F, 0.0475F, 0.0875F);
  tilted.axis_direction = Vec(0.0F, 1.0F, 0.0F);
  tilted.reference_direction = Vec(1.0F, 0.0F, 0.0F);
  EXPECT_FALSE(ZonesShareEdge(grid.Find(1)->shape, tilted));
  // Boxes with a face in common; an edge only is not enough. Spheres that meet.
  const BoxZone left{Vec(0.0F, 0.0F, 0.0F), Vec(1.0F, 1.0F, 1.0F)};
  EXPECT_TRUE(ZonesShareEdge(left, BoxZone{Vec(1.0F, 0.5F, 0.0F), Vec(2.0F, 1.5F, 1.0F)}));
  EXPECT_FALSE(ZonesShareEdge(left, BoxZone{Vec(1.0F, 1.0F, 0.0F), Vec(2.0F, 2.0F, 1.0F)}));
  EXPECT_TRUE(ZonesShareEdge(SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.5F}, SphereZone{Vec(1.0F, 0.0F, 0.0F), 0.5F}));
  EXPECT_FALSE(ZonesShareEdge(SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.4F}, SphereZone{Vec(1.0F, 0.0F, 0.0F), 0.5F}));
  EXPECT_FALSE(ZonesShareEdge(left, SphereZone{Vec(0.0F, 0.0F, 0.0F), 5.0F}));
  EXPECT_TRUE(ZonesShareEdge(VertexSetZone{{Vec(0.0F, 0.0F, 0.0F)}, 0.003F}, VertexSetZone{{Vec(0.005F, 0.0F, 0.0F)}, 0.003F}));
  EXPECT_FALSE(ZonesShareEdge(VertexSetZone{{Vec(0.0F, 0.0F, 0.0F)}, 0.002F}, VertexSetZone{{Vec(0.005F, 0.0F, 0.0F)}, 0.002F}));
}

// ---- A scene by hand.

struct Detected {
  bool touching = false;
  int zone_id = kNoZone;
  std::optional<Eigen::Vector3f> contact_model_m;
  std::vector<std::pair<std::string, int>> events;  // type, zone
};

std::string PointMm(const std::optional<Eigen::Vector3f>& p_m) {
  if (!p_m) return "null";
  std::string text = "[";  // appended, not a + chain: GCC 12 warns falsely (-Wrestrict) on those
  for (int k = 0; k < 3; ++k) {
    text += std::to_string(1000.0 * static_cast<double>((*p_m)[k]));
    text += k < 2 ? "," : "]";
  }
  return text;
}

// One `track --out` line: the scored object 1 and an object 2 that always touches zone 1 (to be ignored).
std::string TrackLine(std::int64_t frame, const Detected& d) {
  const std::string touch = "{\"touching\":" + std::string(d.touching ? "true" : "false") + ",\"zone_id\":" +
                            std::to_string(d.zone_id) + ",\"zone\":\"z\",\"contact_model_mm\":" + PointMm(d.contact_model_m) +
                            ",\"contact_mm\":null}";
  std::string line = "{\"frame\":" + std::to_string(frame) + ",\"timestamp_s\":" + std::to_string(static_cast<double>(frame) / 30.0) +
                     ",\"objects\":[{\"id\":2,\"touch\":{\"touching\":true,\"zone_id\":1,\"contact_model_mm\":[0,0,0]}},"
                     "{\"id\":1,\"state\":\"tracking\",\"touch\":" + touch + "}],\"events\":[";
  line += "{\"type\":\"touch_down\",\"object\":2,\"zone_id\":1}";
  for (const auto& [type, zone] : d.events) {
    line += ",{\"type\":\"" + type + "\",\"object\":1,\"zone_id\":" + std::to_string(zone) + ",\"zone\":\"z\",\"contact_model_mm\":" +
            PointMm(d.contact_model_m) + ",\"contact_mm\":null,\"duration_s\":0.1}";
  }
  return line + "]}\n";
}

TouchTrial Trial(int index, int zone_id, std::int64_t start, bool hovers) {
  TouchTrial trial;
  trial.trial_index = index;
  trial.zone_id = zone_id;
  trial.contact_model_m = Vec(0.04F, -0.01F * static_cast<float>(index), 0.05F);
  trial.hovers = hovers;
  trial.start_im_id = start;
  trial.touch_start_im_id = start + 5;
  trial.touch_end_im_id = start + 10;
  trial.end_im_id = start + 15;
  return trial;
}

// Truth: frames 0..59, four trials of 15 frames (touching frames 5..9 of each); trial 2
// hovers at frames 32..34. Zones 1, 2 (neighbours) and 3 (apart).
TouchTruth ThreeZoneTruth() {
  TouchTruth truth;
  truth.participant = 1;
  truth.n_zones = 3;
  truth.zones = ZoneSet({{1, "zone 1", Sector(0.0F, 0.5F, 0.0F, 0.08F)},
                         {2, "zone 2", Sector(0.5F, 1.0F, 0.0F, 0.08F)},
                         {3, "zone 3", Sector(1.5F, 2.0F, 0.0F, 0.08F)}});
  truth.trials = {Trial(0, 1, 0, false), Trial(1, 2, 15, false), Trial(2, 1, 30, true), Trial(3, 3, 45, false)};
  for (std::int64_t f = 0; f < 60; ++f) {
    TouchTruthFrame frame;
    frame.im_id = f;
    frame.timestamp_s = static_cast<double>(f) / 30.0;
    const TouchTrial& trial = truth.trials[static_cast<std::size_t>(f / 15)];
    frame.trial_index = trial.trial_index;
    frame.instructed_zone_id = trial.zone_id;
    frame.touching = f >= trial.touch_start_im_id && f < trial.touch_end_im_id;
    frame.hovering = f >= 32 && f <= 34;
    if (frame.touching) {
      frame.contact_model_m = trial.contact_model_m;
      frame.touched_zone_id = trial.zone_id;
    }
    truth.frames.push_back(frame);
  }
  return truth;
}

// Detections of ThreeZoneTruth, frame 59 left out:
// trial 0 (zone 1): down at 6 in zone 1, touching 6..9, contact 5 mm off       → correct, latency 1
// trial 1 (zone 2): down at 22 in zone 1, up at 23, down at 24; contact exact   → neighbour error, 1 spurious, latency 2
// trial 2 (zone 1): hover touch at 33 in zone 2 (down, up), down at 36, touching 36..39, 10 mm off
//                                                                               → neighbour error, 1 spurious, latency 1
// trial 3 (zone 3): nothing                                                     → false negative, latency missed
std::string ThreeZoneEvents(const TouchTruth& truth) {
  std::map<std::int64_t, Detected> frames;
  const auto touch = [&](std::int64_t f, int zone, const Eigen::Vector3f& offset_m) {
    const TouchTrial& trial = truth.trials[static_cast<std::size_t>(f / 15)];
    frames[f].touching = true;
    frames[f].zone_id = zone;
    frames[f].contact_model_m = trial.contact_model_m + offset_m;
  };
  for (std::int64_t f = 6; f <= 9; ++f) touch(f, 1, Vec(0.003F, 0.0F, 0.004F));
  frames[6].events = {{"touch_down", 1}};
  frames[8].events = {{"touch_hold", 1}};
  frames[10].events = {{"touch_up", 1}};
  touch(22, 1, Vec(0.0F, 0.0F, 0.0F));
  touch(24, 1, Vec(0.0F, 0.0F, 0.0F));
  frames[22].events = {{"touch_down", 1}};
  frames[23].events = {{"touch_up", 1}};
  frames[24].events = {{"touch_down", 1}};
  frames[25].events = {{"touch_up", 1}};
  touch(33, 2, Vec(0.0F, 0.0F, 0.0F));
  frames[33].events = {{"touch_down", 2}};
  frames[34].events = {{"touch_up", 2}};
  for (std::int64_t f = 36; f <= 39; ++f) touch(f, 1, Vec(0.0F, 0.006F, 0.008F));
  frames[36].events = {{"touch_down", 1}};
  frames[40].events = {{"touch_up", 1}};
  std::string text;
  for (std::int64_t f = 0; f < 59; ++f) text += TrackLine(f, frames[f]);
  return text;
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

TEST(EvaluateTouches, EveryFigureOfAHandMadeScene) {
  const fs::path folder = ScratchDir("touch_eval_scene");
  const TouchTruth truth = ThreeZoneTruth();
  WriteText(folder / "events.jsonl", ThreeZoneEvents(truth));
  const std::vector<TouchFrameRecord> detected = ReadTrackTouches(folder / "events.jsonl");
  ASSERT_EQ(detected.size(), 59U);
  EXPECT_TRUE(detected[6].touching);
  EXPECT_EQ(detected[6].zone_id, 1);
  ASSERT_EQ(detected[6].events.size(), 1U);  // object 2's events are not object 1's
  EXPECT_EQ(detected[6].events[0].type, TouchEventType::kDown);
  EXPECT_DOUBLE_EQ(detected[6].events[0].duration_s, 0.1);
  EXPECT_FALSE(detected[0].touching);

  const TouchEvaluation evaluation = EvaluateTouches({{detected, truth}});
  EXPECT_EQ(evaluation.n_truth_frames, 60U);
  EXPECT_EQ(evaluation.n_frames_missing, 1U);
  ASSERT_EQ(evaluation.conditions.size(), 1U);
  const TouchConditionResult& r = evaluation.conditions[0];
  EXPECT_EQ(r.n_zones, 3);
  EXPECT_EQ(r.zone_ids, (std::vector<int>{1, 2, 3}));
  // Rows instructed 1, 2, 3; columns detected 1, 2, 3, other, none.
  EXPECT_EQ(r.contingency, (std::vector<std::vector<std::size_t>>{{1, 1, 0, 0, 0}, {1, 0, 0, 0, 0}, {0, 0, 0, 0, 1}}));
  EXPECT_EQ(r.n_trials, 4U);
  EXPECT_DOUBLE_EQ(r.Accuracy(), 0.25);
  EXPECT_DOUBLE_EQ(r.FalseNegativeShare(), 0.25);
  EXPECT_DOUBLE_EQ(r.WrongZoneShare(), 0.5);
  EXPECT_DOUBLE_EQ(r.NeighbourShare(), 0.5);
  EXPECT_DOUBLE_EQ(r.NeighbourShareOfWrong().value(), 1.0);
  // Hover: 3 frames, one detected touching.
  EXPECT_EQ(r.n_hover_frames, 3U);
  EXPECT_DOUBLE_EQ(r.HoverFalseTouchShare().value(), 1.0 / 3.0);
  EXPECT_EQ(r.n_hover_early_touch_downs, 0U);  // the hover's touch ended before the contact
  // Spurious: trial 1's second down, trial 2's down in its touch after the hover's.
  EXPECT_EQ(r.n_held_touches, 4U);
  EXPECT_EQ(r.n_spurious_downs, 2U);
  EXPECT_DOUBLE_EQ(r.SpuriousPer100Held().value(), 50.0);
  // Latency 1, 2, 1 frames; trial 3 never.
  const SummaryStats latency = r.Latency();
  EXPECT_EQ(latency.n, 3U);
  EXPECT_DOUBLE_EQ(latency.median, 1.0);
  EXPECT_DOUBLE_EQ(latency.mean, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(latency.max, 2.0);
  EXPECT_EQ(r.n_latency_missed, 1U);
  // On time: within 2 frames trials 0, 1 and 2 of the 4 held (trial 3, never detected, is
  // late); within 1 frame trials 0 and 2; within 0 none.
  EXPECT_DOUBLE_EQ(r.OnTimeShare(2).value(), 0.75);
  EXPECT_DOUBLE_EQ(r.OnTimeShare(1).value(), 0.5);
  EXPECT_DOUBLE_EQ(r.OnTimeShare(0).value(), 0.0);
  // Contact: 4 frames 5 mm off, 2 exact, 4 frames 10 mm off: median 5, mean 60 / 10.
  const SummaryStats contact = r.ContactError();
  EXPECT_EQ(contact.n, 10U);
  EXPECT_NEAR(contact.median, 5.0, 1e-3);
  EXPECT_NEAR(contact.mean, 6.0, 1e-3);
}

TEST(EvaluateTouches, AHoverTouchHeldOnIntoTheContactIsAnEarlyTouchDown) {
  // Trial 2 hovers at 32..34 and touches from 35: detected touching 33..39 in zone 1, as one
  // touch or, with a frame `gap` not touching, as two.
  const TouchTruth truth = ThreeZoneTruth();
  const fs::path folder = ScratchDir("touch_eval_early");
  const auto evaluate = [&](std::optional<std::int64_t> gap) {
    std::string text;
    for (std::int64_t f = 0; f < 60; ++f) {
      Detected d;
      d.touching = f >= 33 && f <= 39 && f != gap;
      if (d.touching) {
        d.zone_id = 1;
        d.contact_model_m = truth.trials[2].contact_model_m;
      }
      if (f == 33 || (gap && f == *gap + 1)) d.events = {{"touch_down", 1}};
      if (f == 40 || f == gap) d.events = {{"touch_up", 1}};
      text += TrackLine(f, d);
    }
    WriteText(folder / "events.jsonl", text);
    return EvaluateTouches({{ReadTrackTouches(folder / "events.jsonl"), truth}}).conditions.at(0);
  };
  const TouchConditionResult held = evaluate(std::nullopt);
  EXPECT_EQ(held.n_hover_false_touches, 2U);
  EXPECT_EQ(held.n_hover_early_touch_downs, 2U);
  EXPECT_DOUBLE_EQ(held.HoverEarlyShareOfFalse().value(), 1.0);
  EXPECT_EQ(held.n_spurious_downs, 0U);

  const TouchConditionResult broken = evaluate(34);  // the hover's touch ends in the hover
  EXPECT_EQ(broken.n_hover_false_touches, 1U);
  EXPECT_EQ(broken.n_hover_early_touch_downs, 0U);
  EXPECT_DOUBLE_EQ(broken.HoverEarlyShareOfFalse().value(), 0.0);
}

TEST(EvaluateTouches, AggregatesPerConditionAndOverall) {
  const TouchTruth three = ThreeZoneTruth();
  const fs::path folder = ScratchDir("touch_eval_conditions");
  WriteText(folder / "events.jsonl", ThreeZoneEvents(three));
  const std::vector<TouchFrameRecord> detected = ReadTrackTouches(folder / "events.jsonl");
  // A one-zone scene: the first trial only, detected right (the down at 6); a second copy
  // of the three-zone scene of another participant, all detected as none.
  TouchTruth one = three;
  one.n_zones = 1;
  one.zones = ZoneSet({{1, "zone 1", Sector(0.0F, 1.0F, 0.0F, 0.08F)}});
  one.trials.resize(1);
  one.frames.resize(15);
  std::vector<TouchFrameRecord> nothing;
  for (const TouchTruthFrame& frame : three.frames) nothing.push_back({frame.im_id, frame.timestamp_s, false, kNoZone, {}, {}});
  const TouchEvaluation evaluation = EvaluateTouches({{detected, three}, {detected, one}, {nothing, three}});
  ASSERT_EQ(evaluation.conditions.size(), 2U);
  EXPECT_EQ(evaluation.conditions[0].n_zones, 1);
  EXPECT_EQ(evaluation.conditions[0].n_trials, 1U);
  EXPECT_DOUBLE_EQ(evaluation.conditions[0].Accuracy(), 1.0);
  const TouchConditionResult& r3 = evaluation.conditions[1];
  EXPECT_EQ(r3.n_scenes, 2U);
  EXPECT_EQ(r3.n_trials, 8U);
  EXPECT_DOUBLE_EQ(r3.Accuracy(), 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(r3.FalseNegativeShare(), 5.0 / 8.0);
  // Scene accuracies 0.25 and 0: SD = sqrt(2 × 0.125² / 1).
  EXPECT_NEAR(r3.AccuracySdOverScenes(), std::sqrt(2.0 * 0.125 * 0.125), 1e-12);
  EXPECT_EQ(r3.contingency[2][4], 2U);
  EXPECT_EQ(evaluation.overall.n_trials, 9U);
  EXPECT_EQ(evaluation.overall.n_correct, 2U);
  EXPECT_EQ(evaluation.overall.n_scenes, 3U);
  EXPECT_EQ(evaluation.n_frames_missing, 1U + 0U + 0U);
}

TEST(ReadTrackTouches, NamesTheFileLineAndFieldOfEveryError) {
  const fs::path folder = ScratchDir("touch_eval_errors");
  const fs::path file = folder / "events.jsonl";
  const std::string f = file.string();
  const std::string good = TrackLine(0, Detected{});
  const auto error_of = [&](const std::string& second_line) {
    WriteText(file, good + second_line + "\n");
    return ErrorMessage([&] { (void)ReadTrackTouches(file); });
  };
  EXPECT_EQ(ErrorMessage([&] { (void)ReadTrackTouches(folder / "missing.jsonl"); }),
            (folder / "missing.jsonl").string() + ": cannot open the file for reading");
  EXPECT_EQ(error_of("{\"frame\": 1, "), f + ": line 2: expected one JSON object per line (track --out)");
  EXPECT_EQ(error_of("{\"objects\": []}"), f + ": line 2: frame: missing; expected an integer ≥ 0");
  EXPECT_EQ(error_of("{\"frame\": 0, \"objects\": []}"),
            f + ": line 2: frame: 0 is not after the previous line's 0; expected increasing frames");
  EXPECT_EQ(error_of("{\"frame\": 1, \"objects\": {}}"), f + ": line 2: objects: expected an array");
  EXPECT_EQ(error_of("{\"frame\": 1, \"objects\": [{\"id\": 1, \"touch\": {\"touching\": 1, \"zone_id\": 1}}]}"),
            f + ": line 2: objects[0]: touch: touching: expected true or false");
  EXPECT_EQ(error_of("{\"frame\": 1, \"objects\": [{\"id\": 1, \"touch\": {\"touching\": true, \"zone_id\": -2}}]}"),
            f + ": line 2: objects[0]: touch: zone_id: -2 is out of range; expected an integer ≥ -1");
  EXPECT_EQ(error_of("{\"frame\": 1, \"objects\": [{\"id\": 1, \"touch\": {\"touching\": true, \"zone_id\": 1, "
                     "\"contact_model_mm\": [1, 2]}}]}"),
            f + ": line 2: objects[0]: touch: contact_model_mm: expected an array of 3 finite numbers (mm) or null");
  EXPECT_EQ(error_of("{\"frame\": 1, \"objects\": [], \"events\": [{\"type\": \"tap\", \"object\": 1}]}"),
            f + ": line 2: events[0]: type: 'tap' is not a touch event; expected touch_down, touch_hold or touch_up");
  EXPECT_EQ(error_of("{\"frame\": 1, \"objects\": [], \"events\": [{\"type\": \"touch_up\", \"object\": 1}]}"),
            f + ": line 2: events[0]: zone_id: missing; expected an integer ≥ -1");
  EXPECT_EQ(ErrorMessage([&] {
              WriteText(file, "{\"end_of_sequence\": true, \"events\": []}\n");
              (void)ReadTrackTouches(file);
            }),
            f + ": line 1: end_of_sequence: before any frame; expected it on the last line");
  // An object without "touch" (not tracked) is not touching; blank lines are skipped; the
  // end-of-sequence line's events join the last frame's.
  WriteText(file, good + "\n{\"frame\": 1, \"objects\": [{\"id\": 1, \"state\": \"lost\"}]}\n" +
                      "{\"end_of_sequence\": true, \"timestamp_s\": 0.1, \"events\": [{\"type\": \"touch_up\", \"object\": 1, "
                      "\"zone_id\": 2}]}\n");
  const std::vector<TouchFrameRecord> read = ReadTrackTouches(file);
  ASSERT_EQ(read.size(), 2U);
  EXPECT_FALSE(read[1].touching);
  ASSERT_EQ(read[1].events.size(), 1U);
  EXPECT_EQ(read[1].events[0].type, TouchEventType::kUp);
  EXPECT_EQ(read[1].events[0].zone_id, 2);
}

// Found by fuzz/touch_truth_fuzzer: a trial whose touch range ends near the largest im_id
// made the latency search walk every frame id of the range (a hang). Read back from the file
// as eval-touch does, the evaluation finishes at once with the figures of the short range.
TEST(EvaluateTouches, AHugeTouchRangeInTheTruthFileDoesNotStall) {
  const fs::path folder = ScratchDir("touch_eval_huge_range");
  const TouchTruth short_truth = ThreeZoneTruth();
  WriteText(folder / "events.jsonl", ThreeZoneEvents(short_truth));
  const std::vector<TouchFrameRecord> detected = ReadTrackTouches(folder / "events.jsonl");
  for (const std::size_t trial : {std::size_t{2}, std::size_t{3}}) {  // found touching at 36 / never touched
    TouchTruth truth = short_truth;
    truth.trials[trial].touch_end_im_id = std::numeric_limits<std::int64_t>::max() - 1;
    truth.trials[trial].end_im_id = std::numeric_limits<std::int64_t>::max();
    const fs::path file = folder / ("touch_gt_" + std::to_string(trial) + ".json");
    WriteTouchTruth(file, truth);
    const TouchEvaluation evaluation = EvaluateTouches({{detected, ReadTouchTruth(file)}});
    ASSERT_EQ(evaluation.conditions.size(), 1U);
    const SummaryStats latency = evaluation.conditions[0].Latency();
    EXPECT_EQ(latency.n, 3U) << "trial " << trial;
    EXPECT_DOUBLE_EQ(latency.mean, 4.0 / 3.0) << "trial " << trial;
    EXPECT_EQ(evaluation.conditions[0].n_latency_missed, 1U) << "trial " << trial;
  }
}

}  // namespace
}  // namespace touchtrack
