#include "touchtrack/io/trajectory.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// This test's own folder (ctest runs the tests in parallel processes), emptied on each call.
std::filesystem::path Scratch() {
  return testing::ScratchDir(std::string("trajectory-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

std::filesystem::path WriteText(const std::string& name, const std::string& text) {
  const std::filesystem::path file = Scratch() / name;
  std::ofstream(file) << text;
  return file;
}

std::string ErrorOf(const std::filesystem::path& file, bool pairs = false) {
  try {
    if (pairs) {
      (void)ReadPointPairs(file);
    } else {
      (void)ReadTumTrajectory(file);
    }
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(TrajectoryTest, TumRoundTripKeepsPosesAndTimes) {
  std::vector<TumPose> poses;
  for (int i = 0; i < 5; ++i) {
    const float f = static_cast<float>(i);
    Vector6f twist;
    twist << 0.1F * f, -0.2F, 1.5F, 0.3F, -0.1F * f, 0.05F;
    poses.push_back(TumPose::FromPose(1305031102.175304 + i / 30.0, ExpSE3(twist)));
  }
  const std::filesystem::path file = Scratch() / "out.txt";
  WriteTumTrajectory(file, poses, "a test\nsecond line");
  const std::vector<TumPose> read = ReadTumTrajectory(file);
  ASSERT_EQ(read.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(read[i].timestamp_s, poses[i].timestamp_s, 1e-6);
    EXPECT_LT((read[i].t_m - poses[i].t_m).norm(), 1e-8);
    EXPECT_LT(read[i].q.angularDistance(poses[i].q), 1e-7);
    EXPECT_TRUE(read[i].ToPose().isApprox(poses[i].ToPose(), 1e-6F));
  }
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# a test");
}

TEST(TrajectoryTest, TumFileFromTheDatasetPageReads) {
  // The example of vision.in.tum.de's file-format page (quaternion normalised on reading).
  const auto file = WriteText("tum.txt",
                              "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
                              "1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986\n"
                              "1305031098.6758 1.3543 0.6306 1.6360 0.6129 0.5966 -0.3316 -0.3980\n");
  const std::vector<TumPose> poses = ReadTumTrajectory(file);
  ASSERT_EQ(poses.size(), 2U);
  EXPECT_NEAR(poses[0].t_m.x(), 1.3563, 1e-12);
  EXPECT_NEAR(poses[0].q.norm(), 1.0, 1e-12);
  EXPECT_NEAR(poses[0].q.w(), -0.3986 / std::sqrt(0.6132 * 0.6132 + 0.5962 * 0.5962 + 0.3311 * 0.3311 + 0.3986 * 0.3986),
              1e-9);
}

TEST(TrajectoryTest, BadTumLinesNameTheFileAndLine) {
  EXPECT_NE(ErrorOf(WriteText("short.txt", "1 2 3\n")).find("short.txt: line 1: expected 8 numbers"), std::string::npos);
  EXPECT_NE(ErrorOf(WriteText("nan.txt", "# c\n1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n")).find("line 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteText("zero.txt", "1 0 0 0 0 0 0 0\n")).find("zero length"), std::string::npos);
  EXPECT_NE(ErrorOf(WriteText("order.txt", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n")).find("line 2: timestamp 1 is not after"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Scratch() / "missing.txt").find("cannot open"), std::string::npos);
  std::vector<TumPose> backwards(2);
  backwards[0].timestamp_s = 1.0;
  EXPECT_THROW(WriteTumTrajectory(Scratch() / "w.txt", backwards, ""), Error);
}

TEST(TrajectoryTest, PointPairsRoundTripAndBadLines) {
  const std::vector<PointPair> pairs = {{{-400.796, 29.09, -1722}, {-398.8401, 836.1707, 119.7003}},
                                        {{1, 2, 3}, {4, 5, 6}}};
  const std::filesystem::path file = Scratch() / "pairs.tsv";
  WritePointPairs(file, pairs, "camera mocap");
  const std::vector<PointPair> read = ReadPointPairs(file);
  ASSERT_EQ(read.size(), 2U);
  EXPECT_LT((read[0].a - pairs[0].a).norm(), 1e-4);
  EXPECT_LT((read[0].b - pairs[0].b).norm(), 1e-4);
  EXPECT_NE(ErrorOf(WriteText("pairs_bad.tsv", "1 2 3 4 5\n"), true).find("pairs_bad.tsv: line 1: expected 6 numbers"),
            std::string::npos);
}

}  // namespace
}  // namespace touchtrack
