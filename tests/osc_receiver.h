// A real OSC receiver for tests (liblo's server thread on a free loopback port): every
// message it gets, with its path, type tags and arguments.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstring>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include <lo/lo.h>

namespace touchtrack::testing {

// One received message: its path, type tags and arguments as text or numbers.
struct OscMessage {
  std::string path;
  std::string types;
  std::vector<double> numbers;  // i, f, h, d arguments in order
  std::vector<std::string> strings;
};

class OscReceiver {
 public:
  OscReceiver() {
    server_ = lo_server_thread_new(nullptr, nullptr);  // a free port
    lo_server_thread_add_method(server_, nullptr, nullptr, &OscReceiver::Handle, this);
    lo_server_thread_start(server_);
  }
  ~OscReceiver() { lo_server_thread_free(server_); }
  OscReceiver(const OscReceiver&) = delete;
  OscReceiver& operator=(const OscReceiver&) = delete;

  [[nodiscard]] int port() const { return lo_server_thread_get_port(server_); }

  // Waits (at most 5 s) until `n` messages have arrived.
  std::vector<OscMessage> WaitFor(std::size_t n) {
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_.wait_for(lock, std::chrono::seconds(5), [&] { return messages_.size() >= n; });
    return messages_;
  }

  // Waits until nothing has arrived for `quiet` (at most 10 s in all); everything so far.
  std::vector<OscMessage> WaitUntilQuiet(std::chrono::milliseconds quiet) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (std::size_t seen = messages_.size(); std::chrono::steady_clock::now() < deadline; seen = messages_.size()) {
      if (!arrived_.wait_for(lock, quiet, [&] { return messages_.size() != seen; })) break;
    }
    return messages_;
  }

 private:
  static int Handle(const char* path, const char* types, lo_arg** argv, int argc, lo_message, void* user) {
    auto* self = static_cast<OscReceiver*>(user);
    OscMessage r{path, types, {}, {}};
    for (int i = 0; i < argc; ++i) {
      // liblo aligns arguments to 4 bytes, not to lo_arg's 8: copy them out, do not read through lo_arg.
      const void* arg = argv[i];
      switch (types[i]) {
        case 'i': {
          std::int32_t v = 0;
          std::memcpy(&v, arg, sizeof v);
          r.numbers.push_back(v);
          break;
        }
        case 'f': {
          float v = 0.0F;
          std::memcpy(&v, arg, sizeof v);
          r.numbers.push_back(static_cast<double>(v));
          break;
        }
        case 's': r.strings.emplace_back(static_cast<const char*>(arg)); break;
        case 't': {
          std::uint32_t seconds = 0;
          std::memcpy(&seconds, arg, sizeof seconds);
          r.numbers.push_back(static_cast<double>(seconds));
          break;
        }
        default: break;
      }
    }
    {
      const std::lock_guard<std::mutex> lock(self->mutex_);
      self->messages_.push_back(std::move(r));
    }
    self->arrived_.notify_all();
    return 0;
  }

  lo_server_thread server_ = nullptr;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<OscMessage> messages_;
};

}  // namespace touchtrack::testing
