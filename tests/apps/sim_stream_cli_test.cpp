// `touchtrack track --input sim://SCENARIO --sim-scene N --sim-unpaced` (a simulated scene read
// as a recorded sequence) against the oracle of the same scene written by `touchtrack
// simulate` and tracked from its folder; `simulate --truth-only`, whose ground truth scores
// the streamed run; and the one-line errors of the sim:// flags.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_touchtrack.h"
#include "test_paths.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::CommandRun;
using testing::JsonLines;
using testing::Quoted;

// A tiny touch study: one participant touching the one zone once, held 0.5 s (about 110
// frames, one scene).
const std::vector<std::string> kStudySettings = {
    "sim.touch_study.n_participants=1", "sim.touch_study.touches_per_zone=1", "sim.touch_study.hold_s=0.5",
    "sim.touch_study.pause_s=0.5",      "sim.touch_study.condition_2_zones=false",
    "sim.touch_study.condition_4_zones=false", "sim.touch_study.condition_6_zones=false"};

std::string Settings(const std::string& flag) {
  std::string arguments;
  for (const std::string& setting : kStudySettings) arguments += " " + flag + " " + setting;
  return arguments;
}

// A track line without what depends on the clock (timings_ms, each object's and touch's time_ms).
nlohmann::json WithoutTimings(nlohmann::json line) {
  line.erase("timings_ms");
  if (line.contains("objects")) {
    for (nlohmann::json& object : line["objects"]) {
      object.erase("time_ms");
      if (object.contains("touch")) object["touch"].erase("time_ms");
    }
  }
  return line;
}

class SimStreamCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-sim-stream-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandRun Run(const std::string& arguments) { return testing::RunTouchtrack(arguments, dir_ / "run"); }
  // The study written by `simulate` into dir_/name (images or, with " --truth-only", none).
  fs::path Simulate(const std::string& name, const std::string& extra = "") {
    const CommandRun run = Run("simulate touch-study -o " + Quoted(dir_ / name) + Settings("--set") + extra);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return dir_ / name;
  }
  // track of the study's mug with its one-zone layout, from `input` (a folder or sim://…).
  CommandRun Track(const std::string& input, const std::string& tracker, const fs::path& out) {
    return Run("track --model " + Quoted(dir_ / "study" / "models" / "obj_000001.ply") + " --zones " +
               Quoted(testing::RepoDataDir() / "zones" / "mug_1.json") + " --color 25,40,110 --no-cache --tracker " + tracker +
               " --input " + input + " --out " + Quoted(out));
  }
  static std::string Streamed() { return "sim://touch-study --sim-scene 1 --sim-unpaced" + Settings("--sim-set"); }
  fs::path dir_;
};

TEST_F(SimStreamCliTest, AStreamedSceneTracksExactlyAsItsWrittenFolder) {
  const fs::path scene = Simulate("study") / "test" / "000001";
  const std::size_t n_frames = nlohmann::json::parse(testing::ReadFile(scene / "frames.json")).size();
  ASSERT_GT(n_frames, 60U);
  for (const std::string& tracker : {std::string("truth"), std::string("default")}) {
    const CommandRun from_disk = Track(Quoted(scene), tracker, dir_ / ("disk-" + tracker + ".jsonl"));
    ASSERT_EQ(from_disk.exit_code, 0) << from_disk.err;
    const CommandRun streamed = Track(Streamed(), tracker, dir_ / ("stream-" + tracker + ".jsonl"));
    ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
    // Every frame, none dropped (a live sim:// source drops what the loop is too slow for).
    EXPECT_NE(streamed.err.find("tracked " + std::to_string(n_frames) + " frames"), std::string::npos) << streamed.err;

    const std::vector<nlohmann::json> disk_lines = JsonLines(dir_ / ("disk-" + tracker + ".jsonl"));
    const std::vector<nlohmann::json> stream_lines = JsonLines(dir_ / ("stream-" + tracker + ".jsonl"));
    ASSERT_EQ(stream_lines.size(), disk_lines.size()) << tracker;
    std::size_t n_frame_lines = 0;
    std::size_t n_touch_downs = 0;
    std::size_t n_tracking = 0;
    for (std::size_t i = 0; i < stream_lines.size(); ++i) {
      // Bit for bit the same frames and ground truth: the same poses, touches and events.
      EXPECT_EQ(WithoutTimings(stream_lines[i]), WithoutTimings(disk_lines[i])) << tracker << " line " << i;
      if (!stream_lines[i].contains("frame")) continue;
      EXPECT_EQ(stream_lines[i]["frame"], n_frame_lines) << tracker;  // frames numbered as their im_ids, in order
      ++n_frame_lines;
      n_tracking += stream_lines[i]["objects"][0]["state"] == "tracking" ? 1U : 0U;
      for (const nlohmann::json& event : stream_lines[i]["events"]) n_touch_downs += event["type"] == "touch_down" ? 1U : 0U;
    }
    EXPECT_EQ(n_frame_lines, n_frames) << tracker;
    EXPECT_EQ(n_touch_downs, 1U) << tracker << ": the one touch is found";
    if (tracker == "truth") {
      EXPECT_EQ(n_tracking, n_frames) << "the true pose in every frame";
    }
  }
}

TEST_F(SimStreamCliTest, TruthOnlyWritesTheSameGroundTruthWithoutImagesAndScoresAStreamedRun) {
  const fs::path full = Simulate("study");
  const fs::path truth_only = Simulate("truth-only", " --truth-only");
  const fs::path scene = truth_only / "test" / "000001";
  EXPECT_FALSE(fs::exists(scene / "depth"));
  EXPECT_FALSE(fs::exists(scene / "rgb"));
  for (const fs::path& file : {fs::path("test/000001/touch_gt.json"), fs::path("test/000001/scene_gt.json"),
                              fs::path("test/000001/frames.json"), fs::path("test/000001/scene_camera.json"),
                              fs::path("models/models_info.json"), fs::path("models/obj_000001.ply")}) {
    ASSERT_TRUE(fs::exists(truth_only / file)) << file;
    EXPECT_TRUE(testing::ReadFile(truth_only / file) == testing::ReadFile(full / file)) << file << " differs";
  }
  std::size_t n_entries = 0;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(truth_only)) {
    n_entries += 1;
    EXPECT_NE(entry.path().extension(), ".png") << entry.path();
  }
  EXPECT_LE(n_entries, 12U);  // models/ and test/000001/ with their few files

  // The streamed run scored against the images-free folder: as the folder's own run.
  const CommandRun tracked = Track(Streamed(), "truth", dir_ / "stream.jsonl");
  ASSERT_EQ(tracked.exit_code, 0) << tracked.err;
  const CommandRun from_disk = Track(Quoted(full / "test" / "000001"), "truth", dir_ / "disk.jsonl");
  ASSERT_EQ(from_disk.exit_code, 0) << from_disk.err;
  const CommandRun streamed_score = Run("eval-touch --events " + Quoted(dir_ / "stream.jsonl") + " --truth " + Quoted(scene) +
                                        " --json " + Quoted(dir_ / "stream-score.json"));
  ASSERT_EQ(streamed_score.exit_code, 0) << streamed_score.err;
  const CommandRun disk_score = Run("eval-touch --events " + Quoted(dir_ / "disk.jsonl") + " --truth " +
                                    Quoted(full / "test" / "000001") + " --json " + Quoted(dir_ / "disk-score.json"));
  ASSERT_EQ(disk_score.exit_code, 0) << disk_score.err;
  const nlohmann::json score = nlohmann::json::parse(testing::ReadFile(dir_ / "stream-score.json"));
  EXPECT_EQ(score, nlohmann::json::parse(testing::ReadFile(dir_ / "disk-score.json")));
  EXPECT_EQ(score["overall"]["n_trials"], 1);
}

TEST_F(SimStreamCliTest, ATruthOnlySceneIsNotReadAsASequence) {
  const fs::path scene = Simulate("study", " --truth-only") / "test" / "000001";
  const std::size_t n_frames = nlohmann::json::parse(testing::ReadFile(scene / "frames.json")).size();
  const CommandRun run = Track(Quoted(scene), "truth", dir_ / "t.jsonl");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + (scene / "depth").string() + ": has none of the " + std::to_string(n_frames) +
                         " depth images scene_camera.json lists (a scene of ground truth only, as `touchtrack simulate "
                         "--truth-only` writes?); expected depth/NNNNNN.png for every im_id\n");
  const CommandRun info = Run("info " + Quoted(scene));
  EXPECT_EQ(info.exit_code, 2);
  EXPECT_NE(info.err.find("has none of the"), std::string::npos) << info.err;
}

TEST_F(SimStreamCliTest, SimFlagsOutOfPlaceAreOneLineErrors) {
  const fs::path scene = Simulate("study", " --truth-only") / "test" / "000001";
  const std::string mug = " --model mug --no-cache";
  struct Case {
    std::string arguments;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"track" + mug + " --input sim://touch-study --sim-unpaced --sim-scene 2" + Settings("--sim-set"),
       "--sim-scene: 2 is not a scene of sim://touch-study; expected 1 (its scenes with these --sim-set settings)"},
      {"track" + mug + " --input sim://touch-study --sim-unpaced --sim-scene 0",
       "--sim-scene: 0 is not a scene of sim://touch-study; expected 1 to 64 (its scenes with these --sim-set settings)"},
      {"track" + mug + " --input sim://static --sim-scene 2",
       "--sim-scene: 2 is not a scene of sim://static; expected 1 (its scenes with these --sim-set settings)"},
      {"track" + mug + " --input " + Quoted(scene) + " --sim-unpaced",
       "--sim-unpaced: only for a simulated --input sim://SCENARIO, not '" + scene.string() + "'"},
      {"track" + mug + " --input " + Quoted(scene) + " --sim-scene 1",
       "--sim-scene: only for a simulated --input sim://SCENARIO, not '" + scene.string() + "'"},
      {"track" + mug + " --input " + Quoted(scene) + " --sim-set sim.touch_study.hold_s=1",
       "--sim-set: only for a simulated --input sim://SCENARIO, not '" + scene.string() + "'"},
      {"track" + mug + " --input sim://nothing --sim-unpaced",
       "--input sim://: 'nothing' is not a scenario; expected one of static, track-study, touch-study, gestures, stress-fast, "
       "stress-occlusion, stress-leave, stress-clutter, stress-lighting"},
      {"track" + mug + " --tracker truth --input sim://static",
       "--tracker truth: a live source (sim://static) has no ground truth; expected a sequence folder, or --sim-unpaced "
       "(the scene as a recorded sequence)"},
      {"simulate touch-study --truth-only --preview " + Quoted(dir_ / "p.png") + " -o " + Quoted(dir_ / "other"),
       "--preview: shows images, and --truth-only writes none; expected one of the two"},
  };
  for (const Case& c : cases) {
    const CommandRun run = Run(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_EQ(run.err, "touchtrack: " + c.error + "\n") << c.arguments;
  }
}

}  // namespace
}  // namespace touchtrack
