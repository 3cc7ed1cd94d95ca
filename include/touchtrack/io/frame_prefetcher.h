// Reads a sequence's frames ahead on a background thread, in order, so that PNG decoding
// (~20–25 ms a 640×480 depth + colour frame) overlaps the work on the previous frame.
//
//   FramePrefetcher frames(*reader);
//   while (std::optional<RgbdFrame> frame = frames.Next()) Process(*frame);
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {

// What Next() does with a frame the reader rejects with FrameReadError (a corrupt,
// truncated or wrongly sized image): skip it with a warning, or rethrow it at its place.
enum class UnreadableFrames { kSkip, kThrow };

class FramePrefetcher {
 public:
  // Frames [first, end) of `reader` (end clamped to its size), up to `n_ahead` decoded
  // ahead. The reader must outlive the prefetcher and is used only by its thread.
  explicit FramePrefetcher(SequenceReader& reader, std::size_t first = 0, std::size_t end = static_cast<std::size_t>(-1),
                           std::size_t n_ahead = 4, UnreadableFrames unreadable = UnreadableFrames::kSkip);
  ~FramePrefetcher();  // stops and joins the thread; never throws
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  // The next frame in order, nullopt after the last. A frame the reader rejects with
  // FrameReadError is, with kSkip, passed over with one warning line on stderr
  // (WarnSkippedFrame, printed when the frame is read ahead) and kept for TakeSkipped(); when the end is reached without one
  // readable frame, Next() throws NoReadableFrameError. With kThrow it rethrows the error
  // here, at its place, and the next call goes on with the following frame. Any other
  // Error of the reader is rethrown at its place either way.
  [[nodiscard]] std::optional<RgbdFrame> Next();
  // The frames skipped since the last call, in order (a frame loop writes each as a line
  // right after Next(): SkippedFrameJsonLine).
  [[nodiscard]] std::vector<SkippedFrame> TakeSkipped();
  // Every frame skipped so far.
  [[nodiscard]] const std::vector<SkippedFrame>& skipped() const;
  // Position (in the reader) of the frame the next call to Next() returns.
  [[nodiscard]] std::size_t position() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace touchtrack
