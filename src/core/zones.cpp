#include "touchtrack/core/zones.h"

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;
constexpr float kUnitTolerance = 1e-3F;  // |direction| − 1 and |reference · axis| allowed

std::string Text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string VectorText(const Eigen::Vector3f& v) {
  std::string text = "(";
  text += Text(v.x());
  text += ", ";
  text += Text(v.y());
  text += ", ";
  text += Text(v.z());
  text += ")";
  return text;
}

std::optional<std::string> RangeProblem(float min_value, float max_value, const char* min_name, const char* max_name) {
  if (!std::isfinite(min_value) || !std::isfinite(max_value)) {
    return std::string(min_name) + " or " + max_name + " is not finite; expected finite numbers";
  }
  if (min_value > max_value) {
    return std::string(min_name) + " " + Text(min_value) + " is more than " + max_name + " " + Text(max_value) +
           "; expected min ≤ max";
  }
  return std::nullopt;
}

std::optional<std::string> Problem(const BoxZone& box) {
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const std::string min_name = std::string("min_m.") + axes[i];
    const std::string max_name = std::string("max_m.") + axes[i];
    if (auto problem = RangeProblem(box.min_m[i], box.max_m[i], min_name.c_str(), max_name.c_str())) return problem;
  }
  return std::nullopt;
}

std::optional<std::string> Problem(const SphereZone& sphere) {
  if (!sphere.centre_m.allFinite()) return "centre_m is not finite; expected finite numbers";
  if (!std::isfinite(sphere.radius_m) || sphere.radius_m < 0.0F) {
    return "radius_m " + Text(sphere.radius_m) + " is not a length; expected a finite number ≥ 0";
  }
  return std::nullopt;
}

std::optional<std::string> Problem(const CylinderSectorZone& sector) {
  if (!sector.axis_point_m.allFinite()) return "axis_point_m is not finite; expected finite numbers";
  if (!sector.axis_direction.allFinite() || std::abs(sector.axis_direction.norm() - 1.0F) > kUnitTolerance) {
    return "axis_direction " + VectorText(sector.axis_direction) + " is not a unit vector; expected length 1";
  }
  if (!sector.reference_direction.allFinite() || std::abs(sector.reference_direction.norm() - 1.0F) > kUnitTolerance) {
    return "reference_direction " + VectorText(sector.reference_direction) + " is not a unit vector; expected length 1";
  }
  if (std::abs(sector.reference_direction.dot(sector.axis_direction)) > kUnitTolerance) {
    return "reference_direction " + VectorText(sector.reference_direction) +
           " is not perpendicular to axis_direction " + VectorText(sector.axis_direction) +
           "; expected a direction across the axis";
  }
  if (auto problem = RangeProblem(sector.angle_min_rad, sector.angle_max_rad, "angle_min_rad", "angle_max_rad")) {
    return problem;
  }
  if (sector.angle_max_rad - sector.angle_min_rad > kTwoPi * (1.0F + 1e-6F)) {
    return "the angle range [" + Text(sector.angle_min_rad) + ", " + Text(sector.angle_max_rad) +
           "] is wider than 2π; expected at most one turn";
  }
  if (auto problem = RangeProblem(sector.height_min_m, sector.height_max_m, "height_min_m", "height_max_m")) {
    return problem;
  }
  if (auto problem = RangeProblem(sector.radius_min_m, sector.radius_max_m, "radius_min_m", "radius_max_m")) {
    return problem;
  }
  if (sector.radius_min_m < 0.0F) {
    return "radius_min_m " + Text(sector.radius_min_m) + " is negative; expected a radius ≥ 0";
  }
  return std::nullopt;
}

std::optional<std::string> Problem(const VertexSetZone& set) {
  if (!std::isfinite(set.max_distance_m) || set.max_distance_m < 0.0F) {
    return "max_distance_m " + Text(set.max_distance_m) + " is not a length; expected a finite number ≥ 0";
  }
  for (std::size_t i = 0; i < set.points_model_m.size(); ++i) {
    if (!set.points_model_m[i].allFinite()) {
      return "points_model_m[" + std::to_string(i) + "] is not finite; expected finite numbers";
    }
  }
  return std::nullopt;
}

bool Inside(const BoxZone& box, const Eigen::Vector3f& p) {
  return (p.array() >= box.min_m.array()).all() && (p.array() <= box.max_m.array()).all();
}

bool Inside(const SphereZone& sphere, const Eigen::Vector3f& p) {
  return (p - sphere.centre_m).squaredNorm() <= sphere.radius_m * sphere.radius_m;
}

bool Inside(const CylinderSectorZone& sector, const Eigen::Vector3f& p) {
  const float height = sector.HeightOf(p);
  if (height < sector.height_min_m || height > sector.height_max_m) return false;
  const float radius = sector.RadiusOf(p);
  if (radius < sector.radius_min_m || radius > sector.radius_max_m) return false;
  if (sector.angle_max_rad - sector.angle_min_rad >= kTwoPi) return true;
  float offset = std::fmod(sector.AngleOf(p) - sector.angle_min_rad, kTwoPi);
  if (offset < 0.0F) offset += kTwoPi;
  return offset <= sector.angle_max_rad - sector.angle_min_rad;
}

bool Inside(const VertexSetZone& set, const Eigen::Vector3f& p) {
  const float max_sq = set.max_distance_m * set.max_distance_m;
  for (const Eigen::Vector3f& q : set.points_model_m) {
    if ((q - p).squaredNorm() <= max_sq) return true;
  }
  return false;
}

}  // namespace

float CylinderSectorZone::HeightOf(const Eigen::Vector3f& p_model) const {
  return (p_model - axis_point_m).dot(axis_direction);
}

float CylinderSectorZone::RadiusOf(const Eigen::Vector3f& p_model) const {
  const Eigen::Vector3f offset = p_model - axis_point_m;
  return (offset - offset.dot(axis_direction) * axis_direction).norm();
}

float CylinderSectorZone::AngleOf(const Eigen::Vector3f& p_model) const {
  const Eigen::Vector3f offset = p_model - axis_point_m;
  const Eigen::Vector3f across = axis_direction.cross(reference_direction);  // angle +π/2
  return std::atan2(offset.dot(across), offset.dot(reference_direction));
}

Eigen::Vector3f CylinderSectorZone::PointAt(float angle_rad, float height_m, float radius_m) const {
  const Eigen::Vector3f across = axis_direction.cross(reference_direction);
  return axis_point_m + height_m * axis_direction +
         radius_m * (std::cos(angle_rad) * reference_direction + std::sin(angle_rad) * across);
}

const char* ShapeName(const ZoneShape& shape) {
  struct Namer {
    const char* operator()(const BoxZone&) const { return "box"; }
    const char* operator()(const SphereZone&) const { return "sphere"; }
    const char* operator()(const CylinderSectorZone&) const { return "cylinder_sector"; }
    const char* operator()(const VertexSetZone&) const { return "vertex_set"; }
  };
  return std::visit(Namer{}, shape);
}

bool Contains(const ZoneShape& shape, const Eigen::Vector3f& p_model) {
  if (!p_model.allFinite()) return false;
  return std::visit([&](const auto& s) { return Inside(s, p_model); }, shape);
}

std::optional<std::string> ShapeProblem(const ZoneShape& shape) {
  return std::visit([](const auto& s) { return Problem(s); }, shape);
}

ZoneSet::ZoneSet(std::vector<Zone> zones) : zones_(std::move(zones)) {
  std::set<int> ids;
  for (const Zone& zone : zones_) {
    const std::string which = "zone " + std::to_string(zone.id) + " '" + zone.name + "'";
    if (zone.id < 0) throw Error(which + ": id is negative; expected an id ≥ 0 (-1 means no zone)");
    if (!ids.insert(zone.id).second) throw Error(which + ": id used twice; expected unique zone ids");
    if (auto problem = ShapeProblem(zone.shape)) throw Error(which + ": " + ShapeName(zone.shape) + ": " + *problem);
  }
}

const Zone* ZoneSet::ZoneAt(const Eigen::Vector3f& p_model) const {
  for (const Zone& zone : zones_) {
    if (Contains(zone.shape, p_model)) return &zone;
  }
  return nullptr;
}

int ZoneSet::ZoneIdAt(const Eigen::Vector3f& p_model) const {
  const Zone* zone = ZoneAt(p_model);
  return zone != nullptr ? zone->id : kNoZone;
}

const Zone* ZoneSet::Find(int id) const {
  for (const Zone& zone : zones_) {
    if (zone.id == id) return &zone;
  }
  return nullptr;
}

}  // namespace touchtrack
