// Runs the real binary: what it prints and how it exits.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {
namespace {

using testing::CommandRun;
using testing::ReadFile;

// Runs touchtrack with `arguments` in this test's own folder.
CommandRun RunTouchtrack(const std::string& arguments) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  return testing::RunTouchtrack(arguments, testing::ScratchDir(std::string("cli-") + test->name()));
}

TEST(CliTest, InfoDescribesTheBuiltInMug) {
  const std::filesystem::path mug = testing::RepoDataDir() / "models" / "mug.ply";
  const CommandRun run = RunTouchtrack("info '" + mug.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("format      PLY binary_little_endian"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("units       mm (a 'units: mm' comment)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("normals     from the file"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("problems    none found"), std::string::npos) << run.out;
  EXPECT_EQ(run.err, "");
}

TEST(CliTest, MissingFileIsOneLineAndExitCodeTwo) {
  const CommandRun run = RunTouchtrack("info /nonexistent/mug.ply");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: /nonexistent/mug.ply: no such file or folder\n");
  EXPECT_EQ(run.out, "");
}

TEST(CliTest, TruncatedModelIsOneLineAndExitCodeTwo) {
  const std::filesystem::path file = testing::ScratchDir("cli-truncated") / "broken.ply";
  {
    std::ofstream out(file, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\nproperty float y\n"
           "property float z\nend_header\n";
    const std::array<float, 7> some = {0, 0, 0, 1, 1, 1, 2};  // 2⅓ of 10 vertices
    out.write(reinterpret_cast<const char*>(some.data()), sizeof some);
  }
  const CommandRun run = RunTouchtrack("info '" + file.string() + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_EQ(run.err.rfind("touchtrack: " + file.string() + ": ", 0), 0U) << run.err;
}

TEST(CliTest, BadFlagValuesNameTheFlag) {
  const std::filesystem::path mug = testing::RepoDataDir() / "models" / "mug.ply";
  CommandRun run = RunTouchtrack("info '" + mug.string() + "' --color 300,0,0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "touchtrack: --color: '300,0,0' is not a colour; expected R,G,B with components 0-255 (e.g. 20,40,120) "
            "or #rrggbb\n");
  run = RunTouchtrack("info '" + mug.string() + "' --units cm");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("touchtrack: --units: 'cm'", 0), 0U) << run.err;
  run = RunTouchtrack("frobnicate");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST(CliTest, GivenColourOverridesTheModels) {
  const std::filesystem::path mug = testing::RepoDataDir() / "models" / "mug.ply";
  const CommandRun run = RunTouchtrack("info '" + mug.string() + "' --color '#102030'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("colour      #102030 (given)"), std::string::npos) << run.out;
}

TEST(CliTest, ParamsListsEveryStageAndRejectsUnknownOnes) {
  CommandRun run = RunTouchtrack("params");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[scene.unproject]"), std::string::npos);
  EXPECT_NE(run.out.find("  min_depth_m (float, default 0.2, range [0, 20])"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("[scene.pca_normals]"), std::string::npos);
  run = RunTouchtrack("params scene.unproject");
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out.find("[scene.pca_normals]"), std::string::npos) << "filtered to one stage";
  run = RunTouchtrack("params nosuchstage");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("touchtrack: params: 'nosuchstage' is not a stage; expected one of scene.unproject", 0), 0U)
      << run.err;
}

TEST(CliTest, InfoDescribesASequenceFolder) {
  const std::filesystem::path folder = testing::ScratchDir("cli-sequence") / "scene";
  {
    BopSceneWriter writer(folder);
    for (int index = 0; index < 3; ++index) {
      RgbdFrame frame;
      frame.depth = DepthImage(64, 48, 1000);  // 1 m everywhere
      frame.depth.at(0, 0) = 0;                // one pixel without depth
      frame.intrinsics = {64, 48, 50.0F, 50.0F, 31.5F, 23.5F};
      frame.frame_index = 10 + index;
      frame.timestamp_s = 0.1 * index;
      writer.Write(frame, {GroundTruthPose{3, Pose::Identity()}});
    }
    writer.Finish();
  }
  const CommandRun run = RunTouchtrack("info '" + folder.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("format      BOP"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("frames      3 (ids 10–12)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("depth       64x48, 1 mm per unit"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("truth       object poses, obj_id 3"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("first frame 3071 of 3072 pixels have depth (100.0 %), 1000.0 – 1000.0 mm"), std::string::npos) << run.out;
}

TEST(CliTest, InfoOnAFolderThatIsNoSequenceSaysWhatWasExpected) {
  const std::filesystem::path folder = testing::ScratchDir("cli-not-a-sequence");
  const CommandRun run = RunTouchtrack("info '" + folder.string() + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + folder.string() +
                         ": not a sequence folder; expected a BOP scene (scene_camera.json, depth/) or a TUM folder "
                         "(rgb.txt, depth.txt)\n");
}

TEST(CliTest, GenerateWritesAMugWithTheGivenParameters) {
  const std::filesystem::path file = testing::ScratchDir("cli-generate") / "tall.ply";
  CommandRun run = RunTouchtrack("generate mug -o '" + file.string() + "' --set height_m=0.15");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = RunTouchtrack("info '" + file.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find(" x 150.0 mm"), std::string::npos) << run.out;
  run = RunTouchtrack("generate mug -o '" + file.string() + "' --set height_m");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: --set: 'height_m' is not a setting; expected name=value\n");
}

TEST(CliTest, TruncatedDepthImageIsOurOneLineOnly) {
  const std::filesystem::path folder = testing::ScratchDir("cli-truncated-png") / "scene";
  {
    BopSceneWriter writer(folder);
    RgbdFrame frame;
    frame.depth = DepthImage(64, 48);
    frame.intrinsics = {64, 48, 50.0F, 50.0F, 31.5F, 23.5F};
    for (std::size_t i = 0; i < frame.depth.size(); ++i) frame.depth.pixels[i] = static_cast<std::uint16_t>(500 + i);
    writer.Write(frame);
    writer.Finish();
  }
  const std::filesystem::path png = folder / "depth" / "000000.png";
  std::filesystem::resize_file(png, std::filesystem::file_size(png) / 2);
  const CommandRun run = RunTouchtrack("info '" + folder.string() + "'");
  EXPECT_EQ(run.exit_code, 2);
  // libpng would print its own "libpng error: ..." line first; the chunk check prevents it.
  EXPECT_EQ(run.err, "touchtrack: " + png.string() + ": cannot decode the image (corrupt or truncated?)\n");
}

TEST(CliTest, SimulateWritesABopDatasetAndNeverOverwrites) {
  const std::filesystem::path dataset = testing::ScratchDir("cli-simulate") / "static";
  CommandRun run = RunTouchtrack("simulate static -o '" + dataset.string() + "' --ideal --set sim.static_scene.n_frames=3");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dataset / "models" / "obj_000001.ply"));
  EXPECT_TRUE(std::filesystem::exists(dataset / "models" / "models_info.json"));
  run = RunTouchtrack("info '" + dataset.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("frames      3 (ids 0–2)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("truth       object poses, obj_id 1"), std::string::npos) << run.out;
  // A second run into the same folder is refused, and what was written stays.
  run = RunTouchtrack("simulate static -o '" + dataset.string() + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + dataset.string() +
                         ": exists and is not empty; expected a new or empty folder (nothing is overwritten)\n");
  EXPECT_TRUE(std::filesystem::exists(dataset / "test" / "000001" / "depth" / "000002.png"));
}

TEST(CliTest, SimulateIsDeterministicInItsSeed) {
  const std::filesystem::path dir = testing::ScratchDir("cli-simulate-seed");
  const auto depth_bytes = [&](const std::string& name, int seed) {
    const std::filesystem::path dataset = dir / name;
    const CommandRun run = RunTouchtrack("simulate static -o '" + dataset.string() + "' --seed " +
                                         std::to_string(seed) + " --set sim.static_scene.n_frames=1");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return ReadFile(dataset / "test" / "000001" / "depth" / "000000.png");
  };
  const std::string a = depth_bytes("a", 7);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, depth_bytes("b", 7)) << "same seed, same bytes";
  EXPECT_NE(a, depth_bytes("c", 8)) << "another seed, other noise";
}

TEST(CliTest, SimulateRejectsSettingsOfUnknownStages) {
  const std::filesystem::path dataset = testing::ScratchDir("cli-simulate-bad") / "x";
  const CommandRun run = RunTouchtrack("simulate static -o '" + dataset.string() + "' --set sim.bogus.size=1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: --set: 'sim.bogus.size' names no stage of this command; expected stage.name with "
                     "a stage of sim.static_scene, sim.render, sim.kinect, sim.source\n");
}

TEST(CliTest, SimulatePreviewIsAContactSheetPng) {
  const std::filesystem::path dir = testing::ScratchDir("cli-simulate-preview");
  const std::filesystem::path sheet = dir / "sheet.png";
  const CommandRun run = RunTouchtrack("simulate static -o '" + (dir / "data").string() + "' --preview '" +
                                       sheet.string() + "' --set sim.static_scene.n_frames=4");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string png = ReadFile(sheet);
  ASSERT_GE(png.size(), 24U);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // IHDR: three rows (first, middle, last frame) of two half-size cells: 640 × 720.
  const auto big_endian = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24U) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16U) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8U) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_EQ(big_endian(16), 640U);
  EXPECT_EQ(big_endian(20), 720U);
}

TEST(CliTest, GenerateAndSimulateTheDuck) {
  const std::filesystem::path dir = testing::ScratchDir("cli-duck");
  CommandRun run = RunTouchtrack("generate duck -o '" + (dir / "duck.ply").string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = RunTouchtrack("info '" + (dir / "duck.ply").string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("problems    none found"), std::string::npos) << run.out;
  run = RunTouchtrack("simulate static --object duck -o '" + (dir / "data").string() +
                      "' --set sim.static_scene.n_frames=1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = RunTouchtrack("generate teapot -o '" + (dir / "t.ply").string() + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: generate: 'teapot' is not a shape; expected mug or duck\n");
}

}  // namespace
}  // namespace touchtrack
