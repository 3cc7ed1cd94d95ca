// `touchtrack zones --model M --zones Z [--preview out.png] [--view az,el]`: the zones of a
// zone file (io/zone_file.h) on a model: per zone its id, name, shape, and how many of the
// model's vertices and of a seeded set of surface samples fall in it (the first zone
// containing a point wins, as for touches), with a warning for a zone that holds none; and
// a picture of the model coloured by zone.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/split_mix.h"
#include "touchtrack/io/image_file.h"
#include "touchtrack/io/zone_file.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack::app {
namespace {

constexpr float kRadPerDeg = std::numbers::pi_v<float> / 180.0F;

struct Options {
  std::string model;
  std::string zones;
  std::string preview;
  std::string view;
  int n_samples = 20000;
  std::uint64_t seed = 1;
};

struct NamedColor {
  const char* name;
  Rgb8 rgb;
};

// Zone colours in zone order (repeating after twelve); outside every zone is grey.
constexpr NamedColor kPalette[] = {
    {"red", {228, 26, 28}},      {"blue", {55, 126, 184}},   {"green", {77, 175, 74}},   {"purple", {152, 78, 163}},
    {"orange", {255, 127, 0}},   {"yellow", {255, 221, 51}}, {"brown", {166, 86, 40}},   {"pink", {247, 129, 191}},
    {"teal", {27, 158, 119}},    {"olive", {128, 128, 0}},   {"navy", {20, 40, 120}},    {"cyan", {80, 220, 230}}};
constexpr Rgb8 kOutsideColor{170, 170, 170};
constexpr std::size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points_model_m;
  std::vector<Eigen::Vector3f> normals_model;  // unit, outward (zero where unknown)
  double area_m2 = 0.0;
};

// Points on the surface, uniform by area, with their face's normal (the vertices of a point-only scan).
SurfaceSamples SampleSurface(const Mesh& mesh, int n_samples, std::uint64_t seed) {
  SurfaceSamples out;
  if (!mesh.HasFaces()) {
    out.points_model_m = mesh.vertices;
    out.normals_model = mesh.HasNormals() ? mesh.normals : std::vector<Eigen::Vector3f>(mesh.vertices.size(), Eigen::Vector3f::Zero());
    return out;
  }
  double& area_m2 = out.area_m2;
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  for (const Eigen::Vector3i& face : mesh.faces) {
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(face[2])];
    area_m2 += 0.5 * static_cast<double>((b - a).cross(c - a).norm());
    cumulative.push_back(area_m2);
  }
  if (!(area_m2 > 0.0)) return out;
  SplitMix64 random(seed);
  out.points_model_m.reserve(static_cast<std::size_t>(n_samples));
  for (int i = 0; i < n_samples; ++i) {
    const double at = static_cast<double>(random.Unit()) * area_m2;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), at);
    const Eigen::Vector3i& face = mesh.faces[std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()),
                                                                    mesh.faces.size() - 1)];
    float u = random.Unit();
    float v = random.Unit();
    if (u + v > 1.0F) {
      u = 1.0F - u;
      v = 1.0F - v;
    }
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(face[2])];
    out.points_model_m.push_back(a + u * (b - a) + v * (c - a));
    const Eigen::Vector3f normal = (b - a).cross(c - a);
    out.normals_model.push_back(normal.norm() > 0.0F ? Eigen::Vector3f(normal.normalized()) : Eigen::Vector3f::Zero());
  }
  return out;
}

// How many points fall in each zone (index in the set), the first containing zone winning.
std::vector<std::size_t> CountPerZone(const ZoneSet& zones, const std::vector<Eigen::Vector3f>& points) {
  std::vector<std::size_t> counts(zones.size(), 0);
  for (const Eigen::Vector3f& p : points) {
    const Zone* zone = zones.ZoneAt(p);
    if (zone != nullptr) ++counts[static_cast<std::size_t>(zone - zones.zones().data())];
  }
  return counts;
}

struct View {
  float azimuth_deg = -90.0F;
  float elevation_deg = 20.0F;
};

// "--view az,el" in degrees; without it, facing the zones: along the mean outward normal of
// the samples in zones (model +z up).
View ParseView(const std::string& text, const Eigen::Vector3f& mean_zone_normal) {
  View view;
  if (text.empty()) {
    if (std::hypot(mean_zone_normal.x(), mean_zone_normal.y()) > 1e-6F) {
      view.azimuth_deg = std::atan2(mean_zone_normal.y(), mean_zone_normal.x()) / kRadPerDeg;
    }
    return view;
  }
  const std::size_t comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    std::size_t end_az = 0, end_el = 0;
    view.azimuth_deg = std::stof(text.substr(0, comma), &end_az);
    view.elevation_deg = std::stof(text.substr(comma + 1), &end_el);
    if (end_az != comma || end_el != text.size() - comma - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw Error("--view: '" + text + "' is not az,el; expected two numbers in degrees, e.g. -90,20");
  }
  if (!std::isfinite(view.azimuth_deg) || !(std::abs(view.elevation_deg) < 90.0F)) {
    throw Error("--view: '" + text + "': expected a finite azimuth and an elevation between -90 and 90 degrees");
  }
  return view;
}

// A camera looking at the model's centre from (azimuth about +z from +x, elevation above the
// xy-plane), far enough that the model's bounding sphere fits the picture.
Pose CameraTModel(const Mesh& mesh, const View& view, const CameraIntrinsics& intrinsics) {
  const AxisAlignedBox box = BoundingBox(mesh.vertices);
  const Eigen::Vector3f centre = box.Center();
  const float radius = std::max(0.5F * box.Size().norm(), 1e-3F);
  const float half_fov = std::atan(0.5F * static_cast<float>(intrinsics.height_px) / intrinsics.fy_px);
  const float distance = 1.15F * radius / std::sin(half_fov);
  const float az = view.azimuth_deg * kRadPerDeg, el = view.elevation_deg * kRadPerDeg;
  const Eigen::Vector3f towards_eye(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3f eye = centre + distance * towards_eye;
  const Eigen::Vector3f forward = -towards_eye;
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f down = forward.cross(right);
  Pose model_T_camera = Pose::Identity();
  model_T_camera.linear().col(0) = right;
  model_T_camera.linear().col(1) = down;
  model_T_camera.linear().col(2) = forward;
  model_T_camera.translation() = eye;
  return model_T_camera.inverse(Eigen::Isometry);
}

// The model shaded, each visible surface point in its zone's colour.
ColorImage ZonePicture(const Mesh& mesh, const ZoneSet& zones, const View& view) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const Pose camera_T_model = CameraTModel(mesh, view, intrinsics);
  const Pose model_T_camera = camera_T_model.inverse(Eigen::Isometry);
  ColorImage picture(intrinsics.width_px, intrinsics.height_px, Rgb8{255, 255, 255});
  const auto zone_color = [&zones](const Eigen::Vector3f& p_model) {
    const Zone* zone = zones.ZoneAt(p_model);
    return zone != nullptr ? kPalette[static_cast<std::size_t>(zone - zones.zones().data()) % kPaletteSize].rgb
                           : kOutsideColor;
  };
  if (!mesh.HasFaces()) {  // a scan: each point a 3 × 3 dot, nearest in front
    std::vector<float> depth(static_cast<std::size_t>(picture.width) * static_cast<std::size_t>(picture.height), 0.0F);
    for (const Eigen::Vector3f& p_model : mesh.vertices) {
      const Eigen::Vector3f p = camera_T_model * p_model;
      if (!(p.z() > 0.0F)) continue;
      const auto u = static_cast<int>(std::lround(intrinsics.fx_px * p.x() / p.z() + intrinsics.cx_px));
      const auto v = static_cast<int>(std::lround(intrinsics.fy_px * p.y() / p.z() + intrinsics.cy_px));
      for (int y = v - 1; y <= v + 1; ++y) {
        for (int x = u - 1; x <= u + 1; ++x) {
          if (x < 0 || y < 0 || x >= picture.width || y >= picture.height) continue;
          float& nearest = depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(picture.width) + static_cast<std::size_t>(x)];
          if (nearest > 0.0F && nearest <= p.z()) continue;
          nearest = p.z();
          picture.at(x, y) = zone_color(p_model);
        }
      }
    }
    return picture;
  }
  Mesh plain = mesh;
  plain.colors.clear();  // shade a white albedo; the zone colour is applied per pixel
  RenderParams params;
  params.light_x_m = 0.0F;
  params.light_y_m = -0.3F;
  params.ambient = 0.5F;
  RenderedView rendered;
  Render(intrinsics, {SceneObject{&plain, camera_T_model, Rgb8{255, 255, 255}, 1}}, {}, params, rendered);
  for (int y = 0; y < rendered.height_px; ++y) {
    for (int x = 0; x < rendered.width_px; ++x) {
      const std::size_t i = rendered.Index(x, y);
      const float depth = rendered.depth_m[i];
      if (!(depth > 0.0F)) continue;
      const Eigen::Vector3f p_camera(depth * (static_cast<float>(x) - intrinsics.cx_px) / intrinsics.fx_px,
                                     depth * (static_cast<float>(y) - intrinsics.cy_px) / intrinsics.fy_px, depth);
      const Rgb8 base = zone_color(model_T_camera * p_camera);
      const float shade = static_cast<float>(rendered.color.pixels[i].r) / 255.0F;
      const auto channel = [shade](std::uint8_t c) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(static_cast<float>(c) * shade, 0.0F, 255.0F)));
      };
      picture.at(x, y) = Rgb8{channel(base.r), channel(base.g), channel(base.b)};
    }
  }
  return picture;
}

void Run(const Options& o) {
  const ModelArgument model = LoadModelArgument(o.model);
  const ZoneFile zone_file = ReadZoneFile(o.zones);
  const ZoneSet zones = ResolveZones(zone_file, model.mesh, o.zones);
  const SurfaceSamples surface = SampleSurface(model.mesh, o.n_samples, o.seed);
  const std::vector<Eigen::Vector3f>& samples = surface.points_model_m;
  const double area_m2 = surface.area_m2;
  const std::vector<std::size_t> vertex_counts = CountPerZone(zones, model.mesh.vertices);
  const std::vector<std::size_t> sample_counts = CountPerZone(zones, samples);

  std::printf("%s: %zu zones on %s (%zu vertices, %zu surface samples, seed %llu)\n", o.zones.c_str(), zones.size(),
              model.name.c_str(), model.mesh.n_vertices(), samples.size(), static_cast<unsigned long long>(o.seed));
  std::printf("%4s  %-16s %-16s %-8s %9s %9s %10s\n", "id", "name", "shape", "colour", "vertices", "samples", "area cm²");
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const Zone& zone = zones.zones()[i];
    const double share = samples.empty() ? 0.0 : static_cast<double>(sample_counts[i]) / static_cast<double>(samples.size());
    std::printf("%4d  %-16s %-16s %-8s %9zu %9zu %10.1f\n", zone.id, zone.name.c_str(), zone_file.entries[i].ShapeName().c_str(),
                kPalette[i % kPaletteSize].name, vertex_counts[i], sample_counts[i], share * area_m2 * 1e4);
    if (vertex_counts[i] == 0 && sample_counts[i] == 0) {
      warnings.push_back("zone " + std::to_string(zone.id) + " '" + zone.name + "' holds no vertex and no surface sample of " +
                         model.name);
    }
  }
  for (const std::string& warning : warnings) std::fprintf(stderr, "touchtrack: warning: %s\n", warning.c_str());

  if (!o.preview.empty()) {
    Eigen::Vector3f mean_zone_normal = Eigen::Vector3f::Zero();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (zones.ZoneAt(samples[i]) != nullptr) mean_zone_normal += surface.normals_model[i];
    }
    const View view = ParseView(o.view, mean_zone_normal);
    SaveColorPng(o.preview, ZonePicture(model.mesh, zones, view));
    std::printf("wrote %s (view azimuth %.1f°, elevation %.1f°; grey: no zone)\n", o.preview.c_str(), view.azimuth_deg,
                view.elevation_deg);
  }
}

}  // namespace

void AddZonesCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* zones = app.add_subcommand("zones", "Touch zones on a model: what each zone holds, and a picture of them");
  zones->add_option("--model", o->model, "mug, duck or a model file (PLY, STL, OBJ; PLY for label zones)")->required();
  zones->add_option("--zones", o->zones, "a zone file (JSON, docs/formats.md), e.g. data/zones/mug_4.json")->required();
  zones->add_option("--preview", o->preview, "PNG of the model coloured by zone (grey outside every zone)");
  zones->add_option("--view", o->view,
                    "az,el in degrees: the picture's camera direction about the model's +z from +x and above its "
                    "xy-plane (default: facing the zones, 20° above)");
  zones->add_option("--samples", o->n_samples, "surface samples counted per zone")->default_str("20000")->check(CLI::Range(1, 10000000));
  zones->add_option("--seed", o->seed, "seed of the surface samples")->default_str("1");
  zones->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
