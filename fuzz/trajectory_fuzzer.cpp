// Fuzzes the eval command's text readers (io/trajectory.h): a TUM trajectory (the tracked
// estimate and TUM ground truth) and a point-pair table (--align), on the same bytes.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/io/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("trajectory");
  const std::filesystem::path file = scratch.path() / "trajectory.txt";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] {
    for (const touchtrack::TumPose& pose : touchtrack::ReadTumTrajectory(file)) (void)pose.ToPose();
  });
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::ReadPointPairs(file); });
  return 0;
}
