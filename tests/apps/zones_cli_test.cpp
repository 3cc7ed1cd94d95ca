// `touchtrack zones`: the shipped mug layouts on the built-in mug (every zone holds part of
// it, a picture is written), label zones of a PLY model, the warning for a zone that holds
// nothing, and bad input as one line with exit code 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run_touchtrack.h"
#include "test_paths.h"

namespace touchtrack {
namespace {

namespace fs = std::filesystem;
using testing::Quoted;
using testing::RunTouchtrack;

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

fs::path ShippedZones(int n_zones) { return testing::RepoDataDir() / "zones" / ("mug_" + std::to_string(n_zones) + ".json"); }

TEST(ZonesCli, ShippedMugLayoutsCoverTheMugAndArePictured) {
  const fs::path dir = testing::ScratchDir("cli-zones-shipped");
  for (const int n_zones : {1, 2, 4, 6}) {
    const fs::path picture = dir / ("mug_" + std::to_string(n_zones) + ".png");
    const auto run = RunTouchtrack("zones --model mug --zones " + Quoted(ShippedZones(n_zones)) + " --preview " + Quoted(picture),
                                   dir / std::to_string(n_zones));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(run.err, "");  // no zone is empty
    EXPECT_NE(run.out.find(std::to_string(n_zones) + " zones on mug"), std::string::npos) << run.out;
    for (int id = 1; id <= n_zones; ++id) {
      EXPECT_NE(run.out.find("zone " + std::to_string(id)), std::string::npos) << run.out;
    }
    EXPECT_NE(run.out.find("cylinder_sector"), std::string::npos);
    ASSERT_TRUE(fs::exists(picture));
    EXPECT_GT(fs::file_size(picture), 1000U);
  }
}

TEST(ZonesCli, LabelZonesAndAnEmptyZone) {
  const fs::path dir = testing::ScratchDir("cli-zones-labels");
  // A 20 mm tetrahedron in mm: vertices 0, 1 labelled 5, vertices 2, 3 labelled 6.
  WriteText(dir / "tetra.ply",
            "ply\nformat ascii 1.0\ncomment units: mm\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nproperty int label\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0 5\n20 0 0 5\n0 20 0 6\n0 0 20 6\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  WriteText(dir / "zones.json",
            R"({"format": "touchtrack-zones", "version": 1, "length_unit": "mm", "zones": [
  {"id": 1, "name": "five", "shape": "label", "label": 5},
  {"id": 2, "name": "six", "shape": "label", "label": 6, "max_distance_mm": 1},
  {"id": 9, "name": "far", "shape": "sphere", "centre_mm": [500, 0, 0], "radius_mm": 10}]})");
  const auto run = RunTouchtrack("zones --model " + Quoted(dir / "tetra.ply") + " --zones " + Quoted(dir / "zones.json") +
                                     " --preview " + Quoted(dir / "tetra.png") + " --view 30,40",
                                 dir / "run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("3 zones on tetra (4 vertices"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("five"), std::string::npos);
  EXPECT_NE(run.out.find("label"), std::string::npos);
  EXPECT_NE(run.out.find("view azimuth 30.0°, elevation 40.0°"), std::string::npos) << run.out;
  EXPECT_EQ(run.err, "touchtrack: warning: zone 9 'far' holds no vertex and no surface sample of tetra\n");
  EXPECT_TRUE(fs::exists(dir / "tetra.png"));
}

TEST(ZonesCli, BadInputIsOneLineAndExitCode2) {
  const fs::path dir = testing::ScratchDir("cli-zones-errors");
  WriteText(dir / "bad.json", R"({"format": "touchtrack-zones", "version": 1, "length_unit": "mm", "zones": [
  {"id": 1, "name": "a", "shape": "sphere", "centre_mm": [0, 0, 0]}]})");
  auto run = RunTouchtrack("zones --model mug --zones " + Quoted(dir / "bad.json"), dir / "bad");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + (dir / "bad.json").string() + ": zones[0]: radius_mm: missing; expected a finite number (mm)\n");
  WriteText(dir / "label.json", R"({"format": "touchtrack-zones", "version": 1, "length_unit": "mm", "zones": [
  {"id": 1, "name": "a", "shape": "label", "label": 2}]})");
  run = RunTouchtrack("zones --model mug --zones " + Quoted(dir / "label.json"), dir / "label");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: " + (dir / "label.json").string() +
                         ": zones[0]: label: the model has no per-vertex labels; expected a PLY model with a vertex property "
                         "'zone' or 'label'\n");
  run = RunTouchtrack("zones --model mug --zones " + Quoted(ShippedZones(2)) + " --preview " + Quoted(dir / "x.png") +
                          " --view 30",
                      dir / "view");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "touchtrack: --view: '30' is not az,el; expected two numbers in degrees, e.g. -90,20\n");
}

}  // namespace
}  // namespace touchtrack
