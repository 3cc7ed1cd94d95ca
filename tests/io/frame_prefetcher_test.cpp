#include "touchtrack/io/frame_prefetcher.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;

// A BOP scene of `n` small frames with depth pixel 0 = frame index + 1.
fs::path WriteScene(const std::string& name, int n) {
  const fs::path folder = testing::ScratchDir(name);
  BopSceneWriter writer(folder);
  CameraIntrinsics intrinsics;
  intrinsics.width_px = 32;
  intrinsics.height_px = 24;
  intrinsics.fx_px = intrinsics.fy_px = 30.0F;
  intrinsics.cx_px = 15.5F;
  intrinsics.cy_px = 11.5F;
  for (int i = 0; i < n; ++i) {
    RgbdFrame frame;
    frame.depth = DepthImage(32, 24, static_cast<std::uint16_t>(500 + i));
    frame.depth.pixels[0] = static_cast<std::uint16_t>(i + 1);
    frame.intrinsics = intrinsics;
    frame.frame_index = i;
    frame.timestamp_s = 0.1 * i;
    writer.Write(frame);
  }
  writer.Finish();
  return folder;
}

TEST(FramePrefetcherTest, ReturnsEveryFrameInOrderLikeTheReader) {
  const fs::path folder = WriteScene("prefetch_order", 12);
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  const std::unique_ptr<SequenceReader> direct = OpenSequence(folder);
  FramePrefetcher frames(*reader, 2, 10, 3);
  for (std::size_t position = 2; position < 10; ++position) {
    EXPECT_EQ(frames.position(), position);
    const std::optional<RgbdFrame> frame = frames.Next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->depth, direct->ReadFrame(position).depth);
    EXPECT_EQ(frame->depth.pixels[0], position + 1);
  }
  EXPECT_FALSE(frames.Next().has_value());
  EXPECT_FALSE(frames.Next().has_value());
}

TEST(FramePrefetcherTest, AnUnreadableFrameThrowsAtItsPlaceAndTheRestFollow) {
  const fs::path folder = WriteScene("prefetch_error", 5);
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  fs::resize_file(folder / "depth" / "000002.png", 20);  // truncated
  FramePrefetcher frames(*reader, 0, static_cast<std::size_t>(-1), 4, UnreadableFrames::kThrow);
  EXPECT_EQ(frames.Next()->depth.pixels[0], 1);
  EXPECT_EQ(frames.Next()->depth.pixels[0], 2);
  try {
    (void)frames.Next();
    FAIL() << "the truncated frame was returned";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("000002.png"), std::string::npos) << error.what();
  }
  EXPECT_EQ(frames.Next()->depth.pixels[0], 4);
  EXPECT_EQ(frames.Next()->depth.pixels[0], 5);
  EXPECT_FALSE(frames.Next().has_value());
}

TEST(FramePrefetcherTest, StoppingEarlyDoesNotWaitForTheRest) {
  const fs::path folder = WriteScene("prefetch_stop", 30);
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  {
    FramePrefetcher frames(*reader, 0, 30, 2);
    EXPECT_TRUE(frames.Next().has_value());
  }  // joins without reading the 28 others
  FramePrefetcher empty(*reader, 40, 50);
  EXPECT_FALSE(empty.Next().has_value());
}

}  // namespace
}  // namespace touchtrack
