#include "touchtrack/io/frame_prefetcher.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace touchtrack {

struct FramePrefetcher::State {
  struct Slot {
    std::optional<RgbdFrame> frame;
    std::exception_ptr error;
    std::optional<SkippedFrame> skipped;  // kSkip: the reader rejected the frame with FrameReadError
  };
  SequenceReader* reader = nullptr;
  UnreadableFrames unreadable = UnreadableFrames::kSkip;
  std::size_t n_returned = 0;          // by Next()
  std::vector<SkippedFrame> skipped;   // by Next()
  std::size_t n_taken = 0;             // skipped[0, n_taken) were returned by TakeSkipped()
  std::size_t next_to_read = 0;    // by the thread
  std::size_t next_to_return = 0;  // by Next()
  std::size_t end = 0;
  std::size_t n_ahead = 1;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Slot> ready;  // frames next_to_return, next_to_return + 1, …
  bool stopping = false;
  std::thread thread;

  void Run() {
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait(lock, [this] { return stopping || (ready.size() < n_ahead && next_to_read < end); });
      if (stopping) return;
      const std::size_t position = next_to_read++;
      lock.unlock();
      Slot slot;
      try {
        slot.frame = reader->ReadFrame(position);
      } catch (const FrameReadError& error) {
        if (unreadable == UnreadableFrames::kSkip) {
          slot.skipped = MakeSkippedFrame(*reader, position, error);
          WarnSkippedFrame(*slot.skipped);  // here, so warnings come in the order the frames are read
        } else {
          slot.error = std::current_exception();
        }
      } catch (...) {
        slot.error = std::current_exception();
      }
      lock.lock();
      ready.push_back(std::move(slot));
      changed.notify_all();
    }
  }
};

FramePrefetcher::FramePrefetcher(SequenceReader& reader, std::size_t first, std::size_t end, std::size_t n_ahead,
                                 UnreadableFrames unreadable)
    : state_(std::make_unique<State>()) {
  state_->reader = &reader;
  state_->unreadable = unreadable;
  state_->end = std::min(end, reader.size());
  state_->next_to_read = std::min(first, state_->end);
  state_->next_to_return = state_->next_to_read;
  state_->n_ahead = std::max<std::size_t>(1, n_ahead);
  state_->thread = std::thread([state = state_.get()] { state->Run(); });
}

FramePrefetcher::~FramePrefetcher() {
  {
    const std::lock_guard lock(state_->mutex);
    state_->stopping = true;
  }
  state_->changed.notify_all();
  state_->thread.join();
}

std::optional<RgbdFrame> FramePrefetcher::Next() {
  State& s = *state_;
  for (;;) {
    std::unique_lock lock(s.mutex);
    if (s.next_to_return >= s.end) {
      if (s.n_returned == 0 && !s.skipped.empty()) throw NoReadableFrameError(s.reader->info().path, s.skipped);
      return std::nullopt;
    }
    s.changed.wait(lock, [&s] { return !s.ready.empty(); });
    State::Slot slot = std::move(s.ready.front());
    s.ready.pop_front();
    ++s.next_to_return;
    lock.unlock();
    s.changed.notify_all();
    if (slot.error) std::rethrow_exception(slot.error);
    if (slot.skipped) {
      const std::lock_guard relock(s.mutex);
      s.skipped.push_back(std::move(*slot.skipped));
      continue;
    }
    const std::lock_guard relock(s.mutex);
    ++s.n_returned;
    return std::move(slot.frame);
  }
}

std::vector<SkippedFrame> FramePrefetcher::TakeSkipped() {
  const std::lock_guard lock(state_->mutex);
  std::vector<SkippedFrame> taken(state_->skipped.begin() + static_cast<std::ptrdiff_t>(state_->n_taken), state_->skipped.end());
  state_->n_taken = state_->skipped.size();
  return taken;
}

const std::vector<SkippedFrame>& FramePrefetcher::skipped() const { return state_->skipped; }

std::size_t FramePrefetcher::position() const {
  const std::lock_guard lock(state_->mutex);
  return state_->next_to_return;
}

}  // namespace touchtrack
