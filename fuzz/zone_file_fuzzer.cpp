// Fuzzes ReadZoneFile (io/zone_file.h) on zones.json, then resolves what it read against a
// small model with vertex labels and colours and looks a few points up in the zones.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/io/zone_file.h"

namespace {

// A unit cube's corners (metres), labels 0..3 and two colours.
touchtrack::Mesh SmallModel() {
  touchtrack::Mesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(0.1F * static_cast<float>(i & 1), 0.1F * static_cast<float>((i >> 1) & 1),
                               0.1F * static_cast<float>((i >> 2) & 1));
    mesh.labels.push_back(i % 4);
    mesh.colors.push_back(i % 2 == 0 ? touchtrack::Rgb8{255, 0, 0} : touchtrack::Rgb8{0, 0, 255});
  }
  return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("zone_file");
  static const touchtrack::Mesh model = SmallModel();
  const std::filesystem::path file = scratch.path() / "zones.json";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] {
    const touchtrack::ZoneFile zone_file = touchtrack::ReadZoneFile(file);
    (void)zone_file.NeedsModel();
    const touchtrack::ZoneSet zones = touchtrack::ResolveZones(zone_file, model, file);
    for (const Eigen::Vector3f& p : model.vertices) (void)zones.ZoneIdAt(p);
    (void)zones.ZoneIdAt(Eigen::Vector3f(0.05F, 0.05F, 0.05F));
  });
  return 0;
}
