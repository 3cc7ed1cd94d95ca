// Image files (private to io, and to later modules that write PNGs: simulator, viewer previews).
// This is the one place that includes OpenCV's imgcodecs; callers see only our Image types.
//
// Every function throws touchtrack::Error with one line naming the file:
//   "<file>: cannot open the file for reading"
//   "<file>: cannot decode the image (corrupt or truncated?)"            (also for an empty file)
//   "<file>: depth image is 8-bit with 1 channel(s); expected 16-bit single-channel (uint16) depth"
//   "<file>: depth image is 320x240; expected 640x480 like the first frame"
//   "<file>: colour image is 16-bit with 3 channel(s); expected 8-bit grey, RGB or RGBA"
//   "<file>: cannot write the file (<strerror text, e.g. No space left on device>)"
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "touchtrack/core/image.h"
#include "touchtrack/io/atomic_file.h"

namespace touchtrack {

using GrayImage = Image<std::uint8_t>;

// What a PNG's header (IHDR) says, read without decoding the pixels. n_channels and
// bit_depth are what the decoder will produce: palette images count as 3 channels of
// 8 bits, and 1/2/4-bit grey as 8 bits.
struct PngHeader {
  int width_px = 0;
  int height_px = 0;
  int bit_depth = 0;   // 8 or 16
  int n_channels = 0;  // 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
};

// Reads the header of a PNG file; "cannot decode the image (corrupt or truncated?)" when it
// is not a PNG (or is empty).
[[nodiscard]] PngHeader ReadPngHeader(const std::filesystem::path& file);

// Throws the "depth image is N-bit with C channel(s); expected 16-bit single-channel (uint16)
// depth" error unless the header is 16-bit single channel.
void CheckDepthPngHeader(const std::filesystem::path& file, const PngHeader& header);

// Reads a uint16 single-channel PNG (depth in sensor units, 0 = no measurement).
[[nodiscard]] DepthImage ReadDepthPng(const std::filesystem::path& file);
// As above, and the image must be expected_width_px × expected_height_px; otherwise
// "depth image is WxH; expected EWxEH <size_rule>" (e.g. size_rule = "like the first frame").
[[nodiscard]] DepthImage ReadDepthPng(const std::filesystem::path& file, int expected_width_px,
                                      int expected_height_px, std::string_view size_rule);

// Reads an 8-bit colour image (PNG or JPEG, chosen by content): grey is replicated to RGB,
// alpha is dropped, OpenCV's BGR order is turned into RGB. JPEG EXIF orientation is ignored
// (pixels as stored, like the depth).
[[nodiscard]] ColorImage ReadColorImage(const std::filesystem::path& file);

// PNG writers. Each encodes in memory and then writes the file atomically (temporary file
// in the same folder, written, renamed), so a reader never sees half an image. PNG level 1
// with RLE: a 640×480 depth image encodes in ~7 ms, a colour image in ~17 ms (see the .cpp).
void WriteDepthPng(const std::filesystem::path& file, const DepthImage& depth);
void WriteColorPng(const std::filesystem::path& file, const ColorImage& color);
void WriteGrayPng(const std::filesystem::path& file, const GrayImage& gray);  // 8-bit previews, masks

}  // namespace touchtrack
