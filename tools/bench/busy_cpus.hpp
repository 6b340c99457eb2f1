#pragma once
// A diagnostic for the threaded figures: one SCHED_IDLE thread per online CPU, pinned and
// spinning, for as long as the object lives, so that no CPU ever goes idle.
//
// Why: on a virtual machine whose guest idles by HLT (no cpuidle driver, e.g. Firecracker),
// every job that follows an idle CPU pays for the exit to the host and comes back to cold
// caches and branch predictors; the executive's threads, idle ~70 % of the time, pay it on
// nearly every release, where the offline loop, never idle, pays it never. Run once with and
// once without: the difference is the machine's idle cost, the rest is the executive's.
// SCHED_IDLE runs only when nothing else can: a SCHED_FIFO task or the SCHED_OTHER worker
// preempts it at once, so the spinners take no CPU the measured threads want.
//
// Bench only (std::thread, heap): never in the product.
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace terrastat::bench {

class BusyCpus {
 public:
  // Starts the spinners and returns once each has been pinned and put in SCHED_IDLE or has
  // given up (counted in failures()).
  BusyCpus();
  ~BusyCpus();
  BusyCpus(const BusyCpus&) = delete;
  BusyCpus& operator=(const BusyCpus&) = delete;
  BusyCpus(BusyCpus&&) = delete;
  BusyCpus& operator=(BusyCpus&&) = delete;

  // Spinners that could not be pinned or put in SCHED_IDLE (they were stopped again).
  [[nodiscard]] std::size_t failures() const noexcept { return failures_.load(); }
  [[nodiscard]] std::size_t spinners() const noexcept { return threads_.size(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> failures_{0};
  std::atomic<std::size_t> settled_{0};  // spinners past their set-up, failed or not
  std::vector<std::thread> threads_;
};

}  // namespace terrastat::bench
