#include "tools/terrastat/live_view.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>

namespace terrastat::cli {

namespace {
// Lock-free, so setting it is async-signal-safe.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_stop_signal(int /*signal*/) { g_stop.store(true); }
}  // namespace

StopOnSignal::StopOnSignal() {
  g_stop.store(false);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

bool StopOnSignal::requested() const { return g_stop.load(); }

void draw_status(Report& report, const std::string& text, int lines, bool tty, bool& drawn) {
  if (tty) {
    if (drawn) {
      report.say("\033[%dA\r", lines);
    }
    report.say("\033[J%s\n", text.c_str());
    drawn = true;
  } else {
    report.say("%s\n", text.c_str());
  }
  std::fflush(stdout);
}

}  // namespace terrastat::cli
