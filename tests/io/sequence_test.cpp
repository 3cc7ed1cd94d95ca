// Sequence I/O: the BOP writer and reader against each other, the TUM reader against
// hand-computed associations and interpolations, format detection, every malformed-input
// message verbatim, and the three real BOP datasets against their verification.json figures.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/image_codec.h"  // private to io (src/ is on this test's include path); fixtures are written with it
#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;
using testing::SharedDataDir;

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << file;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the touchtrack::Error that `action` throws, or a marker when it throws none.
std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

std::string OpenError(const fs::path& folder) {
  return ErrorMessage([&] { (void)OpenSequence(folder); });
}

std::string ReadFrameError(const fs::path& folder, std::size_t position) {
  return ErrorMessage([&] {
    auto reader = OpenSequence(folder);
    (void)reader->ReadFrame(position);
  });
}

DepthImage SyntheticDepth(int width, int height, int seed) {
  DepthImage depth(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      // Holes (0) on a diagonal band, otherwise 0.5–3.5 m in mm, different per seed.
      depth.at(x, y) = (x + y + seed) % 11 == 0 ? std::uint16_t{0}
                                                : static_cast<std::uint16_t>(500 + (x * 37 + y * 101 + seed * 7) % 3000);
    }
  }
  return depth;
}

ColorImage SyntheticColor(int width, int height, int seed) {
  ColorImage color(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      color.at(x, y) = {static_cast<std::uint8_t>(x * 3 + seed), static_cast<std::uint8_t>(y * 5 + seed),
                        static_cast<std::uint8_t>((x ^ y) + seed * 11)};
    }
  }
  return color;
}

CameraIntrinsics SmallIntrinsics() {
  CameraIntrinsics intrinsics;
  intrinsics.width_px = 64;
  intrinsics.height_px = 48;
  intrinsics.fx_px = 57.12346F;
  intrinsics.fy_px = 58.5F;
  intrinsics.cx_px = 31.5F;
  intrinsics.cy_px = 23.75F;
  return intrinsics;
}

RgbdFrame SyntheticFrame(std::int64_t frame_index, double timestamp_s, bool with_color) {
  RgbdFrame frame;
  frame.depth = SyntheticDepth(64, 48, static_cast<int>(frame_index));
  if (with_color) frame.color = SyntheticColor(64, 48, static_cast<int>(frame_index));
  frame.depth_unit_m = 0.001F;
  frame.intrinsics = SmallIntrinsics();
  frame.timestamp_s = timestamp_s;
  frame.frame_index = frame_index;
  return frame;
}

Pose MakePose(const Eigen::Vector3f& rotation_vector_rad, const Eigen::Vector3f& translation_m) {
  Pose pose = Pose::Identity();
  pose.linear() = ExpSO3(rotation_vector_rad);
  pose.translation() = translation_m;
  return pose;
}

// A three-frame BOP scene (ids 0, 1, 2; 64x48; 1 mm units) written by BopSceneWriter.
fs::path WriteSmallScene(const std::string& name, bool with_color = false) {
  const fs::path folder = ScratchDir(name);
  BopSceneWriter writer(folder, {0.001F, with_color});
  for (int i = 0; i < 3; ++i) writer.Write(SyntheticFrame(i, 0.1 * i, with_color));
  writer.Finish();
  return folder;
}

// ---------------------------------------------------------------------------------------
// BopSceneWriter and BopSceneReader against each other.

TEST(BopRoundTripTest, DepthColourIntrinsicsTimestampsAndPosesReadBackEqual) {
  const fs::path folder = ScratchDir("bop_round_trip");
  const std::vector<std::int64_t> ids = {5, 6, 9};  // not contiguous, not from 0
  const std::vector<double> timestamps_s = {1712345678.123456, 1712345678.156789, 1712345678.256};
  const std::vector<std::vector<GroundTruthPose>> truth = {
      {{1, MakePose({0.1F, -0.2F, 2.5F}, {-0.05621F, -0.136754F, 0.774229F})},
       {7, MakePose({-1.0F, 0.3F, 0.01F}, {0.2F, 0.0F, 1.5F})}},
      {},
      {{1, MakePose({3.0F, 0.1F, -0.1F}, {-0.001F, 0.002F, 0.5F})}}};
  {
    BopSceneWriter writer(folder);
    for (std::size_t i = 0; i < ids.size(); ++i) writer.Write(SyntheticFrame(ids[i], timestamps_s[i], true), truth[i]);
    EXPECT_EQ(writer.n_written(), 3U);
    writer.Finish();
  }
  EXPECT_TRUE(fs::exists(folder / "depth" / "000005.png"));
  EXPECT_TRUE(fs::exists(folder / "rgb" / "000009.png"));
  EXPECT_TRUE(fs::exists(folder / "scene_gt.json"));
  EXPECT_TRUE(fs::exists(folder / "frames.json"));
  EXPECT_FALSE(fs::exists(folder / "scene_camera.json.tmp"));

  auto reader = OpenSequence(folder);
  const SequenceInfo& info = reader->info();
  EXPECT_EQ(info.format, SequenceFormat::kBop);
  EXPECT_EQ(SequenceFormatName(info.format), "BOP");
  EXPECT_EQ(info.n_frames, 3U);
  EXPECT_EQ(info.frame_ids, ids);
  EXPECT_EQ(info.depth_width_px, 64);
  EXPECT_EQ(info.depth_height_px, 48);
  EXPECT_EQ(info.intrinsics, SmallIntrinsics());
  EXPECT_EQ(info.intrinsics_source, "scene_camera.json");
  EXPECT_TRUE(info.has_color);
  EXPECT_EQ(info.n_frames_with_color, 3U);
  EXPECT_TRUE(info.has_timestamps);
  EXPECT_TRUE(info.has_object_ground_truth);
  EXPECT_FALSE(info.has_camera_ground_truth);
  EXPECT_EQ(info.obj_ids, (std::vector<int>{1, 7}));
  EXPECT_FLOAT_EQ(info.depth_unit_m, 0.001F);

  for (std::size_t i = 0; i < ids.size(); ++i) {
    const RgbdFrame frame = reader->ReadFrame(i);
    const RgbdFrame written = SyntheticFrame(ids[i], timestamps_s[i], true);
    EXPECT_EQ(frame.frame_index, ids[i]);
    EXPECT_EQ(frame.depth, written.depth);
    EXPECT_EQ(frame.color, written.color);
    EXPECT_EQ(frame.intrinsics, written.intrinsics);
    EXPECT_EQ(frame.depth_unit_m, written.depth_unit_m);
    EXPECT_EQ(frame.timestamp_s, timestamps_s[i]);  // exact: doubles are written round-trip
    const std::vector<GroundTruthPose> poses = reader->ObjectGroundTruth(i);
    ASSERT_EQ(poses.size(), truth[i].size());
    for (std::size_t j = 0; j < poses.size(); ++j) {
      EXPECT_EQ(poses[j].obj_id, truth[i][j].obj_id);
      EXPECT_LT((poses[j].camera_T_model.translation() - truth[i][j].camera_T_model.translation()).norm(), 1e-6F);
      EXPECT_LT(RotationAngleBetweenRad(poses[j].camera_T_model, truth[i][j].camera_T_model), 1e-6F);
    }
    EXPECT_FALSE(reader->CameraGroundTruth(i).has_value());
  }
}

TEST(BopRoundTripTest, JsonNumbersAreTheFloatsShortestForm) {
  const fs::path folder = WriteSmallScene("bop_short_numbers");
  const std::string camera = ReadText(folder / "scene_camera.json");
  EXPECT_NE(camera.find("[57.12346,0.0,31.5,0.0,58.5,23.75,0.0,0.0,1.0]"), std::string::npos) << camera;
  EXPECT_NE(camera.find("\"depth_scale\":1.0"), std::string::npos) << camera;
  EXPECT_NE(camera.find("\n  \"2\": "), std::string::npos) << "one im_id per line: " << camera;
  EXPECT_FALSE(fs::exists(folder / "scene_gt.json")) << "no ground truth given, so no scene_gt.json";
  auto reader = OpenSequence(folder);
  EXPECT_FALSE(reader->info().has_object_ground_truth);
  EXPECT_TRUE(reader->ObjectGroundTruth(0).empty());
  EXPECT_FALSE(reader->info().has_color);
  EXPECT_FALSE(reader->ReadFrame(0).HasColor());
}

TEST(BopWriterTest, DuplicateFrameIndexIsAnError) {
  const fs::path folder = ScratchDir("bop_writer_duplicate");
  BopSceneWriter writer(folder);
  writer.Write(SyntheticFrame(4, 0.0, true));
  EXPECT_EQ(ErrorMessage([&] { writer.Write(SyntheticFrame(4, 1.0, true)); }),
            folder.string() + ": frame_index 4: written twice; expected each frame_index (BOP im_id) once");
  EXPECT_EQ(writer.n_written(), 1U);
}

TEST(BopWriterTest, ColourOnSomeFramesOnlyIsAnError) {
  const fs::path folder = ScratchDir("bop_writer_colour_mix");
  BopSceneWriter writer(folder);
  writer.Write(SyntheticFrame(0, 0.0, true));
  EXPECT_EQ(ErrorMessage([&] { writer.Write(SyntheticFrame(1, 0.1, false)); }),
            folder.string() +
                ": frame_index 1: has no colour but earlier frames had; expected colour on every frame or on none");
}

TEST(BopWriterTest, IntrinsicsForAnotherImageSizeAreAnError) {
  const fs::path folder = ScratchDir("bop_writer_intrinsics_size");
  BopSceneWriter writer(folder);
  RgbdFrame frame = SyntheticFrame(2, 0.0, false);
  frame.intrinsics = CameraIntrinsics::KinectV1();  // 640x480, for a smaller depth image
  EXPECT_EQ(ErrorMessage([&] { writer.Write(frame); }),
            folder.string() + ": frame_index 2: intrinsics: are for a 640x480 image; expected the depth size " +
                std::to_string(frame.depth.width) + "x" + std::to_string(frame.depth.height));
  EXPECT_EQ(writer.n_written(), 0U);
}

TEST(BopWriterTest, DestructorFinishesTheScene) {
  const fs::path folder = ScratchDir("bop_writer_destructor");
  {
    BopSceneWriter writer(folder);
    writer.Write(SyntheticFrame(0, 0.0, false));
    writer.Write(SyntheticFrame(1, 0.5, false));
  }
  auto reader = OpenSequence(folder);
  EXPECT_EQ(reader->info().n_frames, 2U);
  EXPECT_EQ(reader->ReadFrame(1).timestamp_s, 0.5);
}

TEST(BopWriterTest, WriteAfterFinishIsKeptByTheNextFinish) {
  const fs::path folder = ScratchDir("bop_writer_checkpoint");
  BopSceneWriter writer(folder);
  writer.Write(SyntheticFrame(0, 0.0, false));
  writer.Finish();  // a checkpoint
  EXPECT_EQ(OpenSequence(folder)->info().n_frames, 1U);
  writer.Write(SyntheticFrame(1, 0.1, false));
  writer.Finish();
  EXPECT_EQ(OpenSequence(folder)->info().n_frames, 2U);
}

TEST(BopWriterTest, EncoderThreadsWriteTheSameFilesAsWritingInline) {
  BopWriterOptions inline_options;
  BopWriterOptions threaded_options;
  threaded_options.n_encoder_threads = 2;
  threaded_options.max_pending_frames = 3;
  const fs::path inline_folder = ScratchDir("bop_writer_inline");
  const fs::path threaded_folder = ScratchDir("bop_writer_threads");
  {
    BopSceneWriter inline_writer(inline_folder, inline_options);
    BopSceneWriter threaded_writer(threaded_folder, threaded_options);
    RgbdFrame frame;
    for (int i = 0; i < 20; ++i) {
      frame = SyntheticFrame(i, 0.1 * i, true);
      inline_writer.Write(frame, {GroundTruthPose{1, MakePose({0.1F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.5F})}});
      threaded_writer.Write(frame, {GroundTruthPose{1, MakePose({0.1F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.5F})}});
      frame.depth.pixels.assign(frame.depth.pixels.size(), 0);  // the writer copied it: changing it now changes nothing
    }
    inline_writer.Finish();
    threaded_writer.Finish();
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(inline_folder)) {
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), inline_folder));
  }
  ASSERT_EQ(files.size(), 43U);  // 20 depth, 20 rgb, 3 JSON
  for (const fs::path& file : files) {
    std::ifstream a(inline_folder / file, std::ios::binary), b(threaded_folder / file, std::ios::binary);
    const std::string bytes_a((std::istreambuf_iterator<char>(a)), {});
    const std::string bytes_b((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(bytes_a, bytes_b) << file;
  }
}

TEST(BopWriterTest, AnEncoderThreadsErrorIsThrownByALaterCall) {
  const fs::path folder = ScratchDir("bop_writer_thread_error");
  BopWriterOptions options;
  options.n_encoder_threads = 1;
  BopSceneWriter writer(folder, options);
  fs::create_directories(folder / "depth" / "000001.png");  // a folder where the image must go
  writer.Write(SyntheticFrame(1, 0.0, false));
  try {
    writer.Finish();
    FAIL() << "Finish() did not report the failed image";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("000001.png"), std::string::npos) << error.what();
  }
  options.n_encoder_threads = -1;
  EXPECT_THROW(BopSceneWriter(ScratchDir("bop_writer_bad_threads"), options), Error);
}

TEST(BopWriterTest, DepthInAnotherUnitIsRescaledWithRounding) {
  const fs::path folder = ScratchDir("bop_writer_rescale");
  RgbdFrame frame = SyntheticFrame(0, 0.0, false);
  frame.depth_unit_m = 1.0F / 5000.0F;  // TUM units
  frame.depth = DepthImage(64, 48, 0);
  frame.depth.at(0, 0) = 5000;   // 1 m     -> 1000 mm
  frame.depth.at(1, 0) = 2502;   // 0.5004 m -> 500.4 -> 500
  frame.depth.at(2, 0) = 2503;   // 0.5006 m -> 500.6 -> 501
  frame.depth.at(3, 0) = 65535;  // 13.107 m -> 13107
  RgbdFrame far = SyntheticFrame(1, 0.1, false);
  far.depth_unit_m = 0.01F;  // cm
  far.depth = DepthImage(64, 48, 0);
  far.depth.at(0, 0) = 6553;  // 65.53 m -> 65530 mm
  far.depth.at(1, 0) = 6554;  // 65.54 m: too far for uint16 mm -> 0, no measurement
  {
    BopSceneWriter writer(folder, {0.001F, false});
    writer.Write(frame);
    writer.Write(far);
  }
  auto reader = OpenSequence(folder);
  const RgbdFrame near_read = reader->ReadFrame(0);
  EXPECT_EQ(near_read.depth_unit_m, 0.001F);
  EXPECT_EQ(near_read.depth.at(0, 0), 1000);
  EXPECT_EQ(near_read.depth.at(1, 0), 500);
  EXPECT_EQ(near_read.depth.at(2, 0), 501);
  EXPECT_EQ(near_read.depth.at(3, 0), 13107);
  EXPECT_EQ(near_read.depth.at(4, 0), 0);
  const RgbdFrame far_read = reader->ReadFrame(1);
  EXPECT_EQ(far_read.depth.at(0, 0), 65530);
  EXPECT_EQ(far_read.depth.at(1, 0), 0);
}

TEST(BopWriterTest, DepthScaleIsWrittenInMmPerUnit) {
  const fs::path folder = ScratchDir("bop_writer_depth_scale");
  {
    BopSceneWriter writer(folder, {0.0001F, false});
    RgbdFrame frame = SyntheticFrame(0, 0.0, false);
    frame.depth_unit_m = 0.0001F;
    writer.Write(frame);
  }
  EXPECT_NE(ReadText(folder / "scene_camera.json").find("\"depth_scale\":0.1}"), std::string::npos);
  EXPECT_FLOAT_EQ(OpenSequence(folder)->ReadFrame(0).depth_unit_m, 0.0001F);
}

// ---------------------------------------------------------------------------------------
// Streaming, detection and a folder with a gap.

TEST(SequenceStreamTest, NextReturnsEveryFrameInOrderThenNullopt) {
  const fs::path folder = WriteSmallScene("sequence_stream");
  auto reader = OpenSequence(folder);
  std::vector<std::int64_t> seen;
  while (const std::optional<RgbdFrame> frame = reader->Next()) seen.push_back(frame->frame_index);
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_FALSE(reader->Next().has_value());
}

TEST(SequenceStreamTest, WithoutFramesJsonTimestampsArePositionOverNominalRate) {
  const fs::path folder = WriteSmallScene("sequence_nominal_rate");
  fs::remove(folder / "frames.json");
  auto reader = OpenSequence(folder);
  EXPECT_FALSE(reader->info().has_timestamps);
  EXPECT_DOUBLE_EQ(reader->ReadFrame(2).timestamp_s, 2.0 / reader->info().nominal_rate_hz);
}

TEST(SequenceOpenTest, DetectsBopSceneDatasetRootTumAndNeither) {
  const fs::path root = ScratchDir("sequence_detect");
  const fs::path scene = root / "bop" / "test" / "000003";
  {
    BopSceneWriter writer(scene);
    writer.Write(SyntheticFrame(0, 0.0, false));
  }
  EXPECT_EQ(OpenSequence(scene)->info().path, scene);
  EXPECT_EQ(OpenSequence(root / "bop")->info().path, root / "bop" / "test" / "000003");

  const fs::path tum = root / "tum";
  fs::create_directories(tum / "depth");
  WriteDepthPng(tum / "depth" / "1.0.png", SyntheticDepth(64, 48, 0));
  WriteText(tum / "depth.txt", "1.0 depth/1.0.png\n");
  WriteText(tum / "rgb.txt", "");
  EXPECT_EQ(OpenSequence(tum)->info().format, SequenceFormat::kTum);
  EXPECT_EQ(SequenceFormatName(SequenceFormat::kTum), "TUM");

  const fs::path neither = root / "neither";
  fs::create_directories(neither / "depth");
  WriteText(neither / "rgb.txt", "");
  EXPECT_EQ(OpenError(neither), neither.string() +
                                    ": not a sequence folder; expected a BOP scene (scene_camera.json, depth/) or a "
                                    "TUM folder (rgb.txt, depth.txt)");
  EXPECT_EQ(OpenError(root / "absent"), (root / "absent").string() + ": no such folder; expected a BOP scene or a TUM folder");
  EXPECT_EQ(OpenError(tum / "depth.txt"), (tum / "depth.txt").string() + ": not a folder; expected a BOP scene or a TUM folder");
}

TEST(SequenceOpenTest, DatasetRootWithSeveralScenesListsThem) {
  const fs::path root = ScratchDir("sequence_several_scenes");
  for (const char* scene : {"test/000002", "test/000001", "val/000001"}) {
    BopSceneWriter writer(root / scene);
    writer.Write(SyntheticFrame(0, 0.0, false));
  }
  EXPECT_EQ(OpenError(root), root.string() +
                                 ": BOP dataset with 3 scenes (test/000001, test/000002, val/000001); expected one: "
                                 "open a scene folder itself");
}

TEST(SequenceOpenTest, FolderWithAGapNamesTheMissingImageAndItsList) {
  const fs::path folder = WriteSmallScene("sequence_gap");
  fs::remove(folder / "depth" / "000001.png");
  EXPECT_EQ(OpenError(folder), (folder / "depth" / "000001.png").string() + ": missing; scene_camera.json lists im_id 1");
}

TEST(SequenceOpenTest, MissingColourOfOneFrameIsAnError) {
  const fs::path folder = WriteSmallScene("sequence_colour_gap", true);
  fs::remove(folder / "rgb" / "000002.png");
  EXPECT_EQ(OpenError(folder), (folder / "rgb" / "000002.png").string() +
                                   ": missing (nor .jpg); scene_camera.json lists im_id 2 and rgb/ holds colour for "
                                   "other frames");
}

// ---------------------------------------------------------------------------------------
// Malformed BOP JSON, every message verbatim.

struct JsonCase {
  const char* file;
  const char* text;
  const char* message;  // after "<folder>/<file>: "
};

TEST(BopMalformedTest, EveryJsonMistakeIsNamedWithFileKeyAndExpectation) {
  const std::vector<JsonCase> cases = {
      {"scene_camera.json", R"({"3": {"depth_scale": 1.0}})", "im_id 3: cam_K: expected an array of 9 numbers"},
      {"scene_camera.json", R"({"3": {"cam_K": [1, 0, 1, 0, 1, 1, 0, 0], "depth_scale": 1.0}})",
       "im_id 3: cam_K: expected an array of 9 numbers"},
      {"scene_camera.json", R"({"3": {"cam_K": "525", "depth_scale": 1.0}})",
       "im_id 3: cam_K: expected an array of 9 numbers"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0, 319.5, 0, 525, "239.5", 0, 0, 1], "depth_scale": 1.0}})",
       "im_id 3: cam_K: expected an array of 9 numbers"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0.5, 319.5, 0, 525, 239.5, 0, 0, 1], "depth_scale": 1.0}})",
       "im_id 3: cam_K: expected a pinhole matrix [fx, 0, cx, 0, fy, cy, 0, 0, 1] (row-major, no skew)"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1]}})",
       "im_id 3: depth_scale: expected a number (mm per depth unit)"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1], "depth_scale": "1"}})",
       "im_id 3: depth_scale: expected a number (mm per depth unit)"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1], "depth_scale": 0}})",
       "im_id 3: depth_scale: 0 is not a positive finite number; expected mm per depth unit > 0"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1], "depth_scale": -0.1}})",
       "im_id 3: depth_scale: -0.1 is not a positive finite number; expected mm per depth unit > 0"},
      {"scene_camera.json", R"({"3": {"cam_K": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1], "depth_scale": 1e999}})",
       "invalid JSON: number overflow parsing '1e999'"},
      {"scene_camera.json", R"({"3": [1, 2]})", "im_id 3: expected an object with cam_K and depth_scale"},
      {"scene_camera.json", R"({"three": {}})", "key 'three': expected a non-negative integer im_id"},
      {"scene_camera.json", R"({"-1": {}})", "key '-1': expected a non-negative integer im_id"},
      {"scene_camera.json", R"([1, 2, 3])", "expected a JSON object keyed by im_id"},
      {"scene_camera.json", R"({})", "lists no frames; expected at least one im_id"},
      {"scene_camera.json", "{\n  \"0\": {\"cam_K\": [525, 0,\n",
       "invalid JSON: parse error at line 3, column 1: syntax error while parsing value - unexpected end of input; "
       "expected '[', '{', or a literal"},
      {"scene_camera.json", "", "invalid JSON: the file is empty"},
      {"frames.json", "{\"0\": {\"timestamp_s\": 0.0},\n \"1\" {}}",
       "invalid JSON: parse error at line 2, column 6: syntax error while parsing object separator - unexpected '{'; "
       "expected ':'"},
      {"scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0], "cam_t_m2c": [0, 0, 500], "obj_id": 1}]})",
       "im_id 0: instance 0: cam_R_m2c: expected an array of 9 numbers (row-major rotation)"},
      {"scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "obj_id": 1}]})",
       "im_id 0: instance 0: cam_t_m2c: expected an array of 3 numbers (mm)"},
      {"scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 500], "obj_id": "1"}]})",
       "im_id 0: instance 0: obj_id: expected a non-negative integer"},
      {"scene_gt.json",
       R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 500], "obj_id": 1}, {"cam_R_m2c": [2, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 500], "obj_id": 2}]})",
       "im_id 0: instance 1: cam_R_m2c: expected a rotation matrix (orthonormal, determinant +1)"},
      {"scene_gt.json", R"({"0": [{"cam_R_m2c": [-1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 500], "obj_id": 1}]})",
       "im_id 0: instance 0: cam_R_m2c: expected a rotation matrix (orthonormal, determinant +1)"},
      {"scene_gt.json", R"({"0": {"obj_id": 1}})", "im_id 0: expected an array of {cam_R_m2c, cam_t_m2c, obj_id}"},
      {"scene_gt.json", R"({"7": []})", "im_id 7: not in scene_camera.json; expected ground truth of listed frames only"},
      {"frames.json", R"({"0": {"timestamp_s": 0.0}, "1": {"timestamp_s": "0.1"}, "2": {"timestamp_s": 0.2}})",
       "im_id 1: timestamp_s: expected a finite number (seconds)"},
      {"frames.json", R"({"0": {"timestamp_s": 0.0}, "2": {"timestamp_s": 0.2}})",
       "im_id 1: missing; expected timestamp_s for every im_id in scene_camera.json"},
      {"frames.json", R"({"0": {"timestamp_s": 0.0}, "1": {"timestamp_s": 0.1}, "2": {"timestamp_s": 0.2}, "3": {"timestamp_s": 0.3}})",
       "im_id 3: not in scene_camera.json; expected timestamps of listed frames only"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path folder = WriteSmallScene("bop_malformed_json");
    WriteText(folder / cases[i].file, cases[i].text);
    EXPECT_EQ(OpenError(folder), (folder / cases[i].file).string() + ": " + cases[i].message) << "case " << i;
  }
}

TEST(BopMalformedTest, UnusableIntrinsicsUseCameraIntrinsicsProblem) {
  const fs::path folder = WriteSmallScene("bop_malformed_intrinsics");
  const fs::path camera = folder / "scene_camera.json";
  const std::string good = R"("cam_K": [57, 0, 31.5, 0, 58.5, 23.75, 0, 0, 1], "depth_scale": 1.0})";
  WriteText(camera, R"({"0": {)" + good + R"(, "1": {"cam_K": [-57, 0, 31.5, 0, 58.5, 23.75, 0, 0, 1], "depth_scale": 1.0}, "2": {)" + good + "}");
  EXPECT_EQ(OpenError(folder),
            camera.string() + ": im_id 1: cam_K: focal length fx=-57 fy=58.5 is not positive; expected fx, fy > 0 pixels");
  // (JSON cannot hold NaN or infinity: 1e999 is an "invalid JSON: number overflow" above.)
  WriteText(camera, R"({"0": {)" + good + R"(, "1": {"cam_K": [57, 0, 31.5, 0, 0, 23.75, 0, 0, 1], "depth_scale": 1.0}, "2": {)" + good + "}");
  EXPECT_EQ(OpenError(folder),
            camera.string() + ": im_id 1: cam_K: focal length fx=57 fy=0 is not positive; expected fx, fy > 0 pixels");
  WriteText(camera, R"({"0": {)" + good + R"(, "1": {"cam_K": [57, 0, 3150, 0, 58.5, 23.75, 0, 0, 1], "depth_scale": 1.0}, "2": {)" + good + "}");
  EXPECT_EQ(OpenError(folder), camera.string() +
                                   ": im_id 1: cam_K: principal point (3150, 23.75) is far outside the 64x48 image; "
                                   "expected it near the image centre");
}

// ---------------------------------------------------------------------------------------
// Bad depth and colour images, every message verbatim.

TEST(BopMalformedTest, EightBitDepthIsNamed) {
  const fs::path folder = WriteSmallScene("bop_depth_8bit");
  const fs::path second = folder / "depth" / "000001.png";
  WriteGrayPng(second, GrayImage(64, 48, 7));
  EXPECT_EQ(ReadFrameError(folder, 1),
            second.string() + ": depth image is 8-bit with 1 channel(s); expected 16-bit single-channel (uint16) depth");
  // The first frame's header is checked by OpenSequence already.
  const fs::path first = folder / "depth" / "000000.png";
  WriteColorPng(first, SyntheticColor(64, 48, 0));
  EXPECT_EQ(OpenError(folder),
            first.string() + ": depth image is 8-bit with 3 channel(s); expected 16-bit single-channel (uint16) depth");
}

TEST(BopMalformedTest, WrongSizeDepthIsComparedWithTheFirstFrame) {
  const fs::path folder = WriteSmallScene("bop_depth_size");
  const fs::path third = folder / "depth" / "000002.png";
  WriteDepthPng(third, SyntheticDepth(32, 24, 0));
  EXPECT_EQ(ReadFrameError(folder, 2), third.string() + ": depth image is 32x24; expected 64x48 like the first frame");
  auto reader = OpenSequence(folder);
  EXPECT_EQ(reader->ReadFrame(1).depth.width, 64) << "the other frames still read";
}

TEST(BopMalformedTest, CorruptTruncatedAndEmptyDepthCannotBeDecoded) {
  const fs::path folder = WriteSmallScene("bop_depth_corrupt");
  const fs::path second = folder / "depth" / "000001.png";
  const std::string png = ReadText(second);
  ASSERT_GT(png.size(), 200U);
  const std::string expected = second.string() + ": cannot decode the image (corrupt or truncated?)";

  WriteText(second, png.substr(0, png.size() / 2));  // truncated in the pixel data
  EXPECT_EQ(ReadFrameError(folder, 1), expected) << "truncated";
  std::string flipped = png;
  for (std::size_t i = 60; i < 160; ++i) flipped[i] = static_cast<char>(flipped[i] ^ 0x5A);
  WriteText(second, flipped);  // corrupt pixel data (bad CRC and zlib stream)
  EXPECT_EQ(ReadFrameError(folder, 1), expected) << "corrupt";
  WriteText(second, png.substr(0, 20));  // truncated in the header
  EXPECT_EQ(ReadFrameError(folder, 1), expected) << "truncated header";
  WriteText(second, "");
  EXPECT_EQ(ReadFrameError(folder, 1), expected) << "empty";
  WriteText(second, "this is not a PNG file at all, just some text");
  EXPECT_EQ(ReadFrameError(folder, 1), expected) << "not a PNG";

  const fs::path first = folder / "depth" / "000000.png";
  WriteText(first, "");
  EXPECT_EQ(OpenError(folder), first.string() + ": cannot decode the image (corrupt or truncated?)");
}

TEST(BopReaderTest, ColourMayBeJpgNamed) {
  const fs::path folder = WriteSmallScene("bop_colour_jpg", true);
  // The decoder goes by content, so a PNG under the .jpg name checks the name lookup.
  fs::rename(folder / "rgb" / "000001.png", folder / "rgb" / "000001.jpg");
  auto reader = OpenSequence(folder);
  EXPECT_EQ(reader->ReadFrame(1).color, SyntheticColor(64, 48, 1));
  EXPECT_EQ(reader->ReadFrame(2).color, SyntheticColor(64, 48, 2));
}

TEST(BopReaderTest, AnEmptyRgbFolderMeansNoColour) {
  const fs::path folder = WriteSmallScene("bop_empty_rgb", false);
  fs::create_directories(folder / "rgb");
  auto reader = OpenSequence(folder);
  EXPECT_FALSE(reader->info().has_color);
  EXPECT_FALSE(reader->ReadFrame(0).HasColor());
}

TEST(BopMalformedTest, ColourOfAnotherSizeThanItsDepthIsNamed) {
  const fs::path folder = WriteSmallScene("bop_colour_size", true);
  const fs::path colour = folder / "rgb" / "000001.png";
  WriteColorPng(colour, SyntheticColor(32, 24, 1));
  EXPECT_EQ(ReadFrameError(folder, 1),
            colour.string() + ": colour image is 32x24; expected 64x48 like its depth image (registered)");
  WriteText(colour, "");
  EXPECT_EQ(ReadFrameError(folder, 1), colour.string() + ": cannot decode the image (corrupt or truncated?)");
}

TEST(BopMalformedTest, SixteenBitColourIsNamed) {
  const fs::path folder = WriteSmallScene("bop_colour_16bit", true);
  const fs::path colour = folder / "rgb" / "000000.png";
  WriteDepthPng(colour, SyntheticDepth(64, 48, 0));
  EXPECT_EQ(ReadFrameError(folder, 0),
            colour.string() + ": colour image is 16-bit with 1 channel(s); expected 8-bit grey, RGB or RGBA");
}

TEST(SequenceCodecTest, GreyColourIsReplicatedAndPngHeaderIsReadWithoutDecoding) {
  const fs::path folder = ScratchDir("sequence_codec");
  GrayImage gray(5, 3, 0);
  gray.at(4, 2) = 200;
  WriteGrayPng(folder / "gray.png", gray);
  const ColorImage color = ReadColorImage(folder / "gray.png");
  ASSERT_EQ(color.width, 5);
  EXPECT_EQ(color.at(4, 2), (Rgb8{200, 200, 200}));
  const PngHeader header = ReadPngHeader(folder / "gray.png");
  EXPECT_EQ(header.width_px, 5);
  EXPECT_EQ(header.height_px, 3);
  EXPECT_EQ(header.bit_depth, 8);
  EXPECT_EQ(header.n_channels, 1);
  WriteColorPng(folder / "rgb.png", SyntheticColor(7, 4, 3));
  EXPECT_EQ(ReadColorImage(folder / "rgb.png"), SyntheticColor(7, 4, 3)) << "RGB order survives OpenCV's BGR";
  EXPECT_EQ(ErrorMessage([&] { (void)ReadDepthPng(folder / "absent.png"); }),
            (folder / "absent.png").string() + ": cannot open the file for reading");
}

// ---------------------------------------------------------------------------------------
// TUM RGB-D folders.

// depth/<t>.png for each time, with the depth value 5000 (1 m) + 100 × its index at (0, 0);
// rgb/<t>.png with red = its index, so the test can tell which rgb frame was associated.
void WriteTumImages(const fs::path& folder, const std::vector<std::string>& depth_times,
                    const std::vector<std::string>& rgb_times) {
  fs::create_directories(folder / "depth");
  fs::create_directories(folder / "rgb");
  std::string depth_list = "# depth maps\n# file: 'rgbd_dataset_test.bag'\n# timestamp filename\n";
  for (std::size_t i = 0; i < depth_times.size(); ++i) {
    DepthImage depth(64, 48, 0);
    depth.at(0, 0) = static_cast<std::uint16_t>(5000 + 100 * i);
    WriteDepthPng(folder / "depth" / (depth_times[i] + ".png"), depth);
    depth_list += depth_times[i] + " depth/" + depth_times[i] + ".png\n";
  }
  std::string rgb_list = "# color images\n";
  for (std::size_t i = 0; i < rgb_times.size(); ++i) {
    WriteColorPng(folder / "rgb" / (rgb_times[i] + ".png"), ColorImage(64, 48, Rgb8{static_cast<std::uint8_t>(i), 0, 0}));
    rgb_list += rgb_times[i] + " rgb/" + rgb_times[i] + ".png\r\n";  // CRLF too
  }
  WriteText(folder / "depth.txt", depth_list);
  WriteText(folder / "rgb.txt", rgb_list);
}

TEST(TumReaderTest, AssociatesNearestRgbWithin20msOneToOneLikeAssociatePy) {
  const fs::path folder = ScratchDir("tum_associate");
  // depth 0 ↔ rgb 0 (5 ms); depth 1 ↔ rgb 1 (15 ms); depth 2 has none within 20 ms (25 ms);
  // depths 3 and 4 both want rgb 3: depth 4 is closer (2 ms vs 8 ms) and wins it, depth 3 gets
  // rgb 2 (12 ms), as associate.py's greedy matching does.
  // (Depth 2 is 18 ms from rgb 1, but depth 1 is closer to it.)
  WriteTumImages(folder, {"100.000000", "100.033000", "100.066000", "100.100000", "100.106000"},
                 {"100.005000", "100.048000", "100.088000", "100.108000"});
  auto reader = OpenSequence(folder);
  const SequenceInfo& info = reader->info();
  EXPECT_EQ(info.format, SequenceFormat::kTum);
  EXPECT_EQ(info.n_frames, 5U);
  EXPECT_EQ(info.frame_ids, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(info.has_color);
  EXPECT_EQ(info.n_frames_with_color, 4U);
  EXPECT_TRUE(info.has_timestamps);
  EXPECT_FALSE(info.has_camera_ground_truth);
  EXPECT_FLOAT_EQ(info.depth_unit_m, 1.0F / 5000.0F);
  EXPECT_EQ(info.intrinsics_source, "TUM ROS default (fx=fy=525, cx=319.5, cy=239.5)");
  EXPECT_EQ(info.intrinsics.fx_px, 525.0F);
  EXPECT_EQ(info.intrinsics.cy_px, 239.5F);
  EXPECT_EQ(info.intrinsics.width_px, 64);

  const std::vector<int> expected_rgb = {0, 1, -1, 2, 3};
  for (std::size_t i = 0; i < 5; ++i) {
    const RgbdFrame frame = reader->ReadFrame(i);
    EXPECT_EQ(frame.frame_index, static_cast<std::int64_t>(i));
    EXPECT_FLOAT_EQ(frame.DepthAtM(0, 0), 1.0F + 0.02F * static_cast<float>(i));
    EXPECT_EQ(frame.HasColor(), expected_rgb[i] >= 0) << "frame " << i;
    if (frame.HasColor()) {
      EXPECT_EQ(frame.color.at(5, 5).r, expected_rgb[i]) << "frame " << i;
    }
    EXPECT_TRUE(reader->ObjectGroundTruth(i).empty());
  }
  EXPECT_DOUBLE_EQ(reader->ReadFrame(1).timestamp_s, 100.033);
}

TEST(TumReaderTest, CameraGroundTruthIsInterpolatedAtTheDepthTime) {
  const fs::path folder = ScratchDir("tum_ground_truth");
  WriteTumImages(folder, {"9.000", "10.000", "10.250", "11.000", "12.500"}, {});
  // world_T_camera: rotation about z from 0 to 90° and translation x from 0 to 1 m over 10 s..12 s.
  const double s = std::sqrt(0.5);
  WriteText(folder / "groundtruth.txt",
            "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
            "10.0 0.0 2.0 0.0 0 0 0 1\n"
            "12.0 1.0 2.0 0.0 0 0 " + std::to_string(s) + " " + std::to_string(s) + "\n");
  auto reader = OpenSequence(folder);
  EXPECT_TRUE(reader->info().has_camera_ground_truth);
  EXPECT_FALSE(reader->info().has_color);
  EXPECT_FALSE(reader->CameraGroundTruth(0).has_value()) << "9 s is before the ground truth";
  EXPECT_FALSE(reader->CameraGroundTruth(4).has_value()) << "12.5 s is after the ground truth";
  const auto check = [&](std::size_t position, double alpha) {
    const std::optional<Pose> pose = reader->CameraGroundTruth(position);
    ASSERT_TRUE(pose.has_value()) << position;
    const Pose expected = MakePose({0.0F, 0.0F, static_cast<float>(alpha * M_PI / 2.0)},
                                   {static_cast<float>(alpha), 2.0F, 0.0F});
    EXPECT_LT((pose->translation() - expected.translation()).norm(), 1e-6F) << position;
    EXPECT_LT(RotationAngleBetweenRad(*pose, expected), 1e-6F) << position;
  };
  check(1, 0.0);    // exactly on a sample
  check(2, 0.125);  // 10.25 s
  check(3, 0.5);    // 11 s
}

TEST(TumReaderTest, GroundTruthTimesNearTheLimitsOfADoubleStillInterpolate) {
  // The samples' time difference (about 3.4e308) overflows a double; the pose must not be NaN.
  const fs::path folder = ScratchDir("tum_ground_truth_extreme");
  WriteTumImages(folder, {"1.6e308"}, {});
  WriteText(folder / "groundtruth.txt",
            "-1.7e308 0.0 2.0 0.0 0 0 0 1\n"
            "1.7e308 1.0 2.0 0.0 0 0 0 1\n");
  auto reader = OpenSequence(folder);
  const std::optional<Pose> pose = reader->CameraGroundTruth(0);
  ASSERT_TRUE(pose.has_value());
  EXPECT_TRUE(pose->matrix().allFinite());
  EXPECT_NEAR(pose->translation().x(), (1.6 + 1.7) / 3.4, 1e-5);
}

TEST(TumReaderTest, CameraJsonGivesTheIntrinsics) {
  const fs::path folder = ScratchDir("tum_camera_json");
  WriteTumImages(folder, {"1.0"}, {"1.01"});
  WriteText(folder / "camera.json", R"({"fx": 60.5, "fy": 61.0, "cx": 32.0, "cy": 24.5, "width": 64, "height": 48})");
  auto reader = OpenSequence(folder);
  EXPECT_EQ(reader->info().intrinsics_source, "camera.json");
  EXPECT_EQ(reader->ReadFrame(0).intrinsics.fx_px, 60.5F);
  EXPECT_EQ(reader->ReadFrame(0).intrinsics.cy_px, 24.5F);

  WriteText(folder / "camera.json", R"({"fx": 60.5, "fy": 61.0, "cx": 32.0, "cy": 24.5, "width": 640, "height": 480})");
  EXPECT_EQ(OpenError(folder), (folder / "camera.json").string() +
                                   ": width x height 640x480 differ from the depth images' 64x48; expected the depth "
                                   "image size");
  WriteText(folder / "camera.json", R"({"fx": 60.5, "cx": 32.0, "cy": 24.5, "width": 64, "height": 48})");
  EXPECT_EQ(OpenError(folder), (folder / "camera.json").string() + ": fy: expected a number (pixels)");
  WriteText(folder / "camera.json", R"({"fx": 60.5, "fy": 61.0, "cx": 32.0, "cy": 24.5, "width": 64.5, "height": 48})");
  EXPECT_EQ(OpenError(folder), (folder / "camera.json").string() + ": width: expected a positive integer (pixels)");
  WriteText(folder / "camera.json", R"({"fx": 0, "fy": 61.0, "cx": 32.0, "cy": 24.5, "width": 64, "height": 48})");
  EXPECT_EQ(OpenError(folder), (folder / "camera.json").string() +
                                   ": focal length fx=0 fy=61 is not positive; expected fx, fy > 0 pixels");
}

TEST(TumReaderTest, MalformedListsAndMissingImagesAreNamed) {
  const fs::path folder = ScratchDir("tum_malformed");
  WriteTumImages(folder, {"1.0", "2.0"}, {"1.0"});
  const fs::path depth_list = folder / "depth.txt";
  WriteText(depth_list, "# comment\n1.0 depth/1.0.png\nabc depth/2.0.png\n");
  EXPECT_EQ(OpenError(folder), depth_list.string() + ": line 3: expected 'timestamp path' (seconds and an image file)");
  WriteText(depth_list, "1.0 depth/1.0.png extra\n");
  EXPECT_EQ(OpenError(folder), depth_list.string() + ": line 1: expected 'timestamp path' (seconds and an image file)");
  WriteText(depth_list, "2.0 depth/2.0.png\n1.0 depth/1.0.png\n");
  EXPECT_EQ(OpenError(folder),
            depth_list.string() + ": line 2: timestamp 1.0 is not after the previous line's; expected increasing timestamps");
  WriteText(depth_list, "# nothing\n");
  EXPECT_EQ(OpenError(folder), depth_list.string() + ": lists no frames; expected 'timestamp path' lines");
  WriteText(depth_list, "1.0 depth/1.0.png\n\n2.0 depth/2.0.png\n3.0 depth/3.0.png\n");
  EXPECT_EQ(OpenError(folder), (folder / "depth/3.0.png").string() + ": missing; depth.txt lists it on line 4");
  WriteText(depth_list, "1.0 depth/1.0.png\n2.0 depth/2.0.png\n");
  WriteText(folder / "rgb.txt", "2.005 rgb/2.005.png\n");
  EXPECT_EQ(OpenError(folder), (folder / "rgb/2.005.png").string() + ": missing; rgb.txt lists it on line 1");
  WriteText(folder / "rgb.txt", "");
  WriteText(folder / "groundtruth.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0\n");
  EXPECT_EQ(OpenError(folder), (folder / "groundtruth.txt").string() +
                                   ": line 2: expected 8 numbers 'timestamp tx ty tz qx qy qz qw'");
  WriteText(folder / "groundtruth.txt", "1.0 0 0 0 0 0 0 0\n");
  EXPECT_EQ(OpenError(folder), (folder / "groundtruth.txt").string() +
                                   ": line 1: quaternion qx qy qz qw has zero length; expected a unit quaternion");
  fs::remove(folder / "groundtruth.txt");
  WriteGrayPng(folder / "depth" / "2.0.png", GrayImage(64, 48, 1));
  EXPECT_EQ(ReadFrameError(folder, 1), (folder / "depth/2.0.png").string() +
                                           ": depth image is 8-bit with 1 channel(s); expected 16-bit single-channel "
                                           "(uint16) depth");
}

// ---------------------------------------------------------------------------------------
// The real datasets in shared/data (skipped when absent), against their SOURCE.md and
// verification.json figures.

std::size_t CountValid(const DepthImage& depth) {
  return static_cast<std::size_t>(std::count_if(depth.pixels.begin(), depth.pixels.end(), [](std::uint16_t v) { return v != 0; }));
}

TEST(BopRealDataTest, PclMilkOneRegisteredKinectFrameWithExactGroundTruth) {
  const fs::path root = SharedDataDir() / "real" / "pcl-milk";
  TOUCHTRACK_REQUIRE_PATH(root);
  auto reader = OpenSequence(root);  // the dataset root: its one scene test/000001
  const SequenceInfo& info = reader->info();
  EXPECT_EQ(info.path, root / "test" / "000001");
  EXPECT_EQ(info.n_frames, 1U);
  EXPECT_EQ(info.frame_ids, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(info.depth_width_px, 640);
  EXPECT_EQ(info.depth_height_px, 480);
  EXPECT_EQ(info.intrinsics, CameraIntrinsics::KinectV1());
  EXPECT_FLOAT_EQ(info.depth_unit_m, 1e-4F);
  EXPECT_TRUE(info.has_color);
  EXPECT_FALSE(info.has_timestamps);
  EXPECT_EQ(info.obj_ids, (std::vector<int>{1}));
  EXPECT_TRUE(info.unregistered_image_types.empty());

  const RgbdFrame frame = reader->ReadFrame(0);
  EXPECT_EQ(frame.frame_index, 0);
  EXPECT_EQ(frame.color.width, 640);
  EXPECT_EQ(frame.color.height, 480);
  EXPECT_EQ(CountValid(frame.depth), 241407U);  // verification.json depth_valid_px
  float min_z_m = 1e9F;
  float max_z_m = 0.0F;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const float z_m = frame.DepthAtM(x, y);
      if (z_m > 0.0F) {
        min_z_m = std::min(min_z_m, z_m);
        max_z_m = std::max(max_z_m, z_m);
      }
    }
  }
  EXPECT_NEAR(min_z_m, 0.501F, 0.0005F);  // SOURCE.md: scene z range 0.501–2.063 m
  EXPECT_NEAR(max_z_m, 2.063F, 0.0005F);

  const std::vector<GroundTruthPose> truth = reader->ObjectGroundTruth(0);
  ASSERT_EQ(truth.size(), 1U);
  EXPECT_EQ(truth[0].obj_id, 1);
  EXPECT_LT((truth[0].camera_T_model.translation() - Eigen::Vector3f(-0.05621016569F, -0.1367540367F, 0.7742286451F)).norm(),
            1e-6F);
  EXPECT_NEAR(Eigen::AngleAxisf(truth[0].camera_T_model.linear()).angle(), 131.0F * static_cast<float>(M_PI) / 180.0F,
              0.01F);  // SOURCE.md: the random rotation's angle is 131.0°
}

TEST(BopRealDataTest, M3tRealsenseTwoFramesWithoutRegisteredColour) {
  const fs::path root = SharedDataDir() / "real" / "m3t-realsense";
  TOUCHTRACK_REQUIRE_PATH(root);
  auto reader = OpenSequence(root / "test" / "000001");
  const SequenceInfo& info = reader->info();
  EXPECT_EQ(info.frame_ids, (std::vector<std::int64_t>{200, 201}));
  EXPECT_EQ(info.depth_width_px, 848);
  EXPECT_EQ(info.depth_height_px, 480);
  EXPECT_FALSE(info.has_color);
  EXPECT_EQ(info.n_frames_with_color, 0U);
  EXPECT_EQ(info.unregistered_image_types, (std::vector<std::string>{"rgb_unregistered"}));
  EXPECT_FLOAT_EQ(info.depth_unit_m, 0.001F);
  EXPECT_FLOAT_EQ(info.intrinsics.fx_px, 425.773F);
  EXPECT_FLOAT_EQ(info.intrinsics.cy_px, 237.662F);
  EXPECT_EQ(info.obj_ids, (std::vector<int>{1, 2}));

  // verification.json: valid fraction 0.6426002358 / 0.6437966785 of 848x480, 33 / 44 pixels at
  // 65535, median valid depth 549.5 / 545.0 mm.
  const std::vector<std::size_t> n_valid = {261564, 262051};
  const std::vector<std::size_t> n_saturated = {33, 44};
  const std::vector<double> median_mm = {549.5, 545.0};
  std::size_t position = 0;
  while (const std::optional<RgbdFrame> frame = reader->Next()) {
    EXPECT_FALSE(frame->HasColor());
    EXPECT_EQ(frame->frame_index, info.frame_ids[position]);
    std::vector<std::uint16_t> valid;
    for (const std::uint16_t v : frame->depth.pixels) {
      if (v != 0) valid.push_back(v);
    }
    EXPECT_EQ(valid.size(), n_valid[position]);
    EXPECT_EQ(static_cast<std::size_t>(std::count(valid.begin(), valid.end(), 65535)), n_saturated[position]);
    std::sort(valid.begin(), valid.end());
    const double median = 0.5 * (valid[valid.size() / 2 - 1] + valid[valid.size() / 2]);
    EXPECT_DOUBLE_EQ(median, median_mm[position]);
    EXPECT_EQ(reader->ObjectGroundTruth(position).size(), 2U);
    ++position;
  }
  EXPECT_EQ(position, 2U);
}

TEST(BopRealDataTest, VispCastleThirtyFramesWithFractionalDepthScale) {
  const fs::path root = SharedDataDir() / "real" / "visp-castle";
  TOUCHTRACK_REQUIRE_PATH(root);
  auto reader = OpenSequence(root);
  const SequenceInfo& info = reader->info();
  ASSERT_EQ(info.n_frames, 30U);
  for (std::int64_t i = 0; i < 30; ++i) EXPECT_EQ(info.frame_ids[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(info.depth_width_px, 640);
  EXPECT_EQ(info.depth_height_px, 480);
  EXPECT_FLOAT_EQ(info.depth_unit_m, 0.124986647e-3F);
  EXPECT_FALSE(info.has_color);
  EXPECT_EQ(info.unregistered_image_types, (std::vector<std::string>{"gray_unregistered"}));
  EXPECT_FLOAT_EQ(info.intrinsics.fx_px, 476.053619F);
  EXPECT_EQ(reader->ObjectGroundTruth(0).size(), 1U);   // ViSP's initial pose, frame 0 only
  EXPECT_TRUE(reader->ObjectGroundTruth(29).empty());
  const RgbdFrame last = reader->ReadFrame(29);
  EXPECT_EQ(last.frame_index, 29);
  EXPECT_FLOAT_EQ(last.depth_unit_m, 0.124986647e-3F);
  EXPECT_DOUBLE_EQ(last.timestamp_s, 29.0 / 30.0);
  EXPECT_GT(CountValid(last.depth), 100000U);
}

}  // namespace
}  // namespace touchtrack
