// The HIL bench (docs/hil.md), in one bench-VM boot: terrastatd live as a process against
// the guest kernel's real paths -- the cost cells on vcan0 (SocketCAN), the INS stream on
// the VM's null-modem pair of 8250 UARTs, the Velodyne packets over loopback UDP at 1x, the
// GPIO roles on gpio-sim -- with `terrastat can-record` logging the bus and the receiver
// library rebuilding the regions from that log. The reference is terrastatd's own offline
// replay of the same files on the virtual clock (the step functions `terrastat replay`
// runs; test/firmware holds the two equal): when the live run lost nothing, its global
// maps equal the offline ones byte for byte and its last complete region equals the offline
// run's final one, cell for cell (earlier regions are compared and printed only: where a
// region is placed depends on when the INS arrived). Faults injected while running: inhibit
// asserted and released, vcan0 down and up, the lidar falling silent, SIGTERM; in a second
// run the INS silent, its status bad, 1 % of its bytes corrupted and CLOCK_REALTIME
// stepped; a stuck map task (its own run); a bad configuration (refused before anything
// opens); the network's faults (its own run). Behaviour is asserted on any platform, timing
// only where a probe shows the platform can decide it (docs/hil.md). Figures print as
// `hil: name value unit`.
//
// This file: fault 11 (a bad configuration) and fault 10 (a stuck map task); the live run
// is vm_hil_live_test.cpp, the INS faults vm_hil_ins_faults_test.cpp and
// vm_hil_ins_silence_test.cpp, the network faults vm_hil_network_test.cpp.
#include <fcntl.h>
#include <net/if.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/cancost/wire/layout.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/gpio/gpio_chip.hpp"
#include "hal/gpio/gpio_line.hpp"
#include "pipeline/clock_domains.hpp"
#include "test/vm/hil_helpers.hpp"
#include "test/vm/hil_rig.hpp"
#include "test/vm/vm_support.hpp"

using namespace terrastat;             // NOLINT(google-build-using-namespace)
using namespace terrastat::test::hil;  // NOLINT(google-build-using-namespace)
using terrastat::cancost::OutputState;
using terrastat::test::vm::monotonic_now_ns;

TEST_CASE("HIL fault 11: a bad configuration is refused with file:line, nothing opened",
          "[vm][hil]") {
  const std::string dir = scratch("badcfg");
  const std::string cfg = write_config(dir + "/bad.toml", 2368, 8308,
                                       "heartbeat_period_s = 0.05\n");  // no such key
  hal::CanSocket watch;
  REQUIRE(watch.open("vcan0") == hal::CanOpenStatus::ok);
  mark("bad config");
  Child c = spawn(daemon_args(cfg, dir + "/out"));
  ChildGuard guard{c.pid};
  std::string said;
  read_until(c.err, "\n", 20.0, said);
  const int rc = wait_exit(c.pid, 20.0);
  INFO(said);
  CHECK(rc == 2);
  CHECK(said.find(cfg + ": line ") != std::string::npos);
  CHECK(said.find("[gpio] unknown key 'heartbeat_period_s'") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/out"));  // no output folder made
  // Nothing opened: the GPIO lines are free, nothing went onto the bus.
  hal::GpioChip chip;
  REQUIRE(chip.open("terrastat-sim") == hal::GpioStatus::ok);
  hal::GpioOutput hb;
  CHECK(hb.request(chip, "heartbeat_out", false) == hal::GpioStatus::ok);
  CHECK_FALSE(test::vm::wait_readable(watch.native_handle(), 200));
  // The same file with the key fixed passes --check-config (control: the refusal was the key).
  const std::string good = write_config(dir + "/good.toml", 2368, 8308);
  Child ok = spawn({TERRASTATD_PATH, "--config", good, "--check-config"});
  CHECK(wait_exit(ok.pid, 20.0) == 0);
  close(c.err);
  close(ok.err);
}

TEST_CASE("HIL fault 10: a stuck map task stops the heartbeat; it resumes after", "[vm][hil]") {
  mark("stuck task");
  const std::string dir = scratch("stuck");
  const auto ports = free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t dport = ports[0];
  const std::uint16_t pport = ports[1];
  const std::string cfg = write_config(dir + "/hil.toml", dport, pport, kVmTaskSet);
  PlatformProbe probe;  // the platform's own latency during the run (timing checks only)
  Sampler lines;
  lines.start();
  // Map job 75 (1.5 s after start at the VM's 20 ms) busy-runs 0.8 s: a stuck task.
  std::vector<std::string> args = daemon_args(cfg, dir + "/out");
  args.insert(args.end(), {"--inject-map-stall", "75:0.8"});
  std::string said;
  Child d = start_daemon(args, said);
  ChildGuard guard{d.pid};
  const TimeNs start = monotonic_now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(4000));
  kill(d.pid, SIGTERM);
  const int rc = wait_exit(d.pid, 60.0);
  lines.join();
  const TimeNs platform = probe.finish();
  const bool decidable = platform >= 0 && platform < 5 * kNsPerMs / 2;  // half the monitor's
  std::printf("hil: stuck_task platform latency during the run %.2f ms\n",
              static_cast<double>(platform) * 1e-6);
  const std::string summary = slurp(dir + "/out/summary.txt");
  INFO(summary);
  CHECK(rc == 0);
  const TimeNs end = start + 4000 * kNsPerMs;
  const TimeNs gap = lines.longest_gap(start + 200 * kNsPerMs, end);
  std::printf("hil: stuck_task heartbeat gap %.1f ms (stall 800 ms, toggle 50 ms)\n",
              static_cast<double>(gap) * 1e-6);
  // The heartbeat holds while the map job runs long: at least most of the stall (a heartbeat
  // that kept toggling through it fails here).
  CHECK(gap >= 600 * kNsPerMs);
  CHECK(count_before(summary, "stuck-task reports") >= 1);
  // Decidable only where the monitor itself missed nothing (the stall's own task aside).
  const long long mon_misses = monitor_misses(summary);
  std::printf("hil: stuck_task monitor misses %lld\n", mon_misses);
  if (decidable && mon_misses == 0) {
    // ... and toggles before and after it (the monitor re-arms once no task is late).
    CHECK(lines.toggles(start, start + 1200 * kNsPerMs) >= 5);
    CHECK(lines.toggles(start + 2800 * kNsPerMs, end) >= 5);
  } else {
    std::printf("hil: stuck_task toggles before %zu after %zu (rate not decidable here)\n",
                lines.toggles(start, start + 1200 * kNsPerMs),
                lines.toggles(start + 2800 * kNsPerMs, end));
  }
  close(d.err);
}
