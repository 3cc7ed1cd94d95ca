// Fuzzes the frame decoders of the sequence readers (src/io/image_codec.h): the bytes become
// frame.png, whose header is read and which is decoded as depth (checked against an 8x6
// first frame, as a sequence's later frames are) and as colour (PNG or JPEG by content).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "io/image_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("image");
  const std::filesystem::path file = scratch.path() / "frame.png";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] {
    const touchtrack::PngHeader header = touchtrack::ReadPngHeader(file);
    touchtrack::CheckDepthPngHeader(file, header);
  });
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::ReadDepthPng(file, 8, 6, "like the first frame"); });
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::ReadDepthPng(file); });
  touchtrack::fuzz::ExpectCleanOutcome([&] { (void)touchtrack::ReadColorImage(file); });
  return 0;
}
