// `touchtrack eval` on a simulated track study: an estimate with a known error reads back
// as that error in the camera frame, and through the calibration pairs in the motion
// capture's frame; bad input is one line and exit code 2.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_paths.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/io/trajectory.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;

int RunCommand(const std::string& arguments, const fs::path& out) {
  const std::string command = std::string("'") + TOUCHTRACK_EXECUTABLE + "' " + arguments + " >'" + out.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Read(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

class EvalCliTest : public ::testing::Test {
 protected:
  // Per test: ctest runs each test in its own process, in parallel.
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("cli-eval-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_EQ(RunCommand("simulate track-study -o '" + (dir_ / "data").string() +
                      "' --object mug --ideal --set sim.track_study.laps=0.02 --set sim.track_study.n_orientations=1"
                      " --set sim.track_study.n_directions=1",
                  dir_ / "simulate.txt"),
              0)
        << Read(dir_ / "simulate.txt");
    // The estimate: the true poses, 5 mm off along the camera's x.
    const std::unique_ptr<SequenceReader> reader = OpenSequence(dir_ / "data" / "test" / "000001");
    std::vector<TumPose> estimate;
    for (std::size_t i = 0; i < reader->size(); ++i) {
      Pose pose = reader->ObjectGroundTruth(i).at(0).camera_T_model;
      pose.translation().x() += 0.005F;
      estimate.push_back(TumPose::FromPose(reader->TimestampS(i), pose));
    }
    WriteTumTrajectory(dir_ / "estimate.txt", estimate, "test estimate");
  }
  fs::path dir_;
};

TEST_F(EvalCliTest, AKnownOffsetIsReportedInTheCameraFrame) {
  const fs::path out = dir_ / "camera.txt";
  ASSERT_EQ(RunCommand("eval --estimate '" + (dir_ / "estimate.txt").string() + "' --truth '" +
                    (dir_ / "data" / "test" / "000001").string() + "' --model mug --json '" + (dir_ / "camera.json").string() + "'",
                out),
            0)
      << Read(out);
  const nlohmann::json report = nlohmann::json::parse(Read(dir_ / "camera.json"));
  EXPECT_NEAR(report["position"]["x"]["mean_abs"].get<double>(), 5.0, 0.01);
  EXPECT_NEAR(report["position"]["y"]["mean_abs"].get<double>(), 0.0, 0.01);
  EXPECT_NEAR(report["position"]["z"]["max_abs"].get<double>(), 0.0, 0.01);
  EXPECT_NEAR(report["angle_deg"]["max_abs"].get<double>(), 0.0, 0.1);  // float rotations: acos near 1
  EXPECT_NEAR(report["add"]["mean_abs"].get<double>(), 5.0, 0.01);
  EXPECT_DOUBLE_EQ(report["add_success"].get<double>(), 1.0);  // 5 mm < 10 % of 124 mm
  EXPECT_EQ(report["n_truth_without_estimate"].get<int>(), 0);
  EXPECT_NE(Read(out).find("accuracy Eq. 4.1"), std::string::npos);
}

TEST_F(EvalCliTest, AScenesGroundTruthAloneScoresAsTheSceneDoes) {
  // The same study as ground truth only (no images): what a streamed study is scored against.
  const fs::path out = dir_ / "out.txt";
  ASSERT_EQ(RunCommand("simulate track-study -o '" + (dir_ / "truth").string() +
                           "' --truth-only --object mug --ideal --set sim.track_study.laps=0.02"
                           " --set sim.track_study.n_orientations=1 --set sim.track_study.n_directions=1",
                       out),
            0)
      << Read(out);
  ASSERT_FALSE(fs::exists(dir_ / "truth" / "test" / "000001" / "depth"));
  for (const std::string name : {"data", "truth"}) {
    ASSERT_EQ(RunCommand("eval --estimate '" + (dir_ / "estimate.txt").string() + "' --truth '" +
                             (dir_ / name / "test" / "000001").string() + "' --json '" + (dir_ / (name + ".json")).string() + "'",
                         out),
              0)
        << Read(out);
  }
  const nlohmann::json scene = nlohmann::json::parse(Read(dir_ / "data.json"));
  EXPECT_EQ(nlohmann::json::parse(Read(dir_ / "truth.json")), scene);
  EXPECT_NEAR(scene["position"]["x"]["mean_abs"].get<double>(), 5.0, 0.01);
  EXPECT_GT(scene["n_matched"].get<int>(), 5);

  EXPECT_EQ(RunCommand("eval --estimate '" + (dir_ / "estimate.txt").string() + "' --truth '" + (dir_ / "truth").string() +
                           "/test'",
                       out),
            2);
  EXPECT_EQ(Read(out), "touchtrack: " + (dir_ / "truth" / "test").string() +
                           ": not a BOP scene; expected a scene folder (scene_camera.json, scene_gt.json) or a dataset of one\n");
}

TEST_F(EvalCliTest, ErrorAgainstDistanceAndAngularSpeedAsJsonAndSvg) {
  const fs::path out = dir_ / "plots.txt";
  ASSERT_EQ(RunCommand("eval --estimate '" + (dir_ / "estimate.txt").string() + "' --truth '" +
                           (dir_ / "data" / "test" / "000001").string() + "' --bins 4 --plots '" + (dir_ / "plots").string() +
                           "' --json '" + (dir_ / "curves.json").string() + "'",
                       out),
            0)
      << Read(out);
  const nlohmann::json report = nlohmann::json::parse(Read(dir_ / "curves.json"));
  for (const char* curve : {"vs_distance_mm", "vs_angular_speed_rad_s"}) {
    ASSERT_EQ(report[curve].size(), 4U) << curve;
    std::size_t n = 0;
    for (const nlohmann::json& bin : report[curve]) {
      n += bin["n"].get<std::size_t>();
      if (bin["n"].get<int>() > 0) {
        EXPECT_NEAR(bin["mean_abs"][0].get<double>(), 5.0, 0.01) << curve;  // the 5 mm offset along x
      }
      EXPECT_LE(bin["low"].get<double>(), bin["high"].get<double>());
    }
    EXPECT_EQ(n, report["n_matched"].get<std::size_t>()) << curve;
  }
  // Every matched sample's rotation error over time, in time order; its largest is the
  // summary's maximum (an offset only: hardly any turn).
  const nlohmann::json& over_time = report["rotation_error_over_time"]["rows"];
  ASSERT_EQ(over_time.size(), report["n_matched"].get<std::size_t>());
  double largest_deg = 0.0;
  for (std::size_t i = 0; i < over_time.size(); ++i) {
    largest_deg = std::max(largest_deg, over_time[i][1].get<double>());
    if (i > 0) {
      EXPECT_GT(over_time[i][0].get<double>(), over_time[i - 1][0].get<double>());
    }
  }
  EXPECT_NEAR(largest_deg, report["angle_deg"]["max_abs"].get<double>(), 1e-9);
  EXPECT_LT(largest_deg, 0.1);
  // The mug 0.6-1.2 m away: the distance bins span that.
  EXPECT_GT(report["vs_distance_mm"][0]["low"].get<double>(), 500.0);
  EXPECT_LT(report["vs_distance_mm"][3]["high"].get<double>(), 1400.0);
  for (const char* name : {"position_error_vs_distance.svg", "position_error_vs_angular_speed.svg",
                           "rotation_error_vs_distance.svg", "rotation_error_vs_angular_speed.svg"}) {
    const std::string svg = Read(dir_ / "plots" / name);
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0U) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
    EXPECT_NE(svg.find("<circle"), std::string::npos) << name;
  }
}

TEST_F(EvalCliTest, CalibrationPairsCompareInTheMotionCapturesFrame) {
  const fs::path out = dir_ / "mocap.txt";
  ASSERT_EQ(RunCommand("eval --estimate '" + (dir_ / "estimate.txt").string() + "' --truth '" +
                    (dir_ / "data" / "test" / "000001" / "mocap_groundtruth.txt").string() + "' --align '" +
                    (dir_ / "data" / "calibration_pairs.tsv").string() + "' --json '" + (dir_ / "mocap.json").string() + "'",
                out),
            0)
      << Read(out);
  const nlohmann::json report = nlohmann::json::parse(Read(dir_ / "mocap.json"));
  // 5 mm along the camera's x is about 5 mm along the mocap's x (Eq. 4.3 is nearly identity in x),
  // plus the calibration's few millimetres.
  EXPECT_NEAR(report["position"]["distance"]["mean_abs"].get<double>(), 5.0, 4.0);
  EXPECT_LT(report["angle_deg"]["mean_abs"].get<double>(), 0.6);
  EXPECT_GT(report["alignment_rms_residual_mm"].get<double>(), 1.0);
}

TEST_F(EvalCliTest, ATrajectoryInItsOwnFrameNeedsPairs) {
  const fs::path out = dir_ / "bad.txt";
  EXPECT_EQ(RunCommand("eval --estimate '" + (dir_ / "estimate.txt").string() + "' --truth '" +
                    (dir_ / "data" / "test" / "000001" / "mocap_groundtruth.txt").string() + "'",
                out),
            2);
  EXPECT_NE(Read(out).find("give --align PAIRS"), std::string::npos) << Read(out);
  EXPECT_EQ(RunCommand("eval --estimate /nonexistent.txt --truth '" + (dir_ / "data" / "test" / "000001").string() + "'", out), 2);
  EXPECT_NE(Read(out).find("/nonexistent.txt"), std::string::npos) << Read(out);
}

}  // namespace
}  // namespace touchtrack
