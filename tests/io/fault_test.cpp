// Faults in recorded sequences and while recording (issue 9): a corrupt, truncated or
// saturated frame in the middle of a BOP or TUM sequence is skipped with one warning and kept
// as data; a sequence of bad frames only is one clear error; a frame without depth is read
// with one warning; a gap in the im_ids is one warning; a frame whose image cannot be written
// is left out of the scene's JSON, so the recording stays readable; a simulated source can
// fail like an unplugged camera.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/image_codec.h"  // private to io: fixtures are written with it
#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/frame_prefetcher.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/simulated_source.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 32;
constexpr int kHeight = 24;

CameraIntrinsics SmallIntrinsics() {
  CameraIntrinsics intrinsics;
  intrinsics.width_px = kWidth;
  intrinsics.height_px = kHeight;
  intrinsics.fx_px = intrinsics.fy_px = 30.0F;
  intrinsics.cx_px = 15.5F;
  intrinsics.cy_px = 11.5F;
  return intrinsics;
}

// A frame whose depth pixel 0 is im_id + 1 (the rest 500 + im_id mm).
RgbdFrame SmallFrame(std::int64_t im_id) {
  RgbdFrame frame;
  frame.depth = DepthImage(kWidth, kHeight, static_cast<std::uint16_t>(500 + im_id));
  frame.depth.pixels[0] = static_cast<std::uint16_t>(im_id + 1);
  frame.intrinsics = SmallIntrinsics();
  frame.frame_index = im_id;
  frame.timestamp_s = 0.1 * static_cast<double>(im_id);
  return frame;
}

fs::path WriteScene(const std::string& name, const std::vector<std::int64_t>& im_ids) {
  const fs::path folder = testing::ScratchDir(name);
  BopSceneWriter writer(folder);
  for (const std::int64_t im_id : im_ids) writer.Write(SmallFrame(im_id));
  writer.Finish();
  return folder;
}

fs::path WriteScene(const std::string& name, int n) {
  std::vector<std::int64_t> ids;
  for (int i = 0; i < n; ++i) ids.push_back(i);
  return WriteScene(name, ids);
}

void Truncate(const fs::path& file) { fs::resize_file(file, fs::file_size(file) / 2); }

// What `action` prints on stderr.
std::string StderrOf(const std::function<void()>& action) {
  ::testing::internal::CaptureStderr();
  action();
  return ::testing::internal::GetCapturedStderr();
}

std::size_t CountLines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(FaultSkipTest, ACorruptBopFrameIsSkippedWithOneWarningAndKeptAsData) {
  const fs::path folder = WriteScene("fault_bop_corrupt", 6);
  const fs::path bad = folder / "depth" / "000002.png";
  Truncate(bad);
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  std::optional<FramePrefetcher> frames;  // made inside the capture: its thread reads, and warns, from the start
  std::vector<int> seen;
  std::vector<SkippedFrame> skipped;
  const std::string warnings = StderrOf([&] {
    frames.emplace(*reader);
    while (const std::optional<RgbdFrame> frame = frames->Next()) {
      seen.push_back(frame->depth.pixels[0] - 1);
      for (SkippedFrame& s : frames->TakeSkipped()) skipped.push_back(s);
    }
  });
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 3, 4, 5}));
  EXPECT_EQ(warnings, "touchtrack: warning: " + bad.string() +
                          ": cannot decode the image (corrupt or truncated?); skipped frame 2\n");
  ASSERT_EQ(skipped.size(), 1U) << "TakeSkipped hands each skip out once";
  EXPECT_EQ(skipped[0].position, 2U);
  EXPECT_EQ(skipped[0].frame_id, 2);
  EXPECT_DOUBLE_EQ(skipped[0].timestamp_s, 0.2);
  EXPECT_EQ(skipped[0].file, bad.string());
  EXPECT_EQ(skipped[0].reason, "cannot decode the image (corrupt or truncated?)");
  EXPECT_EQ(frames->skipped().size(), 1U);
  EXPECT_TRUE(frames->TakeSkipped().empty());

  const nlohmann::json line = nlohmann::json::parse(SkippedFrameJsonLine(skipped[0]));
  EXPECT_EQ(line.at("type"), "frame_skipped");
  EXPECT_EQ(line.at("frame"), 2);
  EXPECT_DOUBLE_EQ(line.at("timestamp_s").get<double>(), 0.2);
  EXPECT_EQ(line.at("file"), bad.string());
  EXPECT_EQ(line.at("reason"), "cannot decode the image (corrupt or truncated?)");

  // The reader's own streaming skips the same way; ReadFrame still names the frame's error.
  const std::unique_ptr<SequenceReader> streaming = OpenSequence(folder);
  std::size_t n_read = 0;
  (void)StderrOf([&] {
    while (streaming->Next()) ++n_read;
  });
  EXPECT_EQ(n_read, 5U);
  ASSERT_EQ(streaming->skipped_frames().size(), 1U);
  EXPECT_EQ(streaming->skipped_frames()[0].frame_id, 2);
  EXPECT_THROW((void)streaming->ReadFrame(2), FrameReadError);
}

TEST(FaultSkipTest, WithKThrowTheFrameErrorComesAtItsPlace) {
  const fs::path folder = WriteScene("fault_bop_throw", 4);
  fs::resize_file(folder / "depth" / "000001.png", 20);
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  FramePrefetcher frames(*reader, 0, static_cast<std::size_t>(-1), 4, UnreadableFrames::kThrow);
  EXPECT_EQ(frames.Next()->depth.pixels[0], 1);
  EXPECT_THROW((void)frames.Next(), FrameReadError);
  EXPECT_EQ(frames.Next()->depth.pixels[0], 3);
}

TEST(FaultSkipTest, AWrongSizeOrSaturatedFrameIsSkippedAndAnEmptyOneReadWithOneWarning) {
  const fs::path folder = WriteScene("fault_bop_depth_values", 6);
  WriteDepthPng(folder / "depth" / "000001.png", DepthImage(16, 12, 700));
  WriteDepthPng(folder / "depth" / "000002.png", DepthImage(kWidth, kHeight, 65535));
  WriteDepthPng(folder / "depth" / "000003.png", DepthImage(kWidth, kHeight, 0));
  WriteDepthPng(folder / "depth" / "000004.png", DepthImage(kWidth, kHeight, 0));
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  std::optional<FramePrefetcher> frames;  // made inside the capture: its thread reads, and warns, from the start
  std::vector<std::int64_t> seen;
  const std::string warnings = StderrOf([&] {
    frames.emplace(*reader);
    while (const std::optional<RgbdFrame> frame = frames->Next()) seen.push_back(frame->frame_index);
  });
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 3, 4, 5})) << "frames without depth are data (a covered lens)";
  const std::string depth = (folder / "depth").string();
  EXPECT_EQ(warnings,
            "touchtrack: warning: " + depth + "/000001.png: depth image is 16x12; expected 32x24 like the first frame; "
            "skipped frame 1\n"
            "touchtrack: warning: " + depth + "/000002.png: every pixel is 65535, the largest value: not a depth "
            "measurement (a saturated or wrongly converted image?); skipped frame 2\n"
            "touchtrack: warning: " + depth + "/000003.png: no depth measurement in the frame (every pixel is 0); it is "
            "processed as an empty view (later such frames are not reported)\n");
}

TEST(FaultSkipTest, ATruncatedTumFrameIsSkippedToo) {
  const fs::path folder = testing::ScratchDir("fault_tum_truncated");
  fs::create_directories(folder / "depth");
  std::string list = "# timestamp filename\n";
  for (int i = 0; i < 4; ++i) {
    const std::string name = "depth/" + std::to_string(10 + i) + ".png";
    DepthImage depth(kWidth, kHeight, 5000);
    depth.pixels[0] = static_cast<std::uint16_t>(i + 1);
    WriteDepthPng(folder / name, depth);
    list += std::to_string(10 + i) + ".0 " + name + "\n";
  }
  std::ofstream(folder / "depth.txt") << list;
  std::ofstream(folder / "rgb.txt") << "# none\n";
  Truncate(folder / "depth" / "11.png");
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  std::optional<FramePrefetcher> frames;  // made inside the capture: its thread reads, and warns, from the start
  std::vector<int> seen;
  const std::string warnings = StderrOf([&] {
    frames.emplace(*reader);
    while (const std::optional<RgbdFrame> frame = frames->Next()) seen.push_back(frame->depth.pixels[0]);
  });
  EXPECT_EQ(seen, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(warnings, "touchtrack: warning: " + (folder / "depth" / "11.png").string() +
                          ": cannot decode the image (corrupt or truncated?); skipped frame 1\n");
  ASSERT_EQ(frames->skipped().size(), 1U);
  EXPECT_DOUBLE_EQ(frames->skipped()[0].timestamp_s, 11.0);
}

TEST(FaultSkipTest, ASequenceOfBadFramesOnlyIsOneClearError) {
  const fs::path folder = WriteScene("fault_bop_all_bad", 3);
  for (int i = 0; i < 3; ++i) WriteDepthPng(folder / "depth" / ("00000" + std::to_string(i) + ".png"), DepthImage(kWidth, kHeight, 65535));
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  std::optional<FramePrefetcher> frames;  // made inside the capture: its thread reads, and warns, from the start
  std::string message;
  const std::string warnings = StderrOf([&] {
    frames.emplace(*reader);
    try {
      (void)frames->Next();
    } catch (const Error& error) {
      message = error.what();
    }
  });
  EXPECT_EQ(CountLines(warnings), 3U) << warnings;
  EXPECT_EQ(message, folder.string() + ": no frame could be read: all 3 were skipped (the first: " +
                         (folder / "depth" / "000000.png").string() +
                         ": every pixel is 65535, the largest value: not a depth measurement (a saturated or wrongly "
                         "converted image?))");
  const std::unique_ptr<SequenceReader> streaming = OpenSequence(folder);
  (void)StderrOf([&] { EXPECT_THROW((void)streaming->Next(), Error); });
}

TEST(FaultGapTest, AGapInTheImIdsIsOneWarningAndTheFramesAreReadAsListed) {
  const fs::path folder = WriteScene("fault_bop_gap", {0, 1, 2, 6, 7, 9});
  std::unique_ptr<SequenceReader> reader;
  const std::string warnings = StderrOf([&] { reader = OpenSequence(folder); });
  EXPECT_EQ(warnings, "touchtrack: warning: " + (folder / "scene_camera.json").string() +
                          ": the im_ids step by 1 but jump from 2 to 6 (4 ids missing in 2 places); the frames are read "
                          "as listed\n");
  EXPECT_EQ(reader->size(), 6U);
  // A regular step (every 5th frame kept, as BOP datasets do) is no gap.
  const fs::path every_fifth = WriteScene("fault_bop_step", {0, 5, 10, 15});
  EXPECT_EQ(StderrOf([&] { (void)OpenSequence(every_fifth); }), "");
}

TEST(FaultWriterTest, AFrameWhoseImageCannotBeWrittenIsLeftOutOfTheJson) {
  const fs::path folder = testing::ScratchDir("fault_writer_failed_image");
  BopWriterOptions options;
  options.n_encoder_threads = 2;
  BopSceneWriter writer(folder, options);
  fs::create_directories(folder / "depth" / "000003.png");  // a folder in its place: the rename fails
  std::string error;
  try {
    for (int i = 0; i < 6; ++i) writer.Write(SmallFrame(i));
    writer.Finish();
  } catch (const Error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("000003.png: cannot write the file"), std::string::npos) << error;
  writer.Finish();  // what the recorder does after a writer error: the metadata of what exists
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  EXPECT_EQ(std::find(reader->info().frame_ids.begin(), reader->info().frame_ids.end(), 3), reader->info().frame_ids.end());
  for (std::size_t i = 0; i < reader->size(); ++i) EXPECT_NO_THROW((void)reader->ReadFrame(i)) << i;
}

TEST(FaultSourceTest, ASimulatedSourceFailsAfterNFramesLikeAnUnpluggedCamera) {
  StaticSceneParams scene;
  scene.n_frames = 10;
  SimSourceParams faults;
  faults.fail_after_frames = 3;
  ScenarioModel model{1, "mug", MakeMug()};
  RenderParams render;
  KinectSensorParams sensor;
  SimulatedSource source(WithSourceFaults(MakeStaticScenario(std::move(model), scene), faults), 0, render, sensor, /*paced=*/false);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(source.Next().has_value()) << i;
  try {
    (void)source.Next();
    FAIL() << "the fourth frame came";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(),
                 "sim://static: the simulated camera stopped delivering frames after 3 frames "
                 "(sim.source.fail_after_frames); unplugged?");
  }
}

}  // namespace
}  // namespace touchtrack
