// `touchtrack record` as a user runs it, on the simulator played as a 30 Hz camera: every
// frame is kept, Ctrl-C leaves a recording that replays, and a missing camera or a bad
// source is one clear line.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/sequence.h"

extern char** environ;

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::CommandRun;
using testing::Quoted;

class RecordCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-record-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandRun Run(const std::string& arguments) { return testing::RunTouchtrack(arguments, dir_ / "run"); }
  fs::path dir_;
};

TEST_F(RecordCliTest, KeepsEveryFrameOfA30HzSourceAndTheRecordingReplays) {
  const CommandRun run = Run("record --input sim://static --set sim.static_scene.n_frames=90 -o " + Quoted(dir_ / "rec"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("recorded 90 frames"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("; 0 dropped"), std::string::npos) << run.err;
  const std::unique_ptr<SequenceReader> replay = OpenSequence(dir_ / "rec");
  ASSERT_EQ(replay->size(), 90U);
  for (std::size_t i = 1; i < replay->size(); ++i) {
    EXPECT_NEAR(replay->TimestampS(i) - replay->TimestampS(i - 1), 1.0 / 30.0, 1e-6) << i;
  }
  const RgbdFrame last = replay->ReadFrame(89);
  EXPECT_EQ(last.depth.width, 640);
  EXPECT_TRUE(last.HasColor());
}

TEST_F(RecordCliTest, CtrlCFinalisesTheRecordingSoItReplays) {
  const std::string out = (dir_ / "rec").string();
  const std::string err = (dir_ / "err").string();
  std::vector<std::string> args{TOUCHTRACK_EXECUTABLE, "record", "--input", "sim://static", "--set",
                                "sim.static_scene.n_frames=3000", "-o", out};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  // Ctrl-C once 20 depth images are written (about 0.7 s at 30 Hz; longer on a loaded
  // machine or under the sanitizers, so the test waits for the frames, not for a time).
  const auto n_depth_images = [&] {
    std::error_code error;
    const fs::path depth = fs::path(out) / "depth";
    if (!fs::is_directory(depth, error)) return std::ptrdiff_t{0};
    return std::distance(fs::directory_iterator(depth, error), fs::directory_iterator());
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (n_depth_images() < 20 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  const std::string messages = testing::ReadFile(err);
  EXPECT_EQ(WEXITSTATUS(status), 0) << messages;
  EXPECT_NE(messages.find("stopped by Ctrl-C"), std::string::npos) << messages;
  const std::size_t at = messages.find("recorded ");
  ASSERT_NE(at, std::string::npos) << messages;
  const std::size_t n_recorded = std::stoul(messages.substr(at + 9));
  EXPECT_GT(n_recorded, 10U);
  const std::unique_ptr<SequenceReader> replay = OpenSequence(out);
  EXPECT_EQ(replay->size(), n_recorded);
  EXPECT_EQ(replay->ReadFrame(replay->size() - 1).depth.width, 640);
}

TEST_F(RecordCliTest, NoCameraABadSourceOrAUsedFolderIsOneLine) {
  for (const std::string& uri : {std::string("openni2://"), std::string("freenect://")}) {
    // OpenNI2's driver plugins leak at shutdown (unloaded, so no suppression can name them):
    // under AddressSanitizer the leak check would turn this run's exit code into its own.
    const CommandRun run = testing::RunTouchtrack("record --input " + uri + " -o " + Quoted(dir_ / "rec"), dir_ / "run",
                                                  "ASAN_OPTIONS=detect_leaks=0");
    EXPECT_EQ(run.exit_code, 2) << uri;
    EXPECT_NE(run.err.find(uri + ": no "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("attached"), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  CommandRun run = Run("record --input camera -o " + Quoted(dir_ / "rec"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--input: 'camera' is not a live source"), std::string::npos) << run.err;
  run = Run("record --input sim://nothing -o " + Quoted(dir_ / "rec"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'nothing' is not a scenario"), std::string::npos) << run.err;
  fs::create_directories(dir_ / "used");
  { std::ofstream(dir_ / "used" / "keep.txt") << "data"; }
  run = Run("record --input sim://static -o " + Quoted(dir_ / "used"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not empty"), std::string::npos) << run.err;
  EXPECT_TRUE(fs::exists(dir_ / "used" / "keep.txt"));
}

}  // namespace
}  // namespace touchtrack
