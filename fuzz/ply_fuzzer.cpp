// Fuzzes LoadModel (io/model_loader.h) on a PLY (ASCII and binary, any endianness) file: the bytes become model.ply.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/io/model_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("ply");
  const std::filesystem::path file = scratch.path() / "model.ply";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::LoadModel(file); });
  return 0;
}
