// `touchtrack eval-touch`: hand-made `track --out` lines against a touch_gt.json written by
// io, given twice (pairs aggregate per condition): the printed table, the JSON figures, the
// SVG picture, the warning for frames missing from the events, and bad input as one line
// with exit code 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/touch_truth.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::Quoted;
using testing::RunTouchtrack;

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

CylinderSectorZone Sector(float angle_min_rad, float angle_max_rad) {
  CylinderSectorZone sector;
  sector.angle_min_rad = angle_min_rad;
  sector.angle_max_rad = angle_max_rad;
  sector.height_min_m = 0.0075F;
  sector.height_max_m = 0.0875F;
  sector.radius_min_m = 0.036F;
  sector.radius_max_m = 0.06F;
  return sector;
}

// Two zones side by side, two trials of 15 frames (touching frames 5..9 of each).
TouchTruth TwoZoneTruth() {
  TouchTruth truth;
  truth.participant = 1;
  truth.n_zones = 2;
  truth.description = "hand-made";
  truth.finger_radius_m = 0.008F;
  truth.hover_height_m = 0.01F;
  truth.zones = ZoneSet({{1, "zone 1", Sector(-2.0F, -1.5F)}, {2, "zone 2", Sector(-1.5F, -1.0F)}});
  for (int i = 0; i < 2; ++i) {
    TouchTrial trial;
    trial.trial_index = i;
    trial.zone_id = i + 1;
    trial.contact_model_m = Eigen::Vector3f(0.01F, -0.04F, 0.05F);
    trial.start_im_id = 15 * i;
    trial.touch_start_im_id = 15 * i + 5;
    trial.touch_end_im_id = 15 * i + 10;
    trial.end_im_id = 15 * i + 15;
    truth.trials.push_back(trial);
  }
  for (std::int64_t f = 0; f < 30; ++f) {
    TouchTruthFrame frame;
    frame.im_id = f;
    frame.timestamp_s = static_cast<double>(f) / 30.0;
    const TouchTrial& trial = truth.trials[static_cast<std::size_t>(f / 15)];
    frame.trial_index = trial.trial_index;
    frame.instructed_zone_id = trial.zone_id;
    frame.touching = f >= trial.touch_start_im_id && f < trial.touch_end_im_id;
    if (frame.touching) {
      frame.contact_model_m = trial.contact_model_m;
      frame.touched_zone_id = trial.zone_id;
    }
    truth.frames.push_back(frame);
  }
  return truth;
}

// Trial 0: down at 5 in zone 1, touching 5..9, contact 3 mm off. Trial 1: down at 21 in
// zone 1 (the neighbour), touching 21..24, contact exact. Frame 29 is left out.
std::string Events() {
  std::string text;
  for (int f = 0; f < 29; ++f) {
    const bool touching = (f >= 5 && f <= 9) || (f >= 21 && f <= 24);
    const std::string contact = f < 15 ? "[13, -40, 50]" : "[10, -40, 50]";
    text += "{\"frame\": " + std::to_string(f) + ", \"timestamp_s\": 0, \"objects\": [{\"id\": 1, \"touch\": {\"touching\": " +
            (touching ? "true" : "false") + ", \"zone_id\": " + (touching ? "1" : "-1") +
            ", \"contact_model_mm\": " + (touching ? contact : "null") + "}}], \"events\": [";
    if (f == 5 || f == 21) text += "{\"type\": \"touch_down\", \"object\": 1, \"zone_id\": 1, \"contact_model_mm\": " + contact + "}";
    if (f == 10 || f == 25) text += "{\"type\": \"touch_up\", \"object\": 1, \"zone_id\": 1}";
    text += "]}\n";
  }
  return text;
}

class EvalTouchCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-eval-touch-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "scene");
    WriteTouchTruth(dir_ / "scene" / "touch_gt.json", TwoZoneTruth());
    WriteText(dir_ / "events.jsonl", Events());
  }
  fs::path dir_;
};

TEST_F(EvalTouchCliTest, TableJsonAndPicture) {
  const std::string pair = " --events " + Quoted(dir_ / "events.jsonl") + " --truth ";
  const auto run = RunTouchtrack("eval-touch" + pair + Quoted(dir_ / "scene") + pair + Quoted(dir_ / "scene" / "touch_gt.json") +
                                     " --json " + Quoted(dir_ / "touch.json") + " --picture " + Quoted(dir_ / "table.svg"),
                                 dir_ / "run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "touchtrack: warning: 2 of 60 truth frames have no line in the events; counted as not touching\n");
  EXPECT_NE(run.out.find("2 zones: 4 trials in 2 scenes"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("accuracy (%, ± SD over scenes)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("50.0 ± 0.0"), std::string::npos) << run.out;

  std::ifstream in(dir_ / "touch.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["n_scenes"], 2);
  EXPECT_EQ(report["n_frames_missing"], 2);
  ASSERT_EQ(report["conditions"].size(), 1U);
  const nlohmann::json& c = report["conditions"][0];
  EXPECT_EQ(c["n_zones"], 2);
  EXPECT_EQ(c["n_trials"], 4);
  EXPECT_DOUBLE_EQ(c["accuracy"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(c["false_negatives"].get<double>(), 0.0);
  EXPECT_EQ(c["n_neighbour_zone"], 2);
  EXPECT_DOUBLE_EQ(c["neighbour_share_of_wrong_zone"].get<double>(), 1.0);
  EXPECT_EQ(c["contingency"]["columns"], nlohmann::json::parse(R"([1, 2, "other", "none"])"));
  EXPECT_EQ(c["contingency"]["rows"][0]["detected"], nlohmann::json::parse("[2, 0, 0, 0]"));
  EXPECT_EQ(c["contingency"]["rows"][1]["detected"], nlohmann::json::parse("[2, 0, 0, 0]"));
  EXPECT_TRUE(c["hover"]["share"].is_null());  // no hover frames
  EXPECT_EQ(c["spurious"]["extra_touch_downs"], 0);
  EXPECT_DOUBLE_EQ(c["latency_frames"]["median"].get<double>(), 0.5);  // 0, 1, 0, 1
  EXPECT_DOUBLE_EQ(c["latency_frames"]["max"].get<double>(), 1.0);
  EXPECT_EQ(c["contact_error_mm"]["n"], 18);  // (5 + 4) frames × 2
  EXPECT_NEAR(c["contact_error_mm"]["mean"].get<double>(), 3.0 * 10.0 / 18.0, 1e-3);
  EXPECT_NEAR(c["contact_error_mm"]["median"].get<double>(), 3.0, 1e-3);

  const std::string svg = testing::ReadFile(dir_ / "table.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find("2 zones: 50.0 % correct"), std::string::npos);
}

TEST_F(EvalTouchCliTest, BadInputIsOneLineAndExitCode2) {
  auto run = RunTouchtrack("eval-touch --events " + Quoted(dir_ / "events.jsonl") + " --events " + Quoted(dir_ / "events.jsonl") +
                               " --truth " + Quoted(dir_ / "scene"),
                           dir_ / "count");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: eval-touch: 2 --events but 1 --truth; expected one --truth per --events, in order\n");
  run = RunTouchtrack("eval-touch --events " + Quoted(dir_ / "events.jsonl") + " --truth " + Quoted(dir_), dir_ / "folder");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + dir_.string() +
                         ": has no touch_gt.json; expected a touch-study scene folder or a touch_gt.json\n");
  WriteText(dir_ / "bad.jsonl", Events() + "{\"frame\": 40, \"objects\": [{\"id\": 1, \"touch\": {\"touching\": \"yes\"}}]}\n");
  run = RunTouchtrack("eval-touch --events " + Quoted(dir_ / "bad.jsonl") + " --truth " + Quoted(dir_ / "scene"), dir_ / "bad");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + (dir_ / "bad.jsonl").string() +
                         ": line 30: objects[0]: touch: touching: expected true or false\n");
}

}  // namespace
}  // namespace touchtrack
