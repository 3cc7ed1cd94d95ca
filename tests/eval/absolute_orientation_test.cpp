#include "touchtrack/eval/absolute_orientation.h"

#include <random>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// The thesis' Table 4.1 aligned by Horn's method is its Eq. 4.3 (printed to 5 decimals).
TEST(AbsoluteOrientationTest, ThesisTable41GivesEquation43) {
  const std::vector<PointPair> pairs = ReadPointPairs(testing::RepoDataDir() / "thesis" / "table_4_1_calibration_pairs.tsv");
  ASSERT_EQ(pairs.size(), 40U);
  const AbsoluteOrientation result = AlignPointPairs(pairs);
  Eigen::Matrix4d eq_4_3;
  eq_4_3.row(0) = Eigen::RowVector4d(0.99944, 0.02587, 0.02136, 31.09353);
  eq_4_3.row(1) = Eigen::RowVector4d(0.01581, 0.19823, -0.98003, -828.6708);
  eq_4_3.row(2) = Eigen::RowVector4d(-0.02959, 0.97981, 0.19771, 419.31825);
  eq_4_3.row(3) = Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0);
  const Eigen::Matrix4d m = result.b_T_a.matrix();
  EXPECT_LT((m.topLeftCorner<3, 3>() - eq_4_3.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-5) << m;
  EXPECT_LT((m.topRightCorner<3, 1>() - eq_4_3.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), 1e-3) << m;
  EXPECT_EQ(result.n_pairs, 40U);
  EXPECT_GT(result.rms_residual, 1.0);   // Kinect noise: millimetres to centimetres
  EXPECT_LT(result.rms_residual, 50.0);
  EXPECT_GE(result.max_residual, result.rms_residual);
}

TEST(AbsoluteOrientationTest, RecoversAKnownTransformExactlyWithoutNoise) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  Eigen::Isometry3d b_T_a = Eigen::Isometry3d::Identity();
  b_T_a.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  b_T_a.translation() = Eigen::Vector3d(0.3, -1.2, 4.0);
  std::vector<PointPair> pairs;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d a(coordinate(random), coordinate(random), coordinate(random));
    pairs.push_back({a, b_T_a * a});
  }
  const AbsoluteOrientation result = AlignPointPairs(pairs);
  EXPECT_TRUE(result.b_T_a.isApprox(b_T_a, 1e-12));
  EXPECT_LT(result.rms_residual, 1e-12);
  // Three points (a plane) fix it too.
  pairs.resize(3);
  EXPECT_TRUE(AlignPointPairs(pairs).b_T_a.isApprox(b_T_a, 1e-10));
}

TEST(AbsoluteOrientationTest, TooFewOrCollinearPointsAreAnError) {
  std::vector<PointPair> pairs = {{{0, 0, 0}, {1, 0, 0}}, {{1, 0, 0}, {2, 0, 0}}};
  EXPECT_THROW((void)AlignPointPairs(pairs), Error);
  pairs.push_back({{2, 0, 0}, {3, 0, 0}});
  pairs.push_back({{3, 0, 0}, {4, 0, 0}});
  try {
    (void)AlignPointPairs(pairs);
    FAIL() << "collinear points were accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("one line"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace touchtrack
