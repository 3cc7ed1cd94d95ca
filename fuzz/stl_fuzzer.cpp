// Fuzzes LoadModel (io/model_loader.h) on a STL (ASCII and binary) file: the bytes become model.stl.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/io/model_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("stl");
  const std::filesystem::path file = scratch.path() / "model.stl";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::LoadModel(file); });
  return 0;
}
