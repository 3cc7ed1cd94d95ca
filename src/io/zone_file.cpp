// Zone files and the zone objects' JSON (shared with touch_gt.json). Lengths are mm in the
// file and metres in memory; a float is written at the shortest decimal that reads back as
// the same float.
#include "touchtrack/io/zone_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "io/sequence_readers.h"
#include "io/json_fields.h"
#include "io/json_numbers.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/atomic_file.h"

namespace touchtrack {
namespace {

using OrderedJson = nlohmann::ordered_json;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kMetresPerMm = 0.001;
constexpr int kMaxInt = std::numeric_limits<int>::max();

using json_numbers::FloatForJson;
using json_numbers::MillimetreArray;
using json_numbers::MillimetresForJson;

OrderedJson UnitArray(const Eigen::Vector3f& v) {
  return OrderedJson::array({FloatForJson(v.x()), FloatForJson(v.y()), FloatForJson(v.z())});
}

OrderedJson ZoneJson(const Zone& zone) {
  OrderedJson out;
  out["id"] = zone.id;
  out["name"] = zone.name;
  out["shape"] = ShapeName(zone.shape);
  if (const auto* box = std::get_if<BoxZone>(&zone.shape)) {
    out["min_mm"] = MillimetreArray(box->min_m);
    out["max_mm"] = MillimetreArray(box->max_m);
  } else if (const auto* sphere = std::get_if<SphereZone>(&zone.shape)) {
    out["centre_mm"] = MillimetreArray(sphere->centre_m);
    out["radius_mm"] = MillimetresForJson(sphere->radius_m);
  } else if (const auto* sector = std::get_if<CylinderSectorZone>(&zone.shape)) {
    out["axis_point_mm"] = MillimetreArray(sector->axis_point_m);
    out["axis_direction"] = UnitArray(sector->axis_direction);
    out["reference_direction"] = UnitArray(sector->reference_direction);
    out["angle_min_rad"] = FloatForJson(sector->angle_min_rad);
    out["angle_max_rad"] = FloatForJson(sector->angle_max_rad);
    out["height_min_mm"] = MillimetresForJson(sector->height_min_m);
    out["height_max_mm"] = MillimetresForJson(sector->height_max_m);
    out["radius_min_mm"] = MillimetresForJson(sector->radius_min_m);
    out["radius_max_mm"] = MillimetresForJson(sector->radius_max_m);
  } else {
    throw Error("zone " + std::to_string(zone.id) + " '" + zone.name +
                "': a vertex_set zone has no file form; expected a shape zone (write its label or color entry instead)");
  }
  return out;
}

ZoneShape ReadShape(const fs::path& file, const JsonFields& f, const std::string& shape, const char* expected_shapes) {
  if (shape == "box") {
    return BoxZone{f.Vector("min_mm", kMetresPerMm, " (mm)"), f.Vector("max_mm", kMetresPerMm, " (mm)")};
  }
  if (shape == "sphere") return SphereZone{f.Vector("centre_mm", kMetresPerMm, " (mm)"), f.Mm("radius_mm")};
  if (shape == "cylinder_sector") {
    CylinderSectorZone sector;
    sector.axis_point_m = f.Vector("axis_point_mm", kMetresPerMm, " (mm)");
    sector.axis_direction = f.Vector("axis_direction", 1.0, " (a unit vector)");
    sector.reference_direction = f.Vector("reference_direction", 1.0, " (a unit vector)");
    sector.angle_min_rad = static_cast<float>(f.Number("angle_min_rad", " (rad)"));
    sector.angle_max_rad = static_cast<float>(f.Number("angle_max_rad", " (rad)"));
    sector.height_min_m = f.Mm("height_min_mm");
    sector.height_max_m = f.Mm("height_max_mm");
    sector.radius_min_m = f.Mm("radius_min_mm");
    sector.radius_max_m = f.Mm("radius_max_mm");
    return sector;
  }
  throw FieldError(file, f.Name("shape"), "'" + shape + "' is not a zone shape; expected " + expected_shapes);
}

ZoneEntry ReadEntry(const fs::path& file, const json& value, const std::string& field, bool allow_vertex_zones) {
  if (!value.is_object()) throw FieldError(file, field, "expected an object with id, name and shape");
  const JsonFields f(file, value, field);
  ZoneEntry entry;
  entry.id = f.Int("id", 0, kMaxInt);
  entry.name = f.String("name");
  const std::string shape = f.String("shape");
  if (allow_vertex_zones && shape == "label") {
    entry.source = ZoneSource::kLabel;
    entry.label.label = f.Int("label", std::numeric_limits<int>::min(), kMaxInt);
  } else if (allow_vertex_zones && shape == "color") {
    entry.source = ZoneSource::kColor;
    entry.color.color = f.Color("color");
    entry.color.tolerance = f.Int("tolerance", 0, 255);
  } else {
    const char* expected = allow_vertex_zones ? "box, sphere, cylinder_sector, label or color"
                                              : "box, sphere or cylinder_sector";
    entry.shape = ReadShape(file, f, shape, expected);
    if (auto problem = ShapeProblem(entry.shape)) throw FieldError(file, field, *problem);
  }
  if (entry.IsVertexZone() && f.Has("max_distance_mm")) {
    entry.max_distance_m = f.Mm("max_distance_mm");
    if (entry.max_distance_m < 0.0F) {
      throw FieldError(file, f.Name("max_distance_mm"), "is negative; expected a number ≥ 0 (mm)");
    }
  }
  return entry;
}

// Vertex `i` of the model matches the source.
bool Matches(const LabelZoneSource& source, const Mesh& mesh, std::size_t i) { return mesh.labels[i] == source.label; }

bool Matches(const ColorZoneSource& source, const Mesh& mesh, std::size_t i) {
  const Rgb8& c = mesh.colors[i];
  const auto near = [&source](std::uint8_t a, std::uint8_t b) { return std::abs(int{a} - int{b}) <= source.tolerance; };
  return near(c.r, source.color.r) && near(c.g, source.color.g) && near(c.b, source.color.b);
}

template <class Source>
VertexSetZone VertexSet(const Source& source, const Mesh& mesh, float max_distance_m) {
  VertexSetZone set;
  set.max_distance_m = max_distance_m;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (Matches(source, mesh, i)) set.points_model_m.push_back(mesh.vertices[i]);
  }
  return set;
}

}  // namespace

std::string ZoneEntry::ShapeName() const {
  switch (source) {
    case ZoneSource::kLabel: return "label";
    case ZoneSource::kColor: return "color";
    case ZoneSource::kShape: break;
  }
  return touchtrack::ShapeName(shape);
}

bool ZoneFile::NeedsModel() const {
  for (const ZoneEntry& entry : entries) {
    if (entry.IsVertexZone()) return true;
  }
  return false;
}

std::string ZoneJsonText(const Zone& zone) { return ZoneJson(zone).dump(); }

ZoneFile ParseZoneArray(const fs::path& file, std::string_view zones_json, std::string_view field,
                        bool allow_vertex_zones) {
  const json zones = json::parse(zones_json, nullptr, false);
  if (!zones.is_array()) throw FieldError(file, field, "expected an array of zones");
  ZoneFile out;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    out.entries.push_back(
        ReadEntry(file, zones[i], std::string(field) + "[" + std::to_string(i) + "]", allow_vertex_zones));
  }
  return out;
}

ZoneSet ParseShapeZones(const fs::path& file, std::string_view zones_json, std::string_view field) {
  const ZoneFile parsed = ParseZoneArray(file, zones_json, field, false);
  std::vector<Zone> zones;
  for (const ZoneEntry& entry : parsed.entries) zones.push_back({entry.id, entry.name, entry.shape});
  try {
    return ZoneSet(std::move(zones));
  } catch (const Error& error) {
    throw FieldError(file, field, error.what());
  }
}

ZoneFile ReadZoneFile(const fs::path& file) {
  const json root = sequence_detail::ReadJsonFile(file);
  if (!root.is_object()) throw FileError(file, std::string("expected a JSON object (") + kZoneFileFormat + ")");
  const JsonFields top(file, root, "");
  const std::string format = top.String("format");
  if (format != kZoneFileFormat) {
    throw FieldError(file, "format", "'" + format + "' is not a zone file; expected '" + kZoneFileFormat + "'");
  }
  const int version = top.Int("version", 1, kMaxInt);
  if (version > kZoneFileVersion) {
    throw FieldError(file, "version", std::to_string(version) + " is newer than this reader; expected at most " +
                                          std::to_string(kZoneFileVersion));
  }
  const std::string unit = top.String("length_unit");
  if (unit != "mm") throw FieldError(file, "length_unit", "'" + unit + "'; expected mm");
  const json& zones = top.Get("zones", "an array of zones");
  if (!zones.is_array()) throw FieldError(file, "zones", "expected an array of zones");
  ZoneFile out;
  std::map<int, std::size_t> first_with_id;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const std::string field = "zones[" + std::to_string(i) + "]";
    out.entries.push_back(ReadEntry(file, zones[i], field, true));
    const auto [it, inserted] = first_with_id.emplace(out.entries.back().id, i);
    if (!inserted) {
      throw FieldError(file, field + ": id", std::to_string(it->first) + " is used by zones[" +
                                                 std::to_string(it->second) + "] too; expected unique zone ids");
    }
  }
  return out;
}

void WriteZoneFile(const fs::path& file, const ZoneSet& zones) {
  std::string text = "{\n";
  text += "  \"format\": \"" + std::string(kZoneFileFormat) + "\",\n";
  text += "  \"version\": " + std::to_string(kZoneFileVersion) + ",\n";
  text += "  \"length_unit\": \"mm\",\n";
  text += "  \"zones\": [";
  for (std::size_t i = 0; i < zones.size(); ++i) {
    text += i == 0 ? "\n    " : ",\n    ";
    text += ZoneJsonText(zones.zones()[i]);
  }
  text += zones.empty() ? "]\n" : "\n  ]\n";
  text += "}\n";
  WriteFileAtomically(file, text, FileSync::kToDisk);
}

ZoneSet ResolveZones(const ZoneFile& zone_file, const Mesh& model, const fs::path& file) {
  std::vector<Zone> zones;
  for (std::size_t i = 0; i < zone_file.entries.size(); ++i) {
    const ZoneEntry& entry = zone_file.entries[i];
    const std::string field = "zones[" + std::to_string(i) + "]";
    switch (entry.source) {
      case ZoneSource::kShape: zones.push_back({entry.id, entry.name, entry.shape}); break;
      case ZoneSource::kLabel:
        if (!model.HasLabels()) {
          throw FieldError(file, field + ": label",
                           "the model has no per-vertex labels; expected a PLY model with a vertex property 'zone' or 'label'");
        }
        zones.push_back({entry.id, entry.name, VertexSet(entry.label, model, entry.max_distance_m)});
        break;
      case ZoneSource::kColor:
        if (!model.HasColors()) {
          throw FieldError(file, field + ": color", "the model has no vertex colours; expected a model with per-vertex colours");
        }
        zones.push_back({entry.id, entry.name, VertexSet(entry.color, model, entry.max_distance_m)});
        break;
    }
  }
  try {
    return ZoneSet(std::move(zones));
  } catch (const Error& error) {
    throw FileError(file, error.what());
  }
}

ZoneSet LoadZones(const fs::path& file, const Mesh& model) { return ResolveZones(ReadZoneFile(file), model, file); }

}  // namespace touchtrack
