// Fuzzes the TUM RGB-D folder reader (io/sequence.h OpenSequence) on its lists: the input's
// first byte picks rgb.txt, depth.txt, groundtruth.txt or camera.json, the rest replaces it
// in a valid three-frame folder (8x6 images), and every frame is read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/image_codec.h"
#include "sequence_fixture.h"

namespace {

std::filesystem::path WriteFolder(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder / "depth");
  std::filesystem::create_directories(folder / "rgb");
  std::string depth_list = "# depth maps\n# timestamp filename\n";
  std::string rgb_list = "# color images\n";
  std::string ground_truth = "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < 3; ++i) {
    const std::string t = "100.0" + std::to_string(3 * i) + "0000";
    touchtrack::WriteDepthPng(folder / "depth" / (t + ".png"), touchtrack::DepthImage(8, 6, static_cast<std::uint16_t>(5000 + i)));
    touchtrack::WriteColorPng(folder / "rgb" / (t + ".png"), touchtrack::ColorImage(8, 6, touchtrack::Rgb8{10, 20, 30}));
    depth_list += t + " depth/" + t + ".png\n";
    rgb_list += t + " rgb/" + t + ".png\n";
    ground_truth += t + " 0.1 0.2 " + std::to_string(1 + i) + " 0 0 0 1\n";
  }
  touchtrack::fuzz::WriteBytes(folder / "depth.txt", depth_list);
  touchtrack::fuzz::WriteBytes(folder / "rgb.txt", rgb_list);
  touchtrack::fuzz::WriteBytes(folder / "groundtruth.txt", ground_truth);
  touchtrack::fuzz::WriteBytes(folder / "camera.json",
                               R"({"fx": 7.0, "fy": 7.5, "cx": 3.5, "cy": 2.5, "width": 8, "height": 6})");
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("tum_sequence");
  static const touchtrack::fuzz::FuzzedFolder folder(WriteFolder(scratch.path() / "tum"),
                                                     {"rgb.txt", "depth.txt", "groundtruth.txt", "camera.json"});
  folder.Run(touchtrack::fuzz::AsText(data, size));
  return 0;
}
