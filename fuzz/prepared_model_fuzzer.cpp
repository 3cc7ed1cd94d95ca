// Fuzzes LoadPreparedModel (detect/object_model.h), the detector's binary model cache: the
// bytes become model.ttmodel. A cache can be cut short by a full disk or a killed run, and
// PrepareCached rebuilds it on a clean Error, so every other outcome is a bug.
//
// The seed (corpus/prepared_model/mug-coarse.ttmodel, 13.6 kB) is the built-in mug prepared
// coarsely, written by
//   touchtrack detect --model mug --input <a simulated static scene> --cache DIR
//     --set detect.prepare.sample_spacing_ratio=0.2 --set detect.prepare.pair_spacing_ratio=0.3
//     --set detect.prepare.angle_step_deg=60 --set detect.prepare.n_distance_bins=1
//     --set detect.prepare.n_verify_points=20 --set detect.prepare.view_subdivisions=0
//     --set detect.prepare.n_contour_probes=2 --set detect.prepare.n_smooth_levels=1
// (raise it when kPreparedModelFormatVersion changes: a seed of another version is rejected
// at its first field).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/detect/object_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("prepared_model");
  const std::filesystem::path file = scratch.path() / "model.ttmodel";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::LoadPreparedModel(file); });
  return 0;
}
