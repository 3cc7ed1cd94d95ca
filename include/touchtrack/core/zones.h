// Touch zones: named regions of an object's model frame (metres). A touch's contact point,
// in the model frame, is mapped to the first zone that contains it. Shapes are solids, so
// a zone on a surface is given some thickness around it (e.g. a cylinder sector's radial
// range around the mug's wall), and a point found a little off the surface still maps.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace touchtrack {

// The points with min_m ≤ p ≤ max_m on every axis.
struct BoxZone {
  Eigen::Vector3f min_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f max_m = Eigen::Vector3f::Zero();
};

// The points within radius_m of centre_m.
struct SphereZone {
  Eigen::Vector3f centre_m = Eigen::Vector3f::Zero();
  float radius_m = 0.0F;
};

// A sector of a thick cylinder. For a point p, with h = (p − axis_point) · axis the height
// along the axis and q = p − axis_point − h·axis its offset from the axis: the radius is
// |q| and the angle is that of q from reference_direction, counter-clockwise about the axis
// (right-handed). The point is inside when height_min_m ≤ h ≤ height_max_m,
// radius_min_m ≤ |q| ≤ radius_max_m and the angle, taken in [angle_min_rad,
// angle_min_rad + 2π), is ≤ angle_max_rad. The angle range may straddle ±π
// (e.g. [3, 3.5]); its width is at most 2π.
struct CylinderSectorZone {
  Eigen::Vector3f axis_point_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f axis_direction = Eigen::Vector3f::UnitZ();       // unit
  Eigen::Vector3f reference_direction = Eigen::Vector3f::UnitX();  // unit, perpendicular to the axis: angle 0
  float angle_min_rad = 0.0F;
  float angle_max_rad = 0.0F;
  float height_min_m = 0.0F;
  float height_max_m = 0.0F;
  float radius_min_m = 0.0F;
  float radius_max_m = 0.0F;

  // The angle of p about the axis, in (−π, π], and its height along the axis.
  [[nodiscard]] float AngleOf(const Eigen::Vector3f& p_model) const;
  [[nodiscard]] float HeightOf(const Eigen::Vector3f& p_model) const;
  [[nodiscard]] float RadiusOf(const Eigen::Vector3f& p_model) const;
  // The point at (angle, height, radius) in the model frame.
  [[nodiscard]] Eigen::Vector3f PointAt(float angle_rad, float height_m, float radius_m) const;
};

// The points within max_distance_m of any of points_model_m: a zone given by labelled or
// coloured vertices of the model (io/zone_file.h resolves those against the mesh). Brute
// force over the points (a zone holds hundreds to a few thousand).
struct VertexSetZone {
  std::vector<Eigen::Vector3f> points_model_m;
  float max_distance_m = 0.0F;
};

using ZoneShape = std::variant<BoxZone, SphereZone, CylinderSectorZone, VertexSetZone>;

// The shape's name in files and messages: "box", "sphere", "cylinder_sector", "vertex_set".
[[nodiscard]] const char* ShapeName(const ZoneShape& shape);

// Whether the point (model frame, metres) lies in the shape (boundaries included).
[[nodiscard]] bool Contains(const ZoneShape& shape, const Eigen::Vector3f& p_model);

// What is wrong with the shape ("radius_m -1 is not a length; expected a finite number ≥ 0"), naming
// the field, or nullopt when it is usable.
[[nodiscard]] std::optional<std::string> ShapeProblem(const ZoneShape& shape);

struct Zone {
  int id = 0;        // ≥ 0, unique in its set; -1 means "no zone" wherever a zone id is reported
  std::string name;  // for people: "zone 1", "lid", "handle"
  ZoneShape shape;
};

inline constexpr int kNoZone = -1;

// An ordered list of zones; earlier zones win where zones overlap.
class ZoneSet {
 public:
  ZoneSet() = default;
  // Throws Error "zone <id> '<name>': <problem>" for a bad shape, a negative id or an id
  // used twice.
  explicit ZoneSet(std::vector<Zone> zones);

  [[nodiscard]] const std::vector<Zone>& zones() const { return zones_; }
  [[nodiscard]] std::size_t size() const { return zones_.size(); }
  [[nodiscard]] bool empty() const { return zones_.empty(); }

  // The first zone containing the point (model frame, metres), or nullptr.
  [[nodiscard]] const Zone* ZoneAt(const Eigen::Vector3f& p_model) const;
  // Its id, or kNoZone.
  [[nodiscard]] int ZoneIdAt(const Eigen::Vector3f& p_model) const;
  // The zone with this id, or nullptr.
  [[nodiscard]] const Zone* Find(int id) const;

 private:
  std::vector<Zone> zones_;
};

}  // namespace touchtrack
