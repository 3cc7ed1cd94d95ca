#include "touchtrack/stop_signal.h"

#include <atomic>
#include <csignal>

namespace touchtrack::app {
namespace {

std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

extern "C" void OnStopSignal(int) { g_stop_requested.store(true); }

using Handler = void (*)(int);
Handler g_previous_int = SIG_DFL;
Handler g_previous_term = SIG_DFL;

}  // namespace

StopSignal::StopSignal() {
  g_stop_requested.store(false);
  g_previous_int = std::signal(SIGINT, OnStopSignal);
  g_previous_term = std::signal(SIGTERM, OnStopSignal);
}

StopSignal::~StopSignal() {
  std::signal(SIGINT, g_previous_int);
  std::signal(SIGTERM, g_previous_term);
}

bool StopSignal::requested() const { return g_stop_requested.load(); }

}  // namespace touchtrack::app
