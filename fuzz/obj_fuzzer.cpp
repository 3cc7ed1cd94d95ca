// Fuzzes LoadModel (io/model_loader.h) on a Wavefront OBJ (through Assimp) file: the bytes become model.obj
// (beside it model.mtl, materials "red" and "blue").
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/io/model_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("obj");
  const std::filesystem::path file = scratch.path() / "model.obj";
  // A material library beside it, for files that say "mtllib model.mtl".
  static const bool wrote_materials = [&] {
    touchtrack::fuzz::WriteBytes(scratch.path() / "model.mtl", "newmtl red\nKd 0.8 0.1 0.1\nnewmtl blue\nKd 0.1 0.1 0.8\n");
    return true;
  }();
  (void)wrote_materials;
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::LoadModel(file); });
  return 0;
}
