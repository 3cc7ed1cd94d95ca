#include "touchtrack/core/point_cloud.h"

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

TEST(PointCloudTest, ConsistencyRequiresEveryPresentArrayToMatchThePoints) {
  PointCloud cloud;
  EXPECT_TRUE(cloud.IsConsistent());
  cloud.points = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones()};
  EXPECT_TRUE(cloud.IsConsistent());
  EXPECT_FALSE(cloud.HasNormals());
  cloud.normals = {Eigen::Vector3f::UnitZ()};
  EXPECT_FALSE(cloud.IsConsistent());
  cloud.normals.push_back(Eigen::Vector3f::UnitZ());
  EXPECT_TRUE(cloud.IsConsistent());
  cloud.pixel_index = {3};
  EXPECT_FALSE(cloud.IsConsistent());
  cloud.Clear();
  EXPECT_TRUE(cloud.empty());
  EXPECT_TRUE(cloud.IsConsistent());
}

}  // namespace
}  // namespace touchtrack
