// Zones: containment of each shape against its definition, angle ranges across ±π, first
// zone wins, and the messages for bad zones verbatim.
#include "touchtrack/core/zones.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

Eigen::Vector3f Vec(float x, float y, float z) {
  Eigen::Vector3f v;
  v.x() = x;
  v.y() = y;
  v.z() = z;
  return v;
}

// A sector about a tilted axis (not z), so the test does not lean on the model's axes.
CylinderSectorZone TiltedSector() {
  CylinderSectorZone sector;
  sector.axis_point_m = Vec(0.1F, -0.2F, 0.3F);
  sector.axis_direction = Vec(1.0F, 1.0F, 0.0F).normalized();
  sector.reference_direction = Vec(0.0F, 0.0F, 1.0F);
  sector.angle_min_rad = -0.5F;
  sector.angle_max_rad = 1.0F;
  sector.height_min_m = 0.01F;
  sector.height_max_m = 0.05F;
  sector.radius_min_m = 0.03F;
  sector.radius_max_m = 0.045F;
  return sector;
}

TEST(ZonesTest, BoxAndSphereContainWhatTheirDefinitionsSay) {
  const BoxZone box{Vec(-0.01F, 0.0F, 0.02F), Vec(0.01F, 0.03F, 0.05F)};
  EXPECT_TRUE(Contains(box, Vec(0.0F, 0.01F, 0.03F)));
  EXPECT_TRUE(Contains(box, Vec(0.01F, 0.03F, 0.05F)));  // a corner: boundaries count
  EXPECT_FALSE(Contains(box, Vec(0.0F, 0.01F, 0.051F)));
  EXPECT_FALSE(Contains(box, Vec(-0.011F, 0.01F, 0.03F)));
  const SphereZone sphere{Vec(0.1F, 0.1F, 0.1F), 0.02F};
  EXPECT_TRUE(Contains(sphere, Vec(0.1F, 0.1F, 0.119F)));
  EXPECT_FALSE(Contains(sphere, Vec(0.1F, 0.1F, 0.121F)));
  EXPECT_FALSE(Contains(sphere, Vec(0.115F, 0.115F, 0.1F)));  // 21 mm away diagonally
  EXPECT_FALSE(Contains(box, Vec(NAN, 0.01F, 0.03F)));
}

TEST(ZonesTest, CylinderSectorMatchesItsCoordinates) {
  const CylinderSectorZone sector = TiltedSector();
  // Points built from (angle, height, radius) are inside exactly when each coordinate is in range.
  for (float angle = -kPi + 0.05F; angle < kPi; angle += 0.1F) {
    for (float height = 0.0F; height < 0.06F; height += 0.004F) {
      for (float radius = 0.02F; radius < 0.05F; radius += 0.004F) {
        const Eigen::Vector3f p = sector.PointAt(angle, height, radius);
        EXPECT_NEAR(sector.AngleOf(p), angle, 1e-4F);
        EXPECT_NEAR(sector.HeightOf(p), height, 1e-6F);
        EXPECT_NEAR(sector.RadiusOf(p), radius, 1e-6F);
        const bool expected = angle >= -0.5F && angle <= 1.0F && height >= 0.01F && height <= 0.05F && radius >= 0.03F &&
                              radius <= 0.045F;
        // Keep off the boundaries, where rounding decides.
        const bool near_edge = std::abs(angle + 0.5F) < 1e-3F || std::abs(angle - 1.0F) < 1e-3F ||
                               std::abs(height - 0.01F) < 1e-5F || std::abs(height - 0.05F) < 1e-5F ||
                               std::abs(radius - 0.03F) < 1e-5F || std::abs(radius - 0.045F) < 1e-5F;
        if (!near_edge) {
          EXPECT_EQ(Contains(sector, p), expected) << angle << " " << height << " " << radius;
        }
      }
    }
  }
}

TEST(ZonesTest, CylinderSectorAngleRangeMayStraddlePi) {
  CylinderSectorZone sector = TiltedSector();
  sector.angle_min_rad = 2.8F;  // 2.8 to 3.8 rad: across +π into the negative angles
  sector.angle_max_rad = 3.8F;
  EXPECT_TRUE(Contains(sector, sector.PointAt(3.0F, 0.03F, 0.04F)));
  EXPECT_TRUE(Contains(sector, sector.PointAt(-3.0F, 0.03F, 0.04F)));  // = 3.28 rad
  EXPECT_TRUE(Contains(sector, sector.PointAt(3.7F - 2.0F * kPi, 0.03F, 0.04F)));
  EXPECT_FALSE(Contains(sector, sector.PointAt(-2.4F, 0.03F, 0.04F)));  // = 3.88 rad
  EXPECT_FALSE(Contains(sector, sector.PointAt(2.7F, 0.03F, 0.04F)));
  sector.angle_min_rad = -4.0F;  // a whole turn: every angle
  sector.angle_max_rad = -4.0F + 2.0F * kPi;
  for (float angle = -3.1F; angle < 3.1F; angle += 0.3F) EXPECT_TRUE(Contains(sector, sector.PointAt(angle, 0.03F, 0.04F)));
}

TEST(ZonesTest, ZoneSetReturnsTheFirstZoneContainingThePoint) {
  const ZoneSet zones({{3, "small", SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.01F}},
                       {1, "large", SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.05F}},
                       {7, "box", BoxZone{Vec(0.1F, 0.1F, 0.1F), Vec(0.2F, 0.2F, 0.2F)}}});
  ASSERT_EQ(zones.size(), 3U);
  EXPECT_EQ(zones.ZoneIdAt(Vec(0.0F, 0.005F, 0.0F)), 3);  // in both spheres: the first listed
  EXPECT_EQ(zones.ZoneIdAt(Vec(0.0F, 0.03F, 0.0F)), 1);
  EXPECT_EQ(zones.ZoneIdAt(Vec(0.15F, 0.15F, 0.15F)), 7);
  EXPECT_EQ(zones.ZoneIdAt(Vec(0.08F, 0.0F, 0.0F)), kNoZone);
  EXPECT_EQ(zones.ZoneAt(Vec(0.08F, 0.0F, 0.0F)), nullptr);
  ASSERT_NE(zones.ZoneAt(Vec(0.0F, 0.03F, 0.0F)), nullptr);
  EXPECT_EQ(zones.ZoneAt(Vec(0.0F, 0.03F, 0.0F))->name, "large");
  ASSERT_NE(zones.Find(7), nullptr);
  EXPECT_STREQ(ShapeName(zones.Find(7)->shape), "box");
  EXPECT_EQ(zones.Find(2), nullptr);
  EXPECT_EQ(ZoneSet().ZoneIdAt(Vec(0.0F, 0.0F, 0.0F)), kNoZone);
}

TEST(ZonesTest, BadZonesAreErrorsNamingZoneAndField) {
  const auto make = [](std::vector<Zone> zones) { return ErrorMessage([&] { (void)ZoneSet(std::move(zones)); }); };
  EXPECT_EQ(make({{-2, "z", SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.01F}}}),
            "zone -2 'z': id is negative; expected an id ≥ 0 (-1 means no zone)");
  EXPECT_EQ(make({{1, "a", SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.01F}}, {1, "b", SphereZone{Vec(0.0F, 0.0F, 0.0F), 0.02F}}}),
            "zone 1 'b': id used twice; expected unique zone ids");
  EXPECT_EQ(make({{1, "a", SphereZone{Vec(0.0F, 0.0F, 0.0F), -1.0F}}}),
            "zone 1 'a': sphere: radius_m -1 is not a length; expected a finite number ≥ 0");
  EXPECT_EQ(make({{2, "b", BoxZone{Vec(0.0F, 0.2F, 0.0F), Vec(0.1F, 0.1F, 0.1F)}}}),
            "zone 2 'b': box: min_m.y 0.2 is more than max_m.y 0.1; expected min ≤ max");
  CylinderSectorZone sector = TiltedSector();
  sector.axis_direction = Vec(0.0F, 0.0F, 2.0F);
  EXPECT_EQ(make({{4, "c", sector}}), "zone 4 'c': cylinder_sector: axis_direction (0, 0, 2) is not a unit vector; expected length 1");
  sector = TiltedSector();
  sector.reference_direction = Vec(1.0F, 0.0F, 0.0F);
  EXPECT_EQ(make({{4, "c", sector}}),
            "zone 4 'c': cylinder_sector: reference_direction (1, 0, 0) is not perpendicular to axis_direction "
            "(0.707107, 0.707107, 0); expected a direction across the axis");
  sector = TiltedSector();
  sector.angle_max_rad = 7.0F;
  EXPECT_EQ(make({{4, "c", sector}}),
            "zone 4 'c': cylinder_sector: the angle range [-0.5, 7] is wider than 2π; expected at most one turn");
  sector = TiltedSector();
  sector.radius_min_m = -0.01F;
  EXPECT_EQ(make({{4, "c", sector}}), "zone 4 'c': cylinder_sector: radius_min_m -0.01 is negative; expected a radius ≥ 0");
}

}  // namespace
}  // namespace touchtrack
