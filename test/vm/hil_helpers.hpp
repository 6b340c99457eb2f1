#pragma once
// The HIL scenarios' shared helpers (vm_hil_test.cpp, vm_hil_network_test.cpp): reading
// terrastatd's summary, sampling the output lines, milestones. Test code: allocates freely.
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/common/time.hpp"
#include "test/support/summary_counts.hpp"
#include "test/vm/hil_rig.hpp"
#include "test/vm/vm_support.hpp"

namespace terrastat::test::hil {

using terrastat::test::vm::monotonic_now_ns;

using terrastat::test::count_after;
using terrastat::test::count_before;
using terrastat::test::slurp;

// The ECU's bring-up (docs/hardening.md): net.core.rmem_max raised so the lidar receiver's
// 4 MiB SO_RCVBUF is granted (the stock 208 KiB holds ~90 datagrams: a stalled emulated
// guest overflows it), put back when the scope ends.
class RmemMaxRaised {
 public:
  RmemMaxRaised() : before_(slurp(kPath)) {
    std::ofstream(kPath) << "8388608\n";
    REQUIRE(std::stoll(slurp(kPath)) == 8388608);
  }
  RmemMaxRaised(const RmemMaxRaised&) = delete;
  RmemMaxRaised& operator=(const RmemMaxRaised&) = delete;
  RmemMaxRaised(RmemMaxRaised&&) = delete;
  RmemMaxRaised& operator=(RmemMaxRaised&&) = delete;
  ~RmemMaxRaised() { std::ofstream(kPath) << before_; }

 private:
  static constexpr const char* kPath = "/proc/sys/net/core/rmem_max";
  std::string before_;
};

inline void set_link(const char* ifname, bool up) { REQUIRE(vm::set_link_up(ifname, up)); }

// Output lines sampled every 5 ms on their own thread: level changes with their stamps.
struct Sampler {
  struct Edge {
    TimeNs mono_ns;
    bool level;
  };
  std::vector<Edge> heartbeat;
  std::vector<Edge> ready;
  std::atomic<bool> stop{false};
  std::thread thread;
  Sampler() = default;
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  Sampler(Sampler&&) = delete;
  Sampler& operator=(Sampler&&) = delete;
  ~Sampler() {
    if (thread.joinable()) {
      join();
    }
  }
  void start() {
    (void)sim_line(0);  // the sysfs paths found here, on the main thread
    thread = std::thread([this] {
      bool hb = read_output(kHeartbeatOut);
      bool rd = read_output(kReadyOut);
      while (!stop.load()) {
        const bool h = read_output(kHeartbeatOut);
        const bool r = read_output(kReadyOut);
        const TimeNs t = monotonic_now_ns();
        if (h != hb) {
          heartbeat.push_back({t, h});
          hb = h;
        }
        if (r != rd) {
          ready.push_back({t, r});
          rd = r;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  void join() {
    stop = true;
    if (thread.joinable()) {
      thread.join();
    }
  }
  // Longest time between heartbeat changes within [from, to].
  [[nodiscard]] TimeNs longest_gap(TimeNs from, TimeNs to) const {
    TimeNs last = from;
    TimeNs gap = 0;
    for (const Edge& e : heartbeat) {
      if (e.mono_ns < from || e.mono_ns > to) {
        continue;
      }
      gap = std::max(gap, e.mono_ns - last);
      last = e.mono_ns;
    }
    return std::max(gap, to - last);
  }
  [[nodiscard]] std::size_t toggles(TimeNs from, TimeNs to) const {
    return static_cast<std::size_t>(
        std::count_if(heartbeat.begin(), heartbeat.end(),
                      [&](const Edge& e) { return e.mono_ns >= from && e.mono_ns <= to; }));
  }
};

inline TimeNs percentile(std::vector<TimeNs> v, double q) {
  if (v.empty()) {
    return -1;
  }
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

// What a terrastatd run wrote: exit code, stderr, summary.
struct RunResult {
  int exit_code = -2;
  std::string said;
  std::string summary;
};

// The monitor's deadline misses from the summary's task table ("monitor prio 80 ... N misses").
inline long long monitor_misses(const std::string& summary) {
  const auto at = summary.find("\n  monitor ");
  if (at == std::string::npos) {
    return -1;
  }
  return count_before(summary.substr(at + 1, summary.find('\n', at + 1) - at - 1), "misses");
}

// Milestones on stdout (the VM console), for the budget.
inline void mark(const char* what) {
  static const TimeNs start = monotonic_now_ns();
  std::printf("hil: t+%.1f s %s\n", static_cast<double>(monotonic_now_ns() - start) * 1e-9, what);
  std::fflush(stdout);
}

inline std::vector<std::string> daemon_args(const std::string& cfg, const std::string& out) {
  return {TERRASTATD_PATH, "--config", cfg, "--out", out, "--no-progress"};
}

}  // namespace terrastat::test::hil
