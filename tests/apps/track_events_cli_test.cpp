// `touchtrack track` with zones, events, OSC and an action map, run as a user runs it on a
// simulated touch-study scene: touches reach the JSON lines, the event log and a real OSC
// receiver; Ctrl-C stops a run with every output complete.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "osc_receiver.h"
#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/trajectory.h"

extern char** environ;

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::CommandRun;
using testing::Quoted;

using testing::JsonLines;
class TrackEventsCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-track-events-") +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandRun Run(const std::string& arguments) { return testing::RunTouchtrack(arguments, dir_ / "run"); }
  // One participant touching each of the two zones once (Table 5.1's 2-zone layout).
  fs::path SimulateTouches() {
    const CommandRun run = Run("simulate touch-study -o " + Quoted(dir_ / "data") +
                               " --set sim.touch_study.n_participants=1 --set sim.touch_study.touches_per_zone=1"
                               " --set sim.touch_study.hold_s=1 --set sim.touch_study.condition_1_zone=false"
                               " --set sim.touch_study.condition_4_zones=false --set sim.touch_study.condition_6_zones=false");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return dir_ / "data" / "test" / "000001";
  }
  fs::path dir_;
};

TEST_F(TrackEventsCliTest, TouchesReachTheJsonLinesTheEventLogAndARealOscReceiver) {
  const fs::path scene = SimulateTouches();
  const fs::path zones = testing::RepoDataDir() / "zones" / "mug_2.json";
  std::ofstream(dir_ / "actions.json") << R"({"format": "touchtrack-actions", "version": 1, "actions": [
      {"gesture": "touch_down", "zone": "zone 1", "action": "left_button"},
      {"gesture": "touch_down", "zone": "zone 2", "action": "right_button"}]})";
  testing::OscReceiver receiver;
  const CommandRun run = Run("track --model mug --input " + Quoted(scene) + " --zones " + Quoted(zones) +
                             " --no-cache --out " + Quoted(dir_ / "t.jsonl") + " --events " + Quoted(dir_ / "e.jsonl") +
                             " --osc " + std::to_string(receiver.port()) + " --actions " + Quoted(dir_ / "actions.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;

  // Per frame: the object's touch, and the frame's touch events.
  std::size_t n_frames = 0;
  std::size_t n_end_lines = 0;  // a touch held at the end: its touch_up in a line (and a TUIO frame) of its own
  std::vector<int> down_zones;
  for (const nlohmann::json& record : JsonLines(dir_ / "t.jsonl")) {
    if (record.contains("end_of_sequence")) {
      ++n_end_lines;
      continue;
    }
    ++n_frames;
    const nlohmann::json& object = record.at("objects").at(0);
    if (object.at("valid").get<bool>()) {
      ASSERT_TRUE(object.contains("touch")) << record.dump();
      EXPECT_TRUE(object["touch"].contains("touching"));
    }
    for (const nlohmann::json& event : record.at("events")) {
      if (event.at("type") == "touch_down") down_zones.push_back(event.at("zone_id").get<int>());
    }
  }
  // Two trials, one on each zone: one touch_down on each zone. (Touches found on no zone,
  // the finger brushing past the rim on its way, are left to the touch study's figures.)
  std::vector<int> on_zones;
  for (int zone : down_zones) {
    if (zone >= 0) on_zones.push_back(zone);
  }
  std::sort(on_zones.begin(), on_zones.end());
  EXPECT_EQ(on_zones, (std::vector<int>{1, 2})) << run.err;

  // The event log: a header, then the gestures, the touch_downs with their actions.
  const std::vector<nlohmann::json> events = JsonLines(dir_ / "e.jsonl");
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].at("format"), "touchtrack-events");
  std::vector<std::string> down_actions;
  std::size_t n_downs = 0;
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_TRUE(events[i].contains("frame"));
    if (events[i].at("gesture") != "touch_down") continue;
    ++n_downs;
    const bool on_zone = events[i].at("zone_id").get<int>() >= 0;
    ASSERT_EQ(events[i].at("actions").size(), on_zone ? 1U : 0U) << events[i].dump();
    if (on_zone) down_actions.push_back(events[i]["actions"][0].get<std::string>());
  }
  EXPECT_EQ(n_downs, down_zones.size());  // every touch_down of the JSON lines is a gesture
  std::sort(down_actions.begin(), down_actions.end());
  EXPECT_EQ(down_actions, (std::vector<std::string>{"left_button", "right_button"}));

  // OSC: a TUIO frame per frame, a 3D token whenever tracked, the same touch_downs and actions.
  const std::vector<testing::OscMessage> messages = receiver.WaitUntilQuiet(std::chrono::milliseconds(500));
  std::size_t n_frm = 0;
  std::size_t n_t3d = 0;
  std::vector<std::string> osc_actions;
  for (const testing::OscMessage& m : messages) {
    n_frm += m.path == "/tuio2/frm" ? 1U : 0U;
    n_t3d += m.path == "/tuio2/t3d" ? 1U : 0U;
    if (m.path == "/touchtrack/action") osc_actions.push_back(m.strings.at(0));
  }
  EXPECT_EQ(n_frm, n_frames + n_end_lines);
  EXPECT_GT(n_t3d, n_frames * 9 / 10);
  std::sort(osc_actions.begin(), osc_actions.end());
  EXPECT_EQ(osc_actions, down_actions);
}

TEST_F(TrackEventsCliTest, BadEventOptionsAreOneLineErrors) {
  const std::string scene = "sim://static";  // (the options are checked before any frame is read)
  CommandRun run = Run("track --model mug --input " + scene + " --no-cache --osc nowhere:port");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--osc: 'nowhere:port' is not an address"), std::string::npos) << run.err;
  std::ofstream(dir_ / "bad.json") << R"({"format": "touchtrack-actions", "version": 1, "actions": [{"gesture": "wave", "action": "x"}]})";
  run = Run("track --model mug --input " + scene + " --no-cache --actions " + Quoted(dir_ / "bad.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("actions[0]: gesture: 'wave' is not a gesture"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST_F(TrackEventsCliTest, CtrlCStopsWithEveryOutputComplete) {
  const fs::path scene = SimulateTouches();
  const std::string out = (dir_ / "t.jsonl").string();
  const std::string tum = (dir_ / "t.txt").string();
  const std::string err = (dir_ / "err").string();
  std::vector<std::string> args{TOUCHTRACK_EXECUTABLE, "track", "--model", "mug", "--input", scene.string(), "--no-cache",
                                "--out", out, "--tum", tum};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);

  // Once it has written some frames, Ctrl-C.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = testing::ReadFile(out);
    if (std::count(text.begin(), text.end(), '\n') >= 20) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 0) << testing::ReadFile(err);
  const std::string messages = testing::ReadFile(err);
  EXPECT_NE(messages.find("stopped after"), std::string::npos) << messages;

  // Every line is whole JSON, and the trajectory holds exactly the frames the lines call valid.
  const std::vector<nlohmann::json> records = JsonLines(out);
  ASSERT_GE(records.size(), 20U);
  std::size_t n_valid = 0;
  for (const nlohmann::json& r : records) n_valid += r.at("objects").at(0).at("valid").get<bool>() ? 1U : 0U;
  EXPECT_EQ(ReadTumTrajectory(tum).size(), n_valid);
}

}  // namespace
}  // namespace touchtrack
