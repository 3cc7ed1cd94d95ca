// `touchtrack info FILE`: what a model file or a sequence folder holds, and what is wrong
// with it. Lengths are printed in millimetres.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "touchtrack/color_option.h"
#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack::app {
namespace {

std::string Mm(float metres, int decimals = 1) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, static_cast<double>(metres) * 1000.0);
  return text;
}

std::string MmVector(const Eigen::Vector3f& v_m) {
  return "(" + Mm(v_m.x()) + ", " + Mm(v_m.y()) + ", " + Mm(v_m.z()) + ")";
}

void PrintRow(std::ostream& out, const std::string& key, const std::string& value) {
  out << "  " << key << std::string(key.size() < 12 ? 12 - key.size() : 1, ' ') << value << "\n";
}

std::vector<std::string> MeshProblems(const MeshDiagnostics& d, bool has_faces) {
  std::vector<std::string> problems;
  const auto add = [&problems](std::size_t n, const std::string& what) {
    if (n > 0) problems.push_back(std::to_string(n) + " " + what);
  };
  add(d.n_degenerate_faces, "degenerate faces (zero area or a repeated vertex)");
  add(d.n_duplicate_faces, "duplicate faces");
  add(d.n_duplicate_vertices, "duplicate vertices (same position)");
  add(d.n_unreferenced_vertices, "vertices on no face");
  add(d.n_non_manifold_edges, "non-manifold edges (on more than two faces)");
  if (has_faces && d.n_holes > 0) {
    problems.push_back(std::to_string(d.n_holes) + " holes (" + std::to_string(d.n_boundary_edges) +
                       " boundary edges): the surface is not closed");
  }
  return problems;
}

void PrintModel(const std::filesystem::path& path, const ModelLoadOptions& options) {
  const LoadedModel model = LoadModel(path, options);
  const Mesh& mesh = model.mesh;
  const AxisAlignedBox box = BoundingBox(mesh.vertices);
  std::ostream& out = std::cout;
  out << "model " << model.path.string() << "\n";
  PrintRow(out, "format", model.format);
  PrintRow(out, "vertices", std::to_string(mesh.n_vertices()) +
                                (mesh.n_vertices() != model.n_file_vertices
                                     ? " (" + std::to_string(model.n_file_vertices) + " in the file)" : ""));
  PrintRow(out, "faces", mesh.HasFaces() ? std::to_string(mesh.n_faces())
                                         : "none: a point-only scan");
  PrintRow(out, "units", std::string(LengthUnitName(model.file_unit)) + " (" + model.unit_reason + ")");
  const Eigen::Vector3f size = box.Size();
  PrintRow(out, "size", Mm(size.x()) + " x " + Mm(size.y()) + " x " + Mm(size.z()) + " mm, diameter " +
                            Mm(Diameter(mesh.vertices)) + " mm");
  PrintRow(out, "bounds", "min " + MmVector(box.min) + " max " + MmVector(box.max) + " mm");
  PrintRow(out, "normals", model.normal_source == NormalSource::kFile
                               ? std::string("from the file")
                               : "computed: " + std::string(NormalSourceName(model.normal_source)));
  PrintRow(out, "colour", model.color_source == ColorSource::kNone
                              ? "none in the file (grey " + FormatColor(model.solid_color) + " assumed)"
                              : FormatColor(model.solid_color) + " (" +
                                    std::string(ColorSourceName(model.color_source)) + ")");
  const std::vector<std::string> problems = MeshProblems(DiagnoseMesh(mesh), mesh.HasFaces());
  if (problems.empty() && model.warnings.empty()) {
    PrintRow(out, "problems", "none found");
  }
  for (const std::string& problem : problems) PrintRow(out, "problem", problem);
  for (const std::string& warning : model.warnings) PrintRow(out, "warning", warning);
}

std::string FrameIdRange(const std::vector<std::int64_t>& ids) {
  if (ids.empty()) return "none";
  if (ids.size() == 1) return "id " + std::to_string(ids.front());
  const bool contiguous = ids.back() - ids.front() + 1 == static_cast<std::int64_t>(ids.size());
  return "ids " + std::to_string(ids.front()) + (contiguous ? "–" : " … ") + std::to_string(ids.back()) +
         (contiguous ? "" : " (not contiguous)");
}

void PrintSequence(const std::filesystem::path& folder) {
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  const SequenceInfo& info = reader->info();
  std::ostream& out = std::cout;
  out << "sequence " << info.path.string() << "\n";
  PrintRow(out, "format", std::string(SequenceFormatName(info.format)));
  PrintRow(out, "frames", std::to_string(info.n_frames) + " (" + FrameIdRange(info.frame_ids) + ")");
  std::ostringstream depth;
  depth << info.depth_width_px << "x" << info.depth_height_px << ", "
        << static_cast<double>(info.depth_unit_m) * 1000.0 << " mm per unit";
  PrintRow(out, "depth", depth.str());
  std::string colour = info.has_color ? "registered to depth, on " + std::to_string(info.n_frames_with_color) +
                                            " of " + std::to_string(info.n_frames) + " frames"
                                      : "none registered";
  for (const std::string& type : info.unregistered_image_types) colour += "; " + type + "/ (not used)";
  PrintRow(out, "colour", colour);
  const CameraIntrinsics& k = info.intrinsics;
  std::ostringstream intrinsics;
  intrinsics << "fx " << k.fx_px << " fy " << k.fy_px << " cx " << k.cx_px << " cy " << k.cy_px << " px";
  intrinsics << " (" << info.intrinsics_source << ")";
  PrintRow(out, "intrinsics", intrinsics.str());
  std::ostringstream rate;
  rate << "none: frames assumed " << info.nominal_rate_hz << " Hz apart";
  PrintRow(out, "timestamps", info.has_timestamps ? "from the source" : rate.str());
  std::string truth = "none";
  if (info.has_object_ground_truth) {
    truth = "object poses, obj_id";
    for (int id : info.obj_ids) truth += " " + std::to_string(id);
  } else if (info.has_camera_ground_truth) {
    truth = "camera trajectory (world_T_camera)";
  }
  PrintRow(out, "truth", truth);
  if (info.n_frames == 0) return;
  // The first frame, decoded: how much of it holds depth, and over what range.
  const RgbdFrame first = reader->ReadFrame(0);
  std::size_t n_valid = 0;
  std::size_t n_saturated = 0;  // at the largest storable value: sensor outliers, not depth
  std::uint16_t lowest = 0xFFFF;
  std::uint16_t highest = 0;
  for (std::uint16_t value : first.depth.pixels) {
    if (value == 0) continue;
    if (value == 0xFFFF) {
      ++n_saturated;
      continue;
    }
    ++n_valid;
    lowest = std::min(lowest, value);
    highest = std::max(highest, value);
  }
  const double percent = first.depth.empty() ? 0.0 : 100.0 * static_cast<double>(n_valid) /
                                                          static_cast<double>(first.depth.size());
  char line[160];
  if (n_valid == 0) {
    PrintRow(out, "problem", "the first frame has no depth at all (every pixel 0)");
  } else {
    std::snprintf(line, sizeof line, "%zu of %zu pixels have depth (%.1f %%), %s – %s mm", n_valid,
                  first.depth.size(), percent,
                  Mm(static_cast<float>(lowest) * first.depth_unit_m).c_str(),
                  Mm(static_cast<float>(highest) * first.depth_unit_m).c_str());
    PrintRow(out, "first frame", line);
  }
  if (n_saturated > 0) {
    PrintRow(out, "problem", "the first frame has " + std::to_string(n_saturated) +
                                 " pixels at 65535, the largest storable value: outliers, not depth");
  }
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  struct Options {
    std::string path;
    std::string units = "auto";
    std::string color;
  };
  auto options = std::make_shared<Options>();
  CLI::App* info = app.add_subcommand("info", "What a model file or a sequence folder holds, and what is wrong with it");
  info->add_option("FILE", options->path, "a model (.ply, .stl, .obj) or a sequence folder (BOP scene, TUM)")
      ->required();
  info->add_option("--units", options->units, "the model's length unit: auto, mm or m")->default_str("auto");
  info->add_option("--color", options->color, "the object's solid colour, R,G,B (0–255) or #rrggbb");
  info->callback([options] {
    const std::filesystem::path path(options->path);
    if (!std::filesystem::exists(path)) throw FileError(path, "no such file or folder");
    if (std::filesystem::is_directory(path)) {
      PrintSequence(path);
      return;
    }
    ModelLoadOptions load;
    load.unit = ParseLengthUnit(options->units, "--units");
    if (!options->color.empty()) load.solid_color = ParseColor(options->color, "--color");
    PrintModel(path, load);
  });
}

}  // namespace touchtrack::app
