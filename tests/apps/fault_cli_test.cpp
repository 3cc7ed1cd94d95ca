// Faults through the touchtrack binary (issue 9): bad frames, missing frames, out-of-order
// timestamps, empty and saturated depth, unusable intrinsics and a model in the wrong unit
// through `track`; a source that stops and a full disk through `record`; and the JSON lines
// and event log of a `track` killed with SIGKILL, valid up to the last complete line.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/sequence.h"

extern char** environ;

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::CommandRun;
using testing::Quoted;

// The complete lines of a file (a last line without its newline is left out).
std::vector<std::string> CompleteLines(const fs::path& file) {
  const std::string text = testing::ReadFile(file);
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end = text.find('\n'); end != std::string::npos; end = text.find('\n', start)) {
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// Starts touchtrack with `args`, its stdout and stderr to files in `dir`.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::string> all{TOUCHTRACK_EXECUTABLE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (dir / "out").string();  // kept alive until the spawn
  const std::string err = (dir / "err").string();
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int failure = posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  return failure == 0 ? pid : -1;
}

// Waits until `ready` holds or `timeout` passes; false on timeout.
template <class Ready>
bool WaitFor(Ready ready, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

class FaultCliTest : public ::testing::Test {
 protected:
  // One simulated mug scene (640×480, 8 frames) for all tests; each copies it. Its folder is
  // per process: ctest -j runs each test in its own process, and a shared one raced (a test
  // whose SetUpTestSuite found the scene being rewritten was skipped, not run).
  static void SetUpTestSuite() {
    const fs::path dir = testing::ScratchDir("cli-fault-shared-" + std::to_string(::getpid()));
    const CommandRun run = testing::RunTouchtrack(
        "simulate static -o " + Quoted(dir / "data") + " --object mug --set sim.static_scene.n_frames=8", dir / "run");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    shared_scene_ = dir / "data" / "test" / "000001";
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    if (!shared_scene_.empty()) fs::remove_all(shared_scene_.parent_path().parent_path().parent_path(), ignored);
  }
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-fault-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandRun Run(const std::string& arguments) { return testing::RunTouchtrack(arguments, dir_ / "run"); }
  fs::path CopyScene() {
    const fs::path scene = dir_ / "scene";
    fs::copy(shared_scene_, scene, fs::copy_options::recursive);
    return scene;
  }
  CommandRun Track(const fs::path& input, const std::string& extra = "") {
    return Run("track --model mug --no-cache --input " + Quoted(input) + " --out " + Quoted(dir_ / "t.jsonl") + " " + extra);
  }
  // A TUM folder of the scene's depth images (content does not matter to these tests).
  fs::path TumFromScene(const std::vector<std::string>& times) {
    const fs::path folder = dir_ / "tum";
    fs::create_directories(folder / "depth");
    std::string list = "# timestamp filename\n";
    for (std::size_t i = 0; i < times.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", i % 8);
      fs::copy_file(shared_scene_ / "depth" / name, folder / "depth" / (std::to_string(i) + ".png"),
                    fs::copy_options::overwrite_existing);
      list += times[i] + " depth/" + std::to_string(i) + ".png\n";
    }
    std::ofstream(folder / "depth.txt") << list;
    std::ofstream(folder / "rgb.txt") << "# no colour\n";
    return folder;
  }
  static fs::path shared_scene_;
  fs::path dir_;
};
fs::path FaultCliTest::shared_scene_;

TEST_F(FaultCliTest, ACorruptFrameIsSkippedWithAWarningAndTheRunGoesOn) {
  const fs::path scene = CopyScene();
  const fs::path bad = scene / "depth" / "000003.png";
  fs::resize_file(bad, fs::file_size(bad) / 2);
  const CommandRun run = Track(scene);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("touchtrack: warning: " + bad.string() +
                         ": cannot decode the image (corrupt or truncated?); skipped frame 3\n"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("tracked 7 frames"), std::string::npos) << run.err;
  std::vector<int> frames;
  for (const nlohmann::json& line : testing::JsonLines(dir_ / "t.jsonl")) {
    if (line.value("type", "") == "frame_skipped") {  // once track writes FramePrefetcher::TakeSkipped()
      EXPECT_EQ(line.at("frame"), 3);
      EXPECT_EQ(line.at("file"), bad.string());
      continue;
    }
    frames.push_back(line.at("frame").get<int>());
  }
  EXPECT_EQ(frames, (std::vector<int>{0, 1, 2, 4, 5, 6, 7}));
}

TEST_F(FaultCliTest, EveryFrameBadIsOneErrorAndExitCode2) {
  const fs::path scene = CopyScene();
  for (int i = 0; i < 8; ++i) {
    const fs::path file = scene / "depth" / ("00000" + std::to_string(i) + ".png");
    fs::resize_file(file, fs::file_size(file) - 100);  // the header still reads; the pixels do not
  }
  const CommandRun run = Track(scene);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("touchtrack: " + scene.string() + ": no frame could be read: all 8 were skipped (the first: "),
            std::string::npos)
      << run.err;
}

TEST_F(FaultCliTest, AMissingListedFrameIsNamedBeforeTheRunAndAGapIsAWarning) {
  const fs::path scene = CopyScene();
  fs::remove(scene / "depth" / "000005.png");
  CommandRun run = Track(scene);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find((scene / "depth" / "000005.png").string() + ": missing; scene_camera.json lists im_id 5"),
            std::string::npos)
      << run.err;

  // Frames 4 and 5 not listed at all: a gap in the numbering, read as listed.
  for (const char* file : {"scene_camera.json", "frames.json", "scene_gt.json"}) {
    nlohmann::json json = nlohmann::json::parse(testing::ReadFile(scene / file));
    json.erase("4");
    json.erase("5");
    std::ofstream(scene / file) << json.dump();
  }
  run = Track(scene);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("scene_camera.json: the im_ids step by 1 but jump from 3 to 6 (2 ids missing in 1 place)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(testing::JsonLines(dir_ / "t.jsonl").size(), 6U);
}

TEST_F(FaultCliTest, TumTimestampsOutOfOrderAreAnErrorNamingTheLine) {
  const fs::path tum = TumFromScene({"10.000", "10.033", "10.020", "10.100"});
  const CommandRun run = Track(tum);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find((tum / "depth.txt").string() +
                         ": line 4: timestamp 10.020 is not after the previous line's; expected increasing timestamps"),
            std::string::npos)
      << run.err;
}

TEST_F(FaultCliTest, EmptyDepthIsTrackedAsAnEmptyViewAndSaturatedDepthIsSkipped) {
  const fs::path scene = CopyScene();
  // 640×480 depth all 0 (frames 2, 3) and all 65535 (frame 5): a 1-frame scene of each,
  // whose depth image is copied in.
  for (const auto& [value, ids] : {std::pair<int, std::vector<int>>{0, {2, 3}}, std::pair<int, std::vector<int>>{65535, {5}}}) {
    const fs::path flat = dir_ / ("flat" + std::to_string(value));
    {
      BopSceneWriter writer(flat);
      RgbdFrame frame;
      frame.depth = DepthImage(640, 480, static_cast<std::uint16_t>(value));
      writer.Write(frame);
      writer.Finish();
    }
    for (const int id : ids) {
      fs::copy_file(flat / "depth" / "000000.png", scene / "depth" / ("00000" + std::to_string(id) + ".png"), fs::copy_options::overwrite_existing);
    }
  }
  const CommandRun run = Track(scene);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find((scene / "depth" / "000002.png").string() + ": no depth measurement in the frame (every pixel is 0)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("000003.png: no depth"), std::string::npos) << "one warning for frames without depth: " << run.err;
  EXPECT_NE(run.err.find((scene / "depth" / "000005.png").string() +
                         ": every pixel is 65535, the largest value: not a depth measurement"),
            std::string::npos)
      << run.err;
  std::vector<int> frames;
  for (const nlohmann::json& line : testing::JsonLines(dir_ / "t.jsonl")) {
    if (line.value("type", "") == "frame_skipped") continue;
    frames.push_back(line.at("frame").get<int>());
    if (frames.back() == 2 || frames.back() == 3) {
      EXPECT_FALSE(line["objects"][0].at("valid").get<bool>()) << line.dump();
    }
  }
  EXPECT_EQ(frames, (std::vector<int>{0, 1, 2, 3, 4, 6, 7}));
}

TEST_F(FaultCliTest, UnusableIntrinsicsAreAnErrorNamingTheField) {
  const fs::path tum = TumFromScene({"10.000", "10.033", "10.066"});
  const std::string size = R"("width": 640, "height": 480)";
  const struct {
    std::string camera_json;
    std::string expected;
  } cases[] = {
      {R"({"fx": 0, "fy": 525, "cx": 319.5, "cy": 239.5, )" + size + "}",
       "camera.json: focal length fx=0 fy=525 is not positive; expected fx, fy > 0 pixels"},
      {R"({"fx": 525, "fy": -525, "cx": 319.5, "cy": 239.5, )" + size + "}",
       "camera.json: focal length fx=525 fy=-525 is not positive; expected fx, fy > 0 pixels"},
      {R"({"fx": null, "fy": 525, "cx": 319.5, "cy": 239.5, )" + size + "}",  // what JSON writers make of NaN
       "camera.json: fx: expected a number (pixels)"},
      {R"({"fx": NaN, "fy": 525, "cx": 319.5, "cy": 239.5, )" + size + "}",
       "camera.json: invalid JSON: parse error at line 1"},
      {R"({"fx": 525, "fy": 525, "cx": 1e999, "cy": 239.5, )" + size + "}",  // infinity
       "camera.json: invalid JSON: number overflow"},
  };
  for (const auto& c : cases) {
    std::ofstream(tum / "camera.json") << c.camera_json;
    const CommandRun run = Track(tum);
    EXPECT_EQ(run.exit_code, 2) << c.camera_json << "\n" << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.camera_json << "\n" << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  const fs::path scene = CopyScene();
  std::string cameras = testing::ReadFile(scene / "scene_camera.json");
  const std::string key = "\"4\": {\"cam_K\":[";
  const std::size_t at = cameras.find(key);
  ASSERT_NE(at, std::string::npos) << cameras.substr(0, 400);
  cameras.replace(at, key.size(), "\"4\": {\"cam_K\":[-");
  std::ofstream(scene / "scene_camera.json") << cameras;
  const CommandRun run = Track(scene);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("scene_camera.json: im_id 4: cam_K: focal length fx=-"), std::string::npos) << run.err;
}

TEST_F(FaultCliTest, AModelInMillimetresReadAsMetresIsAWarningWithTheSuggestion) {
  const fs::path scene = CopyScene();
  // An 80 mm cube written in mm but declared in metres: 80 m wide.
  std::ofstream ply(dir_ / "cube.ply");
  ply << "ply\nformat ascii 1.0\ncomment units: m\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) ply << ((i & 1) ? 40 : -40) << ' ' << ((i & 2) ? 40 : -40) << ' ' << ((i & 4) ? 80 : 0) << '\n';
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) ply << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  ply.close();
  const auto start = std::chrono::steady_clock::now();
  const CommandRun run = Run("track --model " + Quoted(dir_ / "cube.ply") + " --no-cache --input " + Quoted(scene) +
                             " --out " + Quoted(dir_ / "t.jsonl"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(run.err.find("cube.ply: the model is 80 m wide: are its units mm?"), std::string::npos) << run.err;
  EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 2) << run.exit_code << "\n" << run.err;  // no crash
  EXPECT_LT(seconds, 60.0);
}

TEST_F(FaultCliTest, ASourceThatStopsMidRunIsOneLineAndTheRecordingReplays) {
  const CommandRun run = Run("record --input sim://static --set sim.static_scene.n_frames=200 "
                             "--set sim.source.fail_after_frames=12 -o " + Quoted(dir_ / "rec"));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("touchtrack: sim://static: the simulated camera stopped delivering frames after 12 frames "
                         "(sim.source.fail_after_frames); unplugged?; the recording holds the frames before it\n"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("recorded 12 frames"), std::string::npos) << run.err;
  const std::unique_ptr<SequenceReader> replay = OpenSequence(dir_ / "rec");
  ASSERT_EQ(replay->size(), 12U);
  for (std::size_t i = 0; i < replay->size(); ++i) EXPECT_EQ(replay->ReadFrame(i).depth.width, 640) << i;
}

TEST_F(FaultCliTest, AFullDiskWhileRecordingIsOneLineAndWhatWasWrittenStaysReadable) {
  // The "disk" fills while it records: once the first checkpoint is written, the recorder's
  // file size limit is lowered below a frame's PNG (SIGXFSZ ignored, inherited through exec,
  // so writes fail with EFBIG as on a full disk). No root, no mount.
  struct sigaction ignore {};
  struct sigaction previous {};
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(sigaction(SIGXFSZ, &ignore, &previous), 0);
  const fs::path rec = dir_ / "rec";
  const pid_t pid = Spawn({"record", "--input", "sim://static", "--set", "sim.static_scene.n_frames=600", "-o", rec.string()},
                          dir_ / "run");
  sigaction(SIGXFSZ, &previous, nullptr);
  ASSERT_GT(pid, 0);
  const bool checkpointed = WaitFor([&] { return fs::exists(rec / "scene_camera.json"); }, std::chrono::seconds(30));
  const struct rlimit small {64 * 1024, 64 * 1024};
  const int limited = prlimit(pid, RLIMIT_FSIZE, &small, nullptr);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(checkpointed);
  ASSERT_EQ(limited, 0) << "prlimit";
  const std::string err = testing::ReadFile(dir_ / "run" / "err");
  ASSERT_TRUE(WIFEXITED(status)) << err;
  EXPECT_EQ(WEXITSTATUS(status), 2) << err;
  EXPECT_NE(err.find(".png: cannot write the file (File too large); the recording holds the frames written before it"),
            std::string::npos)
      << err;
  const std::size_t at = err.find("recorded ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::size_t n_recorded = std::stoul(err.substr(at + 9));
  EXPECT_GT(n_recorded, 0U) << err;
  EXPECT_LT(n_recorded, 600U) << err;
  const std::unique_ptr<SequenceReader> replay = OpenSequence(rec);
  EXPECT_EQ(replay->size(), n_recorded);
  for (std::size_t i = 0; i < replay->size(); ++i) EXPECT_EQ(replay->ReadFrame(i).depth.width, 640) << i;
}

TEST_F(FaultCliTest, AfterSigkillEveryCompleteLineOfTheOutputsParses) {
  // The scripted-gesture scene (11 gestures over its frames), killed once two gestures are in
  // the event log: the log's lines are real events, not only its header.
  const fs::path out = dir_ / "t.jsonl";
  const fs::path events = dir_ / "e.jsonl";
  const pid_t pid = Spawn({"track", "--model", "mug", "--no-cache", "--input", "sim://gestures", "--out", out.string(),
                           "--events", events.string()},
                          dir_ / "run");
  ASSERT_GT(pid, 0);
  const bool started = WaitFor([&] { return CompleteLines(out).size() >= 5 && CompleteLines(events).size() >= 3; },
                               std::chrono::seconds(300));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(started) << testing::ReadFile(dir_ / "run" / "err");
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "it finished before it was killed";

  const std::vector<std::string> lines = CompleteLines(out);
  ASSERT_GE(lines.size(), 5U);
  // A live source: frames that come while the tracker is busy (a detection) are dropped.
  int last_tracked = -1;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json line = nlohmann::json::parse(lines[i], nullptr, /*allow_exceptions=*/false);
    ASSERT_FALSE(line.is_discarded()) << "line " << i + 1 << ": " << lines[i];
    EXPECT_GT(line.at("frame").get<int>(), last_tracked) << "line " << i + 1;
    last_tracked = line.at("frame").get<int>();
  }
  const std::vector<std::string> event_lines = CompleteLines(events);
  ASSERT_GE(event_lines.size(), 3U);
  EXPECT_EQ(nlohmann::json::parse(event_lines.front()).at("format"), "touchtrack-events");
  int last_frame = -1;
  for (std::size_t i = 1; i < event_lines.size(); ++i) {
    const nlohmann::json event = nlohmann::json::parse(event_lines[i], nullptr, false);
    ASSERT_FALSE(event.is_discarded()) << event_lines[i];
    EXPECT_TRUE(event.at("gesture").is_string()) << event_lines[i];
    EXPECT_GE(event.at("frame").get<int>(), last_frame) << event_lines[i];
    EXPECT_LE(event.at("frame").get<int>(), last_tracked) << "an event of a frame whose line is not written";
    last_frame = event.at("frame").get<int>();
  }
}

}  // namespace
}  // namespace touchtrack
