// The HIL rig's platform side (hil_rig.hpp): the harness's scheduling and CPU, the GPIO
// interrupt threads, the wake-up latency probe, a thread's context switches.
#include "test/vm/hil_rig.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "core/cancost/bus_time.hpp"
#include "core/common/crc.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/ins/novatel_protocol.hpp"
#include "hal/replay/replay_feed.hpp"
#include "hal/serial/serial_port.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "hal/velodyne/replayer.hpp"
#include "pipeline/clock_domains.hpp"
#include "test/vm/can_record_process.hpp"
#include "test/vm/vm_support.hpp"

#include "test/vm/hil_rig_detail.hpp"

namespace terrastat::test::hil {

using detail::sleep_until_mono;
using vm::monotonic_now_ns;
using vm::read_text;

TimeNs platform_wakeup_latency_ns(int wakeups) {
  TimeNs worst = -1;
  std::thread probe([&] {
    sched_param sp{};
    sp.sched_priority = 80;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
      return;
    }
    TimeNs next = monotonic_now_ns() + kNsPerMs;
    worst = 0;
    for (int i = 0; i < wakeups; ++i) {
      sleep_until_mono(next);
      worst = std::max(worst, monotonic_now_ns() - next);
      next += kNsPerMs;
    }
  });
  probe.join();
  return worst;
}

bool harness_realtime() {
  sched_param sp{};
  sp.sched_priority = 90;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
}
void harness_normal() {
  sched_param sp{};
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
}

bool harness_on_last_cpu() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  if (n < 2) {
    return false;
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(static_cast<std::size_t>(n - 1), &one);
  return sched_setaffinity(0, sizeof one, &one) == 0;
}

int raise_gpio_irq_threads(int priority) {
  int raised = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] < '0' || name[0] > '9') {
      continue;
    }
    const std::string comm = read_text(e.path().string() + "/comm");
    if (comm.rfind("irq/", 0) == 0 &&
        (comm.find("terra") != std::string::npos || comm.find("gpio") != std::string::npos)) {
      sched_param sp{};
      sp.sched_priority = priority;
      raised += sched_setscheduler(std::stoi(name), SCHED_FIFO, &sp) == 0 ? 1 : 0;
    }
  }
  return raised;
}

PlatformProbe::PlatformProbe() {
  const long cpus = std::clamp(sysconf(_SC_NPROCESSORS_ONLN), 1L, 8L);
  worst_.assign(static_cast<std::size_t>(cpus), -1);
  for (long cpu = 0; cpu < cpus; ++cpu) {
    threads_.emplace_back([this, cpu] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<std::size_t>(cpu), &set);
      sched_param sp{};
      sp.sched_priority = 95;
      if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0 ||
          pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
        return;
      }
      // 2 ms releases: a stall long enough to matter (half the VM's 5 ms monitor deadline)
      // still shows, at less of the emulated CPU than cyclictest's 1 ms.
      constexpr TimeNs kPeriod = 2 * kNsPerMs;
      TimeNs worst = 0;
      TimeNs next = monotonic_now_ns() + kPeriod;
      while (!stop_.load(std::memory_order_relaxed)) {
        sleep_until_mono(next);
        const TimeNs now = monotonic_now_ns();
        worst = std::max(worst, now - next);
        // Re-phased after a late wake-up: a probe that chased missed releases back to back
        // would spin above every task.
        next = std::max(next + kPeriod, now + kPeriod / 2);
      }
      worst_[static_cast<std::size_t>(cpu)] = worst;
    });
  }
}
PlatformProbe::~PlatformProbe() { (void)finish(); }
TimeNs PlatformProbe::finish() {
  stop_.store(true);
  for (std::thread& t : threads_) {
    if (t.joinable()) {
      t.join();
    }
  }
  return worst_.empty() ? -1 : *std::max_element(worst_.begin(), worst_.end());
}

long long thread_switches(pid_t pid, const std::string& comm) {
  const std::string base = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(base, ec)) {
    if (read_text(e.path().string() + "/comm") != comm) {
      continue;
    }
    std::istringstream in(read_text(e.path().string() + "/status"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0) {
        return std::stoll(line.substr(line.find(':') + 1));
      }
    }
  }
  return -1;
}

}  // namespace terrastat::test::hil
