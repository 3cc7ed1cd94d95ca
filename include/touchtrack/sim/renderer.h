// A CPU z-buffer rasteriser of triangle meshes into ideal depth, normals, object labels
// and shaded colour, at any pinhole intrinsics. Ideal: no sensor effects (see
// kinect_sensor.h for those). Camera frame: OpenCV (x right, y down, z forward), metres.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"

namespace touchtrack {

// One object placed in the scene. The mesh is referenced, not copied: it must outlive the
// render call. Colour per vertex when the mesh has colours, else `albedo`.
struct SceneObject {
  const Mesh* mesh = nullptr;
  Pose camera_T_model = Pose::Identity();
  Rgb8 albedo{128, 128, 128};
  std::int32_t label = 0;  // written to RenderedView::label where this object is nearest
};

// An infinite plane (the floor or a table top) n · p = d in the camera frame, rendered
// where it is in front of the camera; a checker pattern of two albedos gives texture.
struct GroundPlane {
  Eigen::Vector3f n_camera = Eigen::Vector3f(0.0F, -1.0F, 0.0F);  // unit, pointing up (towards the camera side)
  float d_m = -0.5F;                                               // signed offset: n · p = d on the plane
  Rgb8 albedo_a{150, 140, 120};
  Rgb8 albedo_b{120, 110, 95};
  float checker_size_m = 0.1F;
  std::int32_t label = -2;
};

struct RenderParams {
  static constexpr std::string_view kStage = "sim.render";

  float ambient = 0.35F;          // ambient share of the shading, [0, 1]: more is flatter
  float light_intensity = 0.75F;  // Lambert share; the colour is albedo × (ambient + intensity × max(0, n·l))
  float light_x_m = 0.3F;         // point light position in the camera frame
  float light_y_m = -0.6F;
  float light_z_m = 0.0F;
  float near_m = 0.05F;           // nearer geometry is clipped

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("ambient", ambient, ParamRange{0.0, 1.0}, "ambient share of the shading: more is flatter");
    v("light_intensity", light_intensity, ParamRange{0.0, 2.0}, "Lambert share of the shading");
    v("light_x_m", light_x_m, ParamRange{-10.0, 10.0}, "point light x in the camera frame");
    v("light_y_m", light_y_m, ParamRange{-10.0, 10.0}, "point light y in the camera frame (negative is up)");
    v("light_z_m", light_z_m, ParamRange{-10.0, 10.0}, "point light z in the camera frame");
    v("near_m", near_m, ParamRange{0.001, 10.0}, "nearer geometry is clipped");
  }
};

// Per-pixel buffers, row-major, width × height of the intrinsics.
struct RenderedView {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> depth_m;                   // z of the nearest surface, 0 where nothing is hit
  std::vector<Eigen::Vector3f> normals_camera;  // unit surface normal facing the camera, zero where nothing
  std::vector<std::int32_t> labels;             // SceneObject::label or GroundPlane::label; -1 where nothing
  ColorImage color;                             // shaded albedo, no noise; black where nothing

  // A view of the given size where nothing is hit (depth 0, zero normals, label -1, black).
  [[nodiscard]] static RenderedView Empty(int width, int height) {
    RenderedView view;
    view.width_px = width;
    view.height_px = height;
    const std::size_t n_pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    view.depth_m.assign(n_pixels, 0.0F);
    view.normals_camera.assign(n_pixels, Eigen::Vector3f::Zero());
    view.labels.assign(n_pixels, -1);
    view.color = ColorImage(width, height);
    return view;
  }

  [[nodiscard]] std::size_t Index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(x);
  }
};

// Renders every object and the planes at the pixel centres (a pixel (x, y) samples the
// ray through (x, y), the convention of CameraIntrinsics). Triangles are rasterised with
// perspective-correct depth and a top-left fill rule, so two triangles sharing an edge
// leave no gap and cover no pixel twice. Back faces are rendered too (meshes may be open).
void Render(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
            const std::vector<GroundPlane>& planes, const RenderParams& params, RenderedView& view);

// The same scene, depth only: view.depth_m equals Render's pixel for pixel; normals_camera,
// labels and color are left empty. For views whose depth alone is used (the IR
// projector's, for the shadow test).
void RenderDepth(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
                 const std::vector<GroundPlane>& planes, const RenderParams& params, RenderedView& view);

}  // namespace touchtrack
