// `touchtrack detect` on simulated BOP scenes and the real pcl-milk and m3t-realsense frames: the printed pose,
// the BOP results CSV against the scene's truth, the JSON lines, the preview and the model
// cache; bad input is one line and exit code 2.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_touchtrack.h"
#include "test_paths.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::CommandRun;

using testing::Quoted;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, separator);) parts.push_back(part);
  return parts;
}

// One row of a BOP results file.
struct BopRow {
  int scene_id = 0;
  long im_id = 0;
  int obj_id = 0;
  double score = 0.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
  double time_s = 0.0;
};

BopRow ParseBopRow(const std::string& line) {
  const std::vector<std::string> fields = Split(line, ',');
  EXPECT_EQ(fields.size(), 7U) << line;
  BopRow row;
  if (fields.size() != 7) return row;
  row.scene_id = std::stoi(fields[0]);
  row.im_id = std::stol(fields[1]);
  row.obj_id = std::stoi(fields[2]);
  row.score = std::stod(fields[3]);
  std::stringstream r(fields[4]);
  for (int i = 0; i < 9; ++i) r >> row.R(i / 3, i % 3);
  std::stringstream t(fields[5]);
  t >> row.t_mm.x() >> row.t_mm.y() >> row.t_mm.z();
  row.time_s = std::stod(fields[6]);
  return row;
}

class DetectCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = touchtrack::testing::ScratchDir(std::string("cli-detect-") +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandRun Run(const std::string& arguments) { return touchtrack::testing::RunTouchtrack(arguments, dir_ / "run"); }
  // A two-frame simulated scene of the mug on a table 1 m away, full sensor model.
  fs::path SimulateMug() {
    const CommandRun run = Run("simulate static -o " + Quoted(dir_ / "data") + " --object mug --set sim.static_scene.n_frames=2");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return dir_ / "data" / "test" / "000001";
  }
  fs::path dir_;
};

TEST_F(DetectCliTest, FindsTheSimulatedMugAndWritesItInTheBopResultsFormat) {
  const fs::path scene = SimulateMug();
  const CommandRun run = Run("detect --model mug --input " + Quoted(scene) + " --all-frames --cache " +
                             Quoted(dir_ / "cache") + " --bop-csv " + Quoted(dir_ / "results.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("frame 0: mug at x "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("found the mug in 2 of 2 frames"), std::string::npos) << run.out;

  const std::unique_ptr<SequenceReader> truth = OpenSequence(scene);
  const std::vector<std::string> lines = Lines(touchtrack::testing::ReadFile(dir_ / "results.csv"));
  ASSERT_GE(lines.size(), 3U);
  EXPECT_EQ(lines.front(), "scene_id,im_id,obj_id,score,R,t,time");
  std::vector<bool> seen(2, false);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const BopRow row = ParseBopRow(lines[i]);
    EXPECT_EQ(row.scene_id, 1);
    EXPECT_EQ(row.obj_id, 1);
    ASSERT_TRUE(row.im_id == 0 || row.im_id == 1) << lines[i];
    EXPECT_GT(row.time_s, 0.0);
    EXPECT_TRUE((row.R * row.R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) << lines[i];
    if (seen[static_cast<std::size_t>(row.im_id)]) continue;  // the best instance of each frame comes first
    seen[static_cast<std::size_t>(row.im_id)] = true;
    const Pose camera_T_model = truth->ObjectGroundTruth(static_cast<std::size_t>(row.im_id)).at(0).camera_T_model;
    // OpenCV camera frame, millimetres: the mug's centre within 10 mm, its axis within 5°.
    const Eigen::Vector3d t_true_mm = 1000.0 * camera_T_model.translation().cast<double>();
    EXPECT_LT((row.t_mm - t_true_mm).norm(), 10.0) << lines[i];
    const Eigen::Vector3d axis_true = camera_T_model.linear().col(2).cast<double>();
    EXPECT_GT(row.R.col(2).dot(axis_true), std::cos(5.0 * M_PI / 180.0)) << lines[i];
  }
  EXPECT_TRUE(seen[0] && seen[1]);
  // The prepared model was cached.
  std::size_t n_cached = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_ / "cache")) n_cached += entry.path().extension() == ".ttmodel";
  EXPECT_EQ(n_cached, 1U);
}

TEST_F(DetectCliTest, JsonLinesPreviewAndTheThesisSpace) {
  const fs::path scene = SimulateMug();
  const CommandRun run = Run("detect --model mug --input " + Quoted(scene) + " --frame 1 --no-cache --json " +
                             Quoted(dir_ / "found.jsonl") + " --preview " + Quoted(dir_ / "preview.png"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = Lines(touchtrack::testing::ReadFile(dir_ / "found.jsonl"));
  ASSERT_EQ(lines.size(), 1U);
  const nlohmann::json record = nlohmann::json::parse(lines.front());
  EXPECT_EQ(record.at("frame"), 1);
  EXPECT_TRUE(record.at("valid").get<bool>());
  EXPECT_EQ(record.at("space"), "thesis");
  ASSERT_FALSE(record.at("instances").empty());
  // The thesis' space: the camera's y and z turned round, so the mug 1.1 m ahead is at z ≈ −1100 mm.
  const std::unique_ptr<SequenceReader> truth = OpenSequence(scene);
  const Eigen::Vector3f t_true = truth->ObjectGroundTruth(1).at(0).camera_T_model.translation() * 1000.0F;
  const nlohmann::json& t = record["instances"][0]["translation_mm"];
  EXPECT_NEAR(t[0].get<double>(), t_true.x(), 10.0);
  EXPECT_NEAR(t[1].get<double>(), -t_true.y(), 10.0);
  EXPECT_NEAR(t[2].get<double>(), -t_true.z(), 10.0);
  EXPECT_GT(record["instances"][0]["score"].get<double>(), 0.22);
  EXPECT_GT(fs::file_size(dir_ / "preview.png"), 1000U);
}

TEST_F(DetectCliTest, NothingToFindIsReportedNotAnError) {
  const CommandRun simulate =
      Run("simulate static -o " + Quoted(dir_ / "data") + " --object duck --set sim.static_scene.n_frames=1");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  const CommandRun run = Run("detect --model mug --input " + Quoted(dir_ / "data" / "test" / "000001") +
                             " --no-cache --bop-csv " + Quoted(dir_ / "results.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("frame 0: no mug found ("), std::string::npos) << run.out;
  EXPECT_EQ(touchtrack::testing::ReadFile(dir_ / "results.csv"), "scene_id,im_id,obj_id,score,R,t,time\n");
}

TEST_F(DetectCliTest, BadInputIsOneLineNamingWhatIsWrong) {
  const fs::path scene = SimulateMug();
  const std::string base = "detect --model mug --no-cache --input " + Quoted(scene);
  struct Case {
    std::string arguments;
    std::string expected;  // in the one line
  };
  const std::vector<Case> cases = {
      {" --plane 1,2,3", "--plane: '1,2,3' is not a plane; expected auto, none or three pixels x1,y1,x2,y2,x3,y3"},
      {" --plane 60,400,320,400,580,400", "collinear"},
      {" --frame 7", "--frame 7: "},
      {" --all-frames --preview x.png", "--preview draws one frame"},
      {" --set detect.no_such=1", "no_such"},
      {" --space sideways", "--space"},
  };
  for (const Case& c : cases) {
    const CommandRun run = Run(base + c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments << "\n" << run.out << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.arguments << "\n" << run.err;
    EXPECT_EQ(Lines(run.err).size(), 1U) << run.err;
  }
  const CommandRun missing = Run("detect --model /nonexistent/cup.ply --input " + Quoted(scene));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "touchtrack: /nonexistent/cup.ply: no such file; expected a model file (.ply, .stl or .obj)\n");
}

TEST_F(DetectCliTest, FindsTheMilkCartonInTheRealKinectFrame) {
  const fs::path data = touchtrack::testing::SharedDataDir() / "real" / "pcl-milk";
  TOUCHTRACK_REQUIRE_PATH(data);
  const CommandRun run = Run("detect --model " + Quoted(data / "models" / "obj_000001.ply") + " --input " +
                             Quoted(data / "test" / "000001") + " --no-cache --bop-csv " + Quoted(dir_ / "milk.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = Lines(touchtrack::testing::ReadFile(dir_ / "milk.csv"));
  ASSERT_GE(lines.size(), 2U) << run.out;
  const BopRow row = ParseBopRow(lines[1]);
  EXPECT_EQ(row.obj_id, 1);  // from the file's name
  const std::unique_ptr<SequenceReader> truth = OpenSequence(data / "test" / "000001");
  const Pose camera_T_model = truth->ObjectGroundTruth(0).at(0).camera_T_model;
  EXPECT_LT((row.t_mm - 1000.0 * camera_T_model.translation().cast<double>()).norm(), 10.0) << lines[1];
  const double cos_angle = ((row.R.transpose() * camera_T_model.linear().cast<double>()).trace() - 1.0) / 2.0;
  EXPECT_GT(cos_angle, std::cos(5.0 * M_PI / 180.0)) << lines[1];
}

// The shampoo bottle of the real RealSense pair (m3t-realsense, 0.37–0.50 m away, a real
// product against its mesh): found within 10 mm and 10° of the reference pose in both frames
// with the verification's tolerances for such close range and model (the defaults are the
// Kinect v1's at 0.6–1.5 m). The triangle beside it is not asserted: about 90 % of its visible
// surface has no depth in these frames (docs/results/detection.md).
TEST_F(DetectCliTest, FindsTheBottleInTheRealRealSenseFrames) {
  const fs::path data = touchtrack::testing::SharedDataDir() / "real" / "m3t-realsense";
  TOUCHTRACK_REQUIRE_PATH(data);
  const CommandRun run = Run("detect --model " + Quoted(data / "models" / "obj_000002.ply") + " --input " +
                             Quoted(data / "test" / "000001") + " --all-frames --no-cache --bop-csv " +
                             Quoted(dir_ / "bottle.csv") +
                             " --set detect.depth_tolerance_m=0.005 --set detect.noise_sigma_m=0.002");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = Lines(touchtrack::testing::ReadFile(dir_ / "bottle.csv"));
  const std::unique_ptr<SequenceReader> truth = OpenSequence(data / "test" / "000001");
  for (std::size_t position = 0; position < 2; ++position) {
    const long im_id = 200 + static_cast<long>(position);
    SCOPED_TRACE("frame " + std::to_string(im_id));
    const auto best = std::find_if(lines.begin() + 1, lines.end(), [&](const std::string& line) {
      return ParseBopRow(line).im_id == im_id;  // rows of a frame are ranked: its first is the best
    });
    ASSERT_NE(best, lines.end()) << run.out;
    const BopRow row = ParseBopRow(*best);
    EXPECT_EQ(row.obj_id, 2);
    Pose camera_T_model = Pose::Identity();
    for (const GroundTruthPose& pose : truth->ObjectGroundTruth(position)) {
      if (pose.obj_id == 2) camera_T_model = pose.camera_T_model;
    }
    EXPECT_LT((row.t_mm - 1000.0 * camera_T_model.translation().cast<double>()).norm(), 10.0) << *best;
    const double cos_angle = ((row.R.transpose() * camera_T_model.linear().cast<double>()).trace() - 1.0) / 2.0;
    EXPECT_GT(cos_angle, std::cos(10.0 * M_PI / 180.0)) << *best;
  }
}

}  // namespace
}  // namespace touchtrack
