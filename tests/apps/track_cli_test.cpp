// `touchtrack track` and `touchtrack demo`, run as a user runs them: JSON lines per frame,
// the TUM and BOP files, several objects, the start from the truth, the real visp-castle
// sequence, and one-line errors for bad input.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/trajectory.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::CommandRun;

using testing::Quoted;

using testing::JsonLines;
class TrackCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-track-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandRun Run(const std::string& arguments) { return testing::RunTouchtrack(arguments, dir_ / "run"); }
  fs::path SimulateMug(int n_frames) {
    const CommandRun run = Run("simulate static -o " + Quoted(dir_ / "data") +
                               " --object mug --set sim.static_scene.n_frames=" + std::to_string(n_frames));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return dir_ / "data" / "test" / "000001";
  }
  fs::path dir_;
};

TEST_F(TrackCliTest, WritesJsonLinesATumTrajectoryAndBopResults) {
  const fs::path scene = SimulateMug(4);
  const CommandRun run = Run("track --model mug --input " + Quoted(scene) + " --no-cache --out " + Quoted(dir_ / "t.jsonl") +
                             " --tum " + Quoted(dir_ / "t.txt") + " --bop-csv " + Quoted(dir_ / "t.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("tracked 4 frames"), std::string::npos) << run.err;
  const std::vector<nlohmann::json> records = JsonLines(dir_ / "t.jsonl");
  ASSERT_EQ(records.size(), 4U);
  int detected_frame = -1;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const nlohmann::json& r = records[i];
    EXPECT_EQ(r.at("frame"), static_cast<int>(i));
    EXPECT_EQ(r.at("space"), "thesis");
    ASSERT_EQ(r.at("objects").size(), 1U);
    const nlohmann::json& o = r["objects"][0];
    EXPECT_EQ(o.at("id"), 1);
    EXPECT_EQ(o.at("model"), "mug");
    const bool after_detection = detected_frame >= 0 && static_cast<int>(i) == detected_frame + 1;
    if (o.at("detected").get<bool>()) detected_frame = static_cast<int>(i);
    if (i == 0) continue;  // found in the first frame or the next
    EXPECT_EQ(o.at("state"), "tracking") << r.dump();
    ASSERT_TRUE(o.at("valid").get<bool>());
    EXPECT_LT(o["translation_mm"][2].get<double>(), -900.0);  // in front of the camera: negative Z in the thesis' space
    EXPECT_GT(o.at("quality").get<double>(), 0.45);
    for (const char* flag : {"ambiguous", "turned", "jumped"}) EXPECT_TRUE(o.at(flag).is_boolean()) << flag;
    // The frame after the detection's takes a corrected pose, not a followed one.
    if (after_detection) {
      EXPECT_TRUE(o.at("jumped").get<bool>()) << r.dump();
    }
  }
  EXPECT_GE(detected_frame, 0);
  const std::vector<TumPose> trajectory = ReadTumTrajectory(dir_ / "t.txt");
  EXPECT_GE(trajectory.size(), 3U);
  std::stringstream csv(testing::ReadFile(dir_ / "t.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "scene_id,im_id,obj_id,score,R,t,time");
  std::size_t n_rows = 0;
  for (std::string line; std::getline(csv, line);) n_rows += line.rfind("1,", 0) == 0 ? 1U : 0U;
  EXPECT_EQ(n_rows, trajectory.size());
}

TEST_F(TrackCliTest, SeveralModelsEachGetAnIdAndStartFromTheTruth) {
  const fs::path scene = SimulateMug(2);
  // The duck is not in the scene: it stays undetected while the mug is tracked from frame 0.
  const CommandRun run = Run("track --model mug --model duck --init truth --input " + Quoted(scene) +
                             " --no-cache --out " + Quoted(dir_ / "t.jsonl") + " --tum " + Quoted(dir_ / "poses.txt"));
  EXPECT_EQ(run.exit_code, 2) << run.err;  // the duck has no ground truth in this scene
  EXPECT_NE(run.err.find("has no ground truth of obj_id 2"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "t.jsonl")) << "a run stopped before its first frame leaves no empty --out";

  const CommandRun tracked = Run("track --model mug --model duck --input " + Quoted(scene) + " --no-cache --out " +
                                 Quoted(dir_ / "t.jsonl") + " --tum " + Quoted(dir_ / "poses.txt"));
  ASSERT_EQ(tracked.exit_code, 0) << tracked.err;
  const std::vector<nlohmann::json> records = JsonLines(dir_ / "t.jsonl");
  ASSERT_EQ(records.size(), 2U);
  const nlohmann::json& last = records.back()["objects"];
  ASSERT_EQ(last.size(), 2U);
  EXPECT_EQ(last[0].at("id"), 1);
  EXPECT_EQ(last[0].at("state"), "tracking");
  EXPECT_EQ(last[1].at("id"), 2);
  EXPECT_EQ(last[1].at("model"), "duck");
  EXPECT_FALSE(last[1].at("valid").get<bool>());
  EXPECT_TRUE(fs::exists(dir_ / "poses.mug.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "poses.duck.txt"));
}

TEST_F(TrackCliTest, AnExistingOutputIsNeverOverwrittenWithoutOverwrite) {
  const fs::path scene = SimulateMug(2);
  const std::string track = "track --model mug --no-cache --input " + Quoted(scene);
  const std::string kept = "{\"a session\": \"recorded live\"}\n";
  for (const std::string flag : {"--out", "--events", "--tum", "--bop-csv"}) {
    const fs::path file = dir_ / (flag.substr(2) + ".out");
    { std::ofstream(file) << kept; }
    const CommandRun refused = Run(track + " " + flag + " " + Quoted(file));
    EXPECT_EQ(refused.exit_code, 2) << flag << "\n" << refused.err;
    EXPECT_EQ(refused.err, "touchtrack: " + file.string() + ": (" + flag +
                               ") exists; expected a new file (nothing is overwritten; --overwrite replaces it)\n");
    EXPECT_EQ(testing::ReadFile(file), kept) << flag;

    const CommandRun replaced = Run(track + " " + flag + " " + Quoted(file) + " --overwrite");
    ASSERT_EQ(replaced.exit_code, 0) << flag << "\n" << replaced.err;
    EXPECT_NE(testing::ReadFile(file), kept) << flag;
  }
  const CommandRun same = Run(track + " --out " + Quoted(dir_ / "t.jsonl") + " --events " + Quoted(dir_ / "run" / ".." / "t.jsonl"));
  EXPECT_EQ(same.exit_code, 2) << same.err;
  EXPECT_NE(same.err.find("is given to both --out and --events; expected a file for each"), std::string::npos) << same.err;
  EXPECT_FALSE(fs::exists(dir_ / "t.jsonl"));
}

TEST_F(TrackCliTest, TheTruthTrackerReportsEachFramesGroundTruthPose) {
  // A moving mug (the track study's train, 11 frames): every BOP row is that frame's scene_gt pose.
  const CommandRun simulated = Run("simulate track-study -o " + Quoted(dir_ / "data") +
                                   " --object mug --set sim.track_study.laps=0.02 --set sim.track_study.n_orientations=1"
                                   " --set sim.track_study.n_directions=1");
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  const fs::path scene = dir_ / "data" / "test" / "000001";
  const CommandRun run = Run("track --model mug --tracker truth --no-cache --input " + Quoted(scene) + " --bop-csv " +
                             Quoted(dir_ / "t.csv") + " --out " + Quoted(dir_ / "t.jsonl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json truth = nlohmann::json::parse(testing::ReadFile(scene / "scene_gt.json"));
  std::stringstream csv(testing::ReadFile(dir_ / "t.csv"));
  std::string line;
  std::getline(csv, line);  // the header
  std::size_t n_rows = 0;
  double first_x_mm = 0.0;
  double last_x_mm = 0.0;
  for (; std::getline(csv, line); ++n_rows) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    int scene_id = 0;
    int im_id = 0;
    int obj_id = 0;
    double score = 0.0;
    row >> scene_id >> im_id >> obj_id >> score;
    const nlohmann::json& gt = truth.at(std::to_string(im_id)).at(0);
    for (int k = 0; k < 9; ++k) {
      double r = 0.0;
      row >> r;
      EXPECT_NEAR(r, gt.at("cam_R_m2c")[k].get<double>(), 1e-6) << "frame " << im_id;
    }
    for (int k = 0; k < 3; ++k) {
      double t = 0.0;
      row >> t;
      EXPECT_NEAR(t, gt.at("cam_t_m2c")[k].get<double>(), 1e-3) << "frame " << im_id;
      if (k == 0) (n_rows == 0 ? first_x_mm : last_x_mm) = t;
    }
    EXPECT_EQ(obj_id, 1);
    EXPECT_EQ(score, 1.0);
  }
  EXPECT_EQ(n_rows, truth.size());
  EXPECT_GT(std::abs(last_x_mm - first_x_mm), 1.0) << "the mug should move";
  for (const nlohmann::json& r : JsonLines(dir_ / "t.jsonl")) EXPECT_EQ(r["objects"][0].at("state"), "tracking") << r.dump();

  const CommandRun live = Run("track --model mug --tracker truth --no-cache --input sim://static");
  EXPECT_EQ(live.exit_code, 2);
  EXPECT_EQ(live.err,
            "touchtrack: --tracker truth: a live source (sim://static) has no ground truth; expected a sequence folder, or "
            "--sim-unpaced (the scene as a recorded sequence)\n");
}

TEST_F(TrackCliTest, BadInputIsOneLine) {
  const fs::path scene = SimulateMug(1);
  for (const std::string& bad : {std::string(" --init sideways"), std::string(" --plane 1,2"), std::string(" --space up"),
                                 std::string(" --set track.tracker.no_such=1")}) {
    const CommandRun run = Run("track --model mug --no-cache --input " + Quoted(scene) + bad);
    EXPECT_EQ(run.exit_code, 2) << bad << "\n" << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << bad << "\n" << run.err;
  }
}

TEST_F(TrackCliTest, FollowsTheRealCastleSequenceFromItsFirstPose) {
  const fs::path data = testing::SharedDataDir() / "real" / "visp-castle";
  TOUCHTRACK_REQUIRE_PATH(data);
  const CommandRun run = Run("track --model " + Quoted(data / "models" / "obj_000001.ply") + " --input " +
                             Quoted(data / "test" / "000001") + " --init truth --no-cache --out " + Quoted(dir_ / "t.jsonl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> records = JsonLines(dir_ / "t.jsonl");
  ASSERT_EQ(records.size(), 30U);
  for (const nlohmann::json& r : records) {
    EXPECT_EQ(r["objects"][0].at("state"), "tracking") << r.dump();
    EXPECT_GT(r["objects"][0].value("quality", 0.0), 0.45) << r.dump();
  }
}

TEST_F(TrackCliTest, DemoTracksTheMugAndPrintsTheThesisTable) {
  const CommandRun run = Run("demo --laps 0.1 --no-cache");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* expected : {"touchtrack demo: the mug on the thesis' track", "tracked in ", "axis   mean |error|",
                               "rotation θ (Eq. 4.2)", "speed (this machine): tracking"}) {
    EXPECT_NE(run.out.find(expected), std::string::npos) << expected << "\n" << run.out;
  }
  const CommandRun bad = Run("demo --object teapot");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "touchtrack: --object: 'teapot' is not built in; expected mug or duck\n");
}

}  // namespace
}  // namespace touchtrack
