// Ctrl-C (SIGINT) and SIGTERM as a request to stop: a command's frame loop asks
// StopRequested() each frame and finishes its outputs instead of dying mid-write.
#pragma once

namespace touchtrack::app {

// Installs the handlers for its lifetime (the previous ones come back after).
class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  // Whether a stop was asked for since construction.
  [[nodiscard]] bool requested() const;
};

}  // namespace touchtrack::app
