#pragma once
// Signals for terrastatd: SIGTERM, SIGINT and SIGHUP are blocked in every thread (the mask
// is set before any thread exists, and threads inherit it, so no real-time thread is ever
// interrupted) and read from a signalfd by one non-real-time watcher thread, which turns
// SIGTERM/SIGINT into a stop request. SIGHUP is counted and ignored: the configuration is
// fixed at start-up.
#include <atomic>
#include <cstdint>
#include <string>

namespace terrastat::firmware {

class SignalWatch {
 public:
  // Blocks the signals and opens the signalfd; false with the reason on failure.
  bool block(std::string* error);
  // Starts the watcher thread (after block()).
  bool start(std::string* error);

  [[nodiscard]] const std::atomic<bool>& stop_requested() const noexcept { return stop_; }
  [[nodiscard]] std::uint64_t hangups() const noexcept { return hangups_.load(); }
  [[nodiscard]] int last_signal() const noexcept { return last_.load(); }

 private:
  static void* watch(void* self) noexcept;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> hangups_{0};
  std::atomic<int> last_{0};
};

}  // namespace terrastat::firmware
