// Zone files: named regions of a model's surface, as JSON (docs/formats.md "Zone files"):
//   {"format": "touchtrack-zones", "version": 1, "length_unit": "mm", "zones": [...]}
// Each zone is a shape in model coordinates (box, sphere, cylinder_sector: the fields
// touch_gt.json uses) or a set of the model's vertices, by their `zone`/`label` property
// ("shape": "label") or by their colour ("shape": "color"). Vertex zones are resolved
// against the model's mesh into VertexSetZones (core/zones.h). touch_gt.json
// (io/touch_truth.h) holds its zones in the same form, through the same code.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/core/zones.h"

namespace touchtrack {

inline constexpr const char* kZoneFileFormat = "touchtrack-zones";
inline constexpr int kZoneFileVersion = 1;

// A vertex zone counts points this near a vertex of it when the file gives no max_distance_mm.
inline constexpr float kDefaultVertexZoneDistance_m = 0.005F;

// The model's vertices whose `zone`/`label` vertex property (Mesh::labels) equals `label`.
struct LabelZoneSource {
  std::int32_t label = 0;
};

// The model's vertices whose colour is within `tolerance` of `color` on each of r, g, b.
struct ColorZoneSource {
  Rgb8 color;
  int tolerance = 0;  // 0..255
};

enum class ZoneSource { kShape, kLabel, kColor };

// One zone as its file states it: a shape, or the model's vertices by label or colour.
struct ZoneEntry {
  int id = 0;
  std::string name;
  ZoneSource source = ZoneSource::kShape;
  ZoneShape shape;        // kShape (never a VertexSetZone)
  LabelZoneSource label;  // kLabel
  ColorZoneSource color;  // kColor
  float max_distance_m = kDefaultVertexZoneDistance_m;  // vertex zones: a point this near one of its vertices is in it

  [[nodiscard]] bool IsVertexZone() const { return source != ZoneSource::kShape; }
  // "box", "sphere", "cylinder_sector", "label" or "color".
  [[nodiscard]] std::string ShapeName() const;
};

struct ZoneFile {
  std::vector<ZoneEntry> entries;  // in file order: the first zone containing a point wins

  // Whether some zone is given by vertex labels or colours (resolving needs the model).
  [[nodiscard]] bool NeedsModel() const;
};

// Reads a zone file. Throws Error "<file>: <field>: <what was expected>" (e.g. "<file>:
// zones[2]: radius_mm: expected a finite number (mm)") for a missing or malformed field, an
// unknown format or shape, a newer version, or ids that are negative or used twice.
[[nodiscard]] ZoneFile ReadZoneFile(const std::filesystem::path& file);

// Writes shape zones as a zone file, atomically, one zone per line. Throws Error for a
// VertexSetZone (it has no file form: write its label or colour entry instead).
void WriteZoneFile(const std::filesystem::path& file, const ZoneSet& zones);

// The zones of `zone_file` on `model`: shape zones as they are, label and colour zones as
// the VertexSetZone of the matching vertices (none may match). `file` names the zone file
// in errors: a label zone on a model without labels, a colour zone on one without colours.
[[nodiscard]] ZoneSet ResolveZones(const ZoneFile& zone_file, const Mesh& model, const std::filesystem::path& file);

// ReadZoneFile, then ResolveZones.
[[nodiscard]] ZoneSet LoadZones(const std::filesystem::path& file, const Mesh& model);

// ---- The zone objects' JSON, shared with touch_gt.json (io/touch_truth.cpp).

// One shape zone as a one-line JSON object: {"id":..,"name":..,"shape":..,<shape fields in mm>}.
// Throws Error for a VertexSetZone.
[[nodiscard]] std::string ZoneJsonText(const Zone& zone);

// The shape zones of a JSON array's text (`zones_json`, as it stands at `field` of `file`):
// errors are "<file>: <field>[i]: <key>: <what>". Label and colour zones are refused when
// `allow_vertex_zones` is false ("shape: 'label' ... expected box, sphere or cylinder_sector").
[[nodiscard]] ZoneFile ParseZoneArray(const std::filesystem::path& file, std::string_view zones_json,
                                      std::string_view field, bool allow_vertex_zones);

// The shape zones of ParseZoneArray(.., false) as a ZoneSet; ZoneSet's own errors (an id
// used twice) become "<file>: <field>: <what>".
[[nodiscard]] ZoneSet ParseShapeZones(const std::filesystem::path& file, std::string_view zones_json,
                                      std::string_view field);

}  // namespace touchtrack
