// Zone files: a written file reads back as what was written, malformed files give one-line
// errors naming the file and the field (verbatim), label and colour zones resolve against a
// PLY model's vertices, and the shipped data/zones/mug_*.json equal MugStudyZones for the
// built-in mug (set TOUCHTRACK_REGENERATE_ZONES=1 to rewrite them).
#include "touchtrack/io/zone_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/io/touch_truth.h"
#include "touchtrack/sim/hand_model.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/touch_study.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

Eigen::Vector3f Vec(float x, float y, float z) {
  Eigen::Vector3f v;
  v.x() = x;
  v.y() = y;
  v.z() = z;
  return v;
}

ZoneSet SampleZones() {
  CylinderSectorZone sector;
  sector.axis_direction = Vec(0.0F, 0.0F, 1.0F);
  sector.reference_direction = Vec(1.0F, 0.0F, 0.0F);
  sector.angle_min_rad = -2.1F;
  sector.angle_max_rad = -1.3F;
  sector.height_min_m = 0.0075F;
  sector.height_max_m = 0.0875F;
  sector.radius_min_m = 0.036F;
  sector.radius_max_m = 0.06F;
  return ZoneSet({{1, "front", sector},
                  {2, "lid", BoxZone{Vec(-0.04F, -0.04F, 0.09F), Vec(0.04F, 0.04F, 0.1F)}},
                  {7, "handle", SphereZone{Vec(0.05F, 0.0F, 0.05F), 0.03F}}});
}

// Each zone's JSON, which is its every field at full precision.
std::vector<std::string> ZoneTexts(const ZoneSet& zones) {
  std::vector<std::string> texts;
  for (const Zone& zone : zones.zones()) texts.push_back(ZoneJsonText(zone));
  return texts;
}

ZoneSet ShapeZones(const ZoneFile& file) {
  std::vector<Zone> zones;
  for (const ZoneEntry& entry : file.entries) zones.push_back({entry.id, entry.name, entry.shape});
  return ZoneSet(std::move(zones));
}

TEST(ZoneFile, ReadsBackWhatWasWritten) {
  const fs::path file = ScratchDir("zone_file_round_trip") / "zones.json";
  WriteZoneFile(file, SampleZones());
  const ZoneFile read = ReadZoneFile(file);
  EXPECT_FALSE(read.NeedsModel());
  ASSERT_EQ(read.entries.size(), 3U);
  EXPECT_EQ(read.entries[0].ShapeName(), "cylinder_sector");
  EXPECT_EQ(read.entries[2].name, "handle");
  EXPECT_EQ(ZoneTexts(ShapeZones(read)), ZoneTexts(SampleZones()));
  const std::string text = ReadText(file);
  EXPECT_EQ(text.rfind("{\n  \"format\": \"touchtrack-zones\",\n  \"version\": 1,\n  \"length_unit\": \"mm\",\n", 0), 0U);
  EXPECT_NE(text.find("\"radius_mm\":30.0"), std::string::npos) << text;
  // The layout of touch_gt.json's zones is the zone file's.
  std::string array = "[";  // appended, not a + chain: GCC 12 warns falsely (-Wrestrict) on those
  array += ZoneJsonText(SampleZones().zones()[1]);
  array += "]";
  const ZoneSet via_truth = ParseShapeZones(file, array, "zones");
  EXPECT_EQ(ZoneJsonText(via_truth.zones()[0]), ZoneJsonText(SampleZones().zones()[1]));
}

TEST(ZoneFile, NamesTheFileAndTheFieldOfEveryError) {
  const fs::path folder = ScratchDir("zone_file_errors");
  const fs::path file = folder / "zones.json";
  const std::string f = file.string();
  const auto zones_error = [&](const std::string& zones) {
    WriteText(file, "{\"format\": \"touchtrack-zones\", \"version\": 1, \"length_unit\": \"mm\", \"zones\": [" + zones + "]}");
    return ErrorMessage([&] { (void)ReadZoneFile(file); });
  };
  const auto header_error = [&](const std::string& text) {
    WriteText(file, text);
    return ErrorMessage([&] { (void)ReadZoneFile(file); });
  };
  const std::string sphere = R"({"id": 1, "name": "a", "shape": "sphere", "centre_mm": [0, 0, 0], "radius_mm": 5})";
  EXPECT_EQ(ErrorMessage([&] { (void)ReadZoneFile(folder / "missing.json"); }),
            (folder / "missing.json").string() + ": cannot open the file for reading");
  EXPECT_EQ(header_error("[1]"), f + ": expected a JSON object (touchtrack-zones)");
  EXPECT_EQ(header_error(R"({"format": "touchtrack-touch-gt"})"),
            f + ": format: 'touchtrack-touch-gt' is not a zone file; expected 'touchtrack-zones'");
  EXPECT_EQ(header_error(R"({"format": "touchtrack-zones", "version": 2})"),
            f + ": version: 2 is newer than this reader; expected at most 1");
  EXPECT_EQ(header_error(R"({"format": "touchtrack-zones", "version": 1, "length_unit": "m", "zones": []})"),
            f + ": length_unit: 'm'; expected mm");
  EXPECT_EQ(header_error(R"({"format": "touchtrack-zones", "version": 1, "length_unit": "mm"})"),
            f + ": zones: missing; expected an array of zones");
  EXPECT_EQ(zones_error(sphere + R"(, {"id": 2, "name": "b", "shape": "cone"})"),
            f + ": zones[1]: shape: 'cone' is not a zone shape; expected box, sphere, cylinder_sector, label or color");
  EXPECT_EQ(zones_error(R"({"id": 1, "name": "a", "shape": "sphere", "centre_mm": [0, 0, 0], "radius_mm": "5"})"),
            f + ": zones[0]: radius_mm: expected a finite number (mm)");
  EXPECT_EQ(zones_error(R"({"id": 1, "name": "a", "shape": "sphere", "centre_mm": [0, 0, 0], "radius_mm": -5})"),
            f + ": zones[0]: radius_m -0.005 is not a length; expected a finite number ≥ 0");
  EXPECT_EQ(zones_error(R"({"id": 1, "name": "a", "shape": "box", "min_mm": [0, 0], "max_mm": [1, 1, 1]})"),
            f + ": zones[0]: min_mm: expected an array of 3 finite numbers (mm)");
  EXPECT_EQ(zones_error(R"({"id": -1, "name": "a", "shape": "label", "label": 3})"),
            f + ": zones[0]: id: -1 is out of range; expected an integer in [0, 2147483647]");
  EXPECT_EQ(zones_error(sphere + ", " + sphere), f + ": zones[1]: id: 1 is used by zones[0] too; expected unique zone ids");
  EXPECT_EQ(zones_error(R"({"id": 1, "name": "a", "shape": "color", "color": [255, 0, 256], "tolerance": 10})"),
            f + ": zones[0]: color: expected an array of 3 integers in [0, 255] (r, g, b)");
  EXPECT_EQ(zones_error(R"({"id": 1, "name": "a", "shape": "color", "color": [255, 0, 0]})"),
            f + ": zones[0]: tolerance: missing; expected an integer in [0, 255]");
  EXPECT_EQ(zones_error(R"({"id": 1, "name": "a", "shape": "label", "label": 3, "max_distance_mm": -1})"),
            f + ": zones[0]: max_distance_mm: is negative; expected a number ≥ 0 (mm)");
  EXPECT_EQ(zones_error("3"), f + ": zones[0]: expected an object with id, name and shape");
  // touch_gt.json takes shapes only: a label zone needs the model.
  EXPECT_EQ(ErrorMessage([&] {
              (void)ParseShapeZones(file, R"([{"id": 1, "name": "a", "shape": "label", "label": 3}])", "zones");
            }),
            f + ": zones[0]: shape: 'label' is not a zone shape; expected box, sphere or cylinder_sector");
  // A resolved vertex set has no file form.
  const ZoneSet vertex_set({{4, "dot", VertexSetZone{{Vec(0.0F, 0.0F, 0.0F)}, 0.001F}}});
  EXPECT_EQ(ErrorMessage([&] { WriteZoneFile(file, vertex_set); }),
            "zone 4 'dot': a vertex_set zone has no file form; expected a shape zone (write its label or color entry "
            "instead)");
  EXPECT_EQ(ErrorMessage([&] { (void)ZoneSet({{4, "dot", VertexSetZone{{}, -1.0F}}}); }),
            "zone 4 'dot': vertex_set: max_distance_m -1 is not a length; expected a finite number ≥ 0");
}

// A 20 mm cube in mm: the bottom four vertices labelled 1 and red, the top four labelled 2 and blue.
void WriteLabelledCube(const fs::path& file, bool with_labels) {
  std::string text = "ply\nformat ascii 1.0\ncomment units: mm\nelement vertex 8\nproperty float x\nproperty float y\n"
                     "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (with_labels) text += "property int zone\n";
  text += "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) {
    const int x = (i & 1) != 0 ? 20 : 0;
    const int y = (i & 2) != 0 ? 20 : 0;
    const bool top = (i & 4) != 0;
    text += std::to_string(x) + " " + std::to_string(y) + " " + (top ? "20" : "0") + (top ? " 10 20 250" : " 250 10 20");
    if (with_labels) text += top ? " 2" : " 1";
    text += "\n";
  }
  // Outward winding: bottom, top, then the four sides.
  text += "3 0 2 1\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n";
  WriteText(file, text);
}

TEST(ZoneFile, LabelAndColourZonesResolveToTheModelsVertices) {
  const fs::path folder = ScratchDir("zone_file_labels");
  WriteLabelledCube(folder / "cube.ply", true);
  const Mesh cube = LoadModel(folder / "cube.ply").mesh;
  ASSERT_EQ(cube.labels.size(), cube.vertices.size());
  const fs::path file = folder / "zones.json";
  WriteText(file, R"({"format": "touchtrack-zones", "version": 1, "length_unit": "mm", "zones": [
    {"id": 1, "name": "bottom", "shape": "label", "label": 1, "max_distance_mm": 2},
    {"id": 2, "name": "top", "shape": "color", "color": [0, 30, 255], "tolerance": 10},
    {"id": 3, "name": "none", "shape": "label", "label": 9}]})");
  const ZoneFile zone_file = ReadZoneFile(file);
  EXPECT_TRUE(zone_file.NeedsModel());
  const ZoneSet zones = ResolveZones(zone_file, cube, file);
  ASSERT_EQ(zones.size(), 3U);
  const auto& bottom = std::get<VertexSetZone>(zones.zones()[0].shape);
  const auto& top = std::get<VertexSetZone>(zones.zones()[1].shape);
  EXPECT_EQ(bottom.points_model_m.size(), 4U);
  EXPECT_FLOAT_EQ(bottom.max_distance_m, 0.002F);
  EXPECT_EQ(top.points_model_m.size(), 4U);
  EXPECT_FLOAT_EQ(top.max_distance_m, kDefaultVertexZoneDistance_m);
  EXPECT_TRUE(std::get<VertexSetZone>(zones.zones()[2].shape).points_model_m.empty());
  // Against brute force over the labelled vertices: a point is in a zone when it is within the distance of one.
  for (const Eigen::Vector3f& corner : bottom.points_model_m) {
    EXPECT_EQ(zones.ZoneIdAt(corner + Vec(0.001F, 0.0F, 0.001F)), 1);
    EXPECT_EQ(zones.ZoneIdAt(corner + Vec(0.0F, 0.0F, 0.0025F)), kNoZone);
  }
  for (const Eigen::Vector3f& corner : top.points_model_m) EXPECT_EQ(zones.ZoneIdAt(corner + Vec(0.0F, 0.004F, 0.0F)), 2);

  WriteLabelledCube(folder / "plain.ply", false);
  const Mesh plain = LoadModel(folder / "plain.ply").mesh;
  EXPECT_FALSE(plain.HasLabels());
  EXPECT_EQ(ErrorMessage([&] { (void)ResolveZones(zone_file, plain, file); }),
            file.string() +
                ": zones[0]: label: the model has no per-vertex labels; expected a PLY model with a vertex property "
                "'zone' or 'label'");
}

fs::path ShippedZoneFile(int n_zones) {
  return testing::RepoDataDir() / "zones" / ("mug_" + std::to_string(n_zones) + ".json");
}

TEST(ZoneFile, ShippedMugLayoutsAreTheTouchStudysZones) {
  // The study's facing angle at its defaults (a small study: the angle does not depend on its size).
  TouchStudyParams params;
  params.n_participants = 1;
  params.touches_per_zone = 1;
  const TouchStudyScenario study(params, MugParams{}, HandParams{});
  const bool regenerate = std::getenv("TOUCHTRACK_REGENERATE_ZONES") != nullptr;
  for (const int n_zones : {1, 2, 4, 6}) {
    const ZoneSet expected = MugStudyZones(n_zones, MugParams{}, study.facing_angle_rad());
    const fs::path file = ShippedZoneFile(n_zones);
    if (regenerate) {
      fs::create_directories(file.parent_path());
      WriteZoneFile(file, expected);
    }
    ASSERT_TRUE(fs::exists(file)) << file.string()
                                  << " is missing: run this test with TOUCHTRACK_REGENERATE_ZONES=1 to write it";
    const ZoneFile shipped = ReadZoneFile(file);
    EXPECT_EQ(ZoneTexts(ShapeZones(shipped)), ZoneTexts(expected))
        << file.string() << " differs from MugStudyZones(" << n_zones
        << "): rerun with TOUCHTRACK_REGENERATE_ZONES=1 if the study's layout changed on purpose";
    // And every study scene's layout is it.
    for (std::size_t scene = 0; scene < study.scenes().size(); ++scene) {
      if (study.n_zones_of(scene) == n_zones) {
        EXPECT_EQ(ZoneTexts(study.zones_of(scene)), ZoneTexts(expected));
      }
    }
  }
}

}  // namespace
}  // namespace touchtrack
