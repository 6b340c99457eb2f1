#include "tools/bench/busy_cpus.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cstddef>

namespace terrastat::bench {
namespace {

// A hint to the core that this is a spin: on a core shared by two hardware threads it yields
// the pipeline to the sibling.
inline void cpu_relax() noexcept {
#if defined(__x86_64__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

BusyCpus::BusyCpus() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  for (long cpu = 0; cpu < n; ++cpu) {
    threads_.emplace_back([this, cpu] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<std::size_t>(cpu), &set);
      const sched_param idle{0};
      if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0 ||
          pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle) != 0) {
        failures_.fetch_add(1);
        settled_.fetch_add(1);
        return;  // an unpinned or normal-priority spinner would take CPU from the run
      }
      settled_.fetch_add(1);
      while (!stop_.load(std::memory_order_relaxed)) {
        cpu_relax();
      }
    });
  }
  // failures() is read right after construction: wait until every spinner has tried.
  while (settled_.load() < threads_.size()) {
    std::this_thread::yield();
  }
}

BusyCpus::~BusyCpus() {
  stop_.store(true, std::memory_order_relaxed);
  for (std::thread& t : threads_) {
    t.join();
  }
}

}  // namespace terrastat::bench
