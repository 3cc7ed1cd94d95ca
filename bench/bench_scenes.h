// Synthetic scenes shared by the benchmarks, so that ours and the peers' run on the same data.
#pragma once

#include <vector>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack::bench {

// A 640×480 Kinect-v1-like depth frame (mm, ~2 % dropouts) of a tabletop with four boxes,
// a floor and a wall, seen from 0.9 m above and 0.8 m in front of the table.
[[nodiscard]] RgbdFrame TabletopFrame();

// The same world as TabletopFrame as a scene for the renderer: the four boxes as meshes,
// the procedural mug standing between them, the table top and the wall as planes (both
// infinite, so the table hides the floor), in the camera frame. The objects point at the
// meshes held here: keep the scene alive (and in place) while they are used.
struct TabletopScene {
  std::vector<Mesh> meshes;  // the boxes, then the mug
  std::vector<SceneObject> objects;
  std::vector<GroundPlane> planes;

  TabletopScene();
  TabletopScene(const TabletopScene&) = delete;
  TabletopScene& operator=(const TabletopScene&) = delete;
};

// The renderer's standard scene: the procedural mug 1 m in front of the camera, seen 20°
// from above, standing on an infinite table plane.
struct MugOnTableScene {
  Mesh mug;
  std::vector<SceneObject> objects;
  std::vector<GroundPlane> planes;

  MugOnTableScene();
  MugOnTableScene(const MugOnTableScene&) = delete;
  MugOnTableScene& operator=(const MugOnTableScene&) = delete;
};

}  // namespace touchtrack::bench
