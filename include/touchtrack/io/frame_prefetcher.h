// Reads a sequence's frames ahead on a background thread, in order, so that PNG decoding
// (~20–25 ms a 640×480 depth + colour frame) overlaps the work on the previous frame.
//
//   FramePrefetcher frames(*reader);
//   while (std::optional<RgbdFrame> frame = frames.Next()) Process(*frame);
#pragma once

#include <cstddef>
#include <memory>
#include <optional>

#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {

class FramePrefetcher {
 public:
  // Frames [first, end) of `reader` (end clamped to its size), up to `n_ahead` decoded
  // ahead. The reader must outlive the prefetcher and is used only by its thread.
  explicit FramePrefetcher(SequenceReader& reader, std::size_t first = 0, std::size_t end = static_cast<std::size_t>(-1),
                           std::size_t n_ahead = 4);
  ~FramePrefetcher();  // stops and joins the thread; never throws
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  // The next frame in order, nullopt after the last. A frame the reader could not decode
  // rethrows its Error here, at its place; Next() then goes on with the following frame.
  [[nodiscard]] std::optional<RgbdFrame> Next();
  // Position (in the reader) of the frame the next call to Next() returns.
  [[nodiscard]] std::size_t position() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace touchtrack
