// Fuzzes the BOP scene reader (io/sequence.h OpenSequence) on its JSON files: the input's
// first byte picks scene_camera.json, scene_gt.json or frames.json, the rest replaces it in a
// valid two-frame scene (8x6 depth and colour, written by BopSceneWriter), and every frame's
// timestamp, ground truth and images are read.
#include <cstddef>
#include <cstdint>

#include "sequence_fixture.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"

namespace {

std::filesystem::path WriteScene(const std::filesystem::path& folder) {
  touchtrack::BopSceneWriter writer(folder);
  for (int i = 0; i < 2; ++i) {
    touchtrack::RgbdFrame frame;
    frame.depth = touchtrack::DepthImage(8, 6, static_cast<std::uint16_t>(800 + i));
    frame.color = touchtrack::ColorImage(8, 6, touchtrack::Rgb8{200, 100, 50});
    frame.intrinsics.width_px = 8;
    frame.intrinsics.height_px = 6;
    frame.intrinsics.fx_px = 7.0F;
    frame.intrinsics.fy_px = 7.0F;
    frame.intrinsics.cx_px = 3.5F;
    frame.intrinsics.cy_px = 2.5F;
    frame.timestamp_s = 0.5 * i;
    frame.frame_index = i;
    touchtrack::Pose camera_T_model = touchtrack::Pose::Identity();
    camera_T_model.translation() = Eigen::Vector3f(0.01F, 0.0F, 0.8F);
    writer.Write(frame, {{1, camera_T_model}});
  }
  writer.Finish();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("bop_scene");
  static const touchtrack::fuzz::FuzzedFolder scene(WriteScene(scratch.path() / "scene"),
                                                    {"scene_camera.json", "scene_gt.json", "frames.json"});
  scene.Run(touchtrack::fuzz::AsText(data, size));
  return 0;
}
