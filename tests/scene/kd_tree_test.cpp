#include "touchtrack/scene/kd_tree.h"

#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

std::vector<Eigen::Vector3f> RandomPoints(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-1.0F, 1.0F);
  std::vector<Eigen::Vector3f> points(n);
  for (Eigen::Vector3f& p : points) p = Eigen::Vector3f(coord(rng), coord(rng), coord(rng));
  return points;
}

// Every point with its squared distance to the query, nearest first (the oracle).
std::vector<Neighbor> BruteForce(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& query) {
  std::vector<Neighbor> all(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    all[i] = {static_cast<std::uint32_t>(i), (points[i] - query).squaredNorm()};
  }
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.distance_sq_m2 < b.distance_sq_m2 || (a.distance_sq_m2 == b.distance_sq_m2 && a.index < b.index);
  });
  return all;
}

TEST(KdTreeTest, NearestMatchesBruteForce) {
  const std::vector<Eigen::Vector3f> points = RandomPoints(2000, 7);
  const KdTree tree(points);
  ASSERT_EQ(tree.size(), points.size());
  const std::vector<Eigen::Vector3f> queries = RandomPoints(200, 8);
  for (const std::size_t k : {std::size_t{1}, std::size_t{5}, std::size_t{16}, std::size_t{64}}) {
    for (const Eigen::Vector3f& q : queries) {
      const std::vector<Neighbor> expected = BruteForce(points, q);
      const std::vector<Neighbor> found = tree.Nearest(q, k);
      ASSERT_EQ(found.size(), k);
      for (std::size_t i = 0; i < k; ++i) {
        EXPECT_EQ(found[i].index, expected[i].index) << "k=" << k << " rank " << i;
        EXPECT_FLOAT_EQ(found[i].distance_sq_m2, expected[i].distance_sq_m2);
      }
    }
  }
}

TEST(KdTreeTest, NearestOfATreePointIsItself) {
  const std::vector<Eigen::Vector3f> points = RandomPoints(500, 3);
  const KdTree tree(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::vector<Neighbor> found = tree.Nearest(points[i], 1);
    ASSERT_EQ(found.size(), 1U);
    EXPECT_EQ(found[0].index, i);
    EXPECT_EQ(found[0].distance_sq_m2, 0.0F);
  }
}

TEST(KdTreeTest, WithinRadiusMatchesBruteForce) {
  const std::vector<Eigen::Vector3f> points = RandomPoints(3000, 11);
  const KdTree tree(points);
  const std::vector<Eigen::Vector3f> queries = RandomPoints(100, 12);
  for (const float radius_m : {0.05F, 0.2F, 0.6F}) {
    for (const Eigen::Vector3f& q : queries) {
      std::vector<Neighbor> expected = BruteForce(points, q);
      const float radius_sq_m2 = radius_m * radius_m;
      expected.erase(std::find_if(expected.begin(), expected.end(),
                                  [&](const Neighbor& n) { return n.distance_sq_m2 >= radius_sq_m2; }),
                     expected.end());
      const std::vector<Neighbor> found = tree.WithinRadius(q, radius_m);
      ASSERT_EQ(found.size(), expected.size()) << "radius " << radius_m;
      for (std::size_t i = 0; i < found.size(); ++i) {
        EXPECT_EQ(found[i].index, expected[i].index);
        EXPECT_FLOAT_EQ(found[i].distance_sq_m2, expected[i].distance_sq_m2);
        if (i > 0) {
          EXPECT_LE(found[i - 1].distance_sq_m2, found[i].distance_sq_m2);  // nearest first
        }
      }
    }
  }
}

TEST(KdTreeTest, FewerPointsThanKReturnsAll) {
  const std::vector<Eigen::Vector3f> points = RandomPoints(4, 5);
  const KdTree tree(points);
  EXPECT_EQ(tree.Nearest(Eigen::Vector3f::Zero(), 10).size(), 4U);
  EXPECT_TRUE(tree.Nearest(Eigen::Vector3f::Zero(), 0).empty());
}

TEST(KdTreeTest, EmptyTreeFindsNothing) {
  const KdTree tree(std::vector<Eigen::Vector3f>{});
  EXPECT_EQ(tree.size(), 0U);
  EXPECT_TRUE(tree.Nearest(Eigen::Vector3f::Zero(), 3).empty());
  EXPECT_TRUE(tree.WithinRadius(Eigen::Vector3f::Zero(), 1.0F).empty());
}

TEST(KdTreeTest, CopiesPointsAndSurvivesMove) {
  std::vector<Eigen::Vector3f> points = RandomPoints(100, 9);
  const std::vector<Eigen::Vector3f> original = points;
  KdTree tree(points);
  points.assign(points.size(), Eigen::Vector3f::Constant(5.0F));  // the tree must not see this
  const KdTree moved = std::move(tree);
  EXPECT_EQ(moved.points(), original);
  const std::vector<Neighbor> found = moved.Nearest(original[42], 1);
  ASSERT_EQ(found.size(), 1U);
  EXPECT_EQ(found[0].index, 42U);
}

}  // namespace
}  // namespace touchtrack
