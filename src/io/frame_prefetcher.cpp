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
  };
  SequenceReader* reader = nullptr;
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
      } catch (...) {
        slot.error = std::current_exception();
      }
      lock.lock();
      ready.push_back(std::move(slot));
      changed.notify_all();
    }
  }
};

FramePrefetcher::FramePrefetcher(SequenceReader& reader, std::size_t first, std::size_t end, std::size_t n_ahead)
    : state_(std::make_unique<State>()) {
  state_->reader = &reader;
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
  std::unique_lock lock(s.mutex);
  if (s.next_to_return >= s.end) return std::nullopt;
  s.changed.wait(lock, [&s] { return !s.ready.empty(); });
  State::Slot slot = std::move(s.ready.front());
  s.ready.pop_front();
  ++s.next_to_return;
  lock.unlock();
  s.changed.notify_all();
  if (slot.error) std::rethrow_exception(slot.error);
  return std::move(slot.frame);
}

std::size_t FramePrefetcher::position() const {
  const std::lock_guard lock(state_->mutex);
  return state_->next_to_return;
}

}  // namespace touchtrack
