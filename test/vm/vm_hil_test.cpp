// The HIL bench (docs/hil.md), in one bench-VM boot: terrastatd live as a process against
// the guest kernel's real paths -- the cost cells on vcan0 (SocketCAN), the INS stream on
// the second 8250 UART, the Velodyne packets over loopback UDP at 1x, the GPIO roles on
// gpio-sim -- with candump -L recording the bus and the receiver library rebuilding the
// region from that log. The reference is terrastatd's own offline replay of the same
// files on the virtual clock (the step functions `terrastat replay` runs; test/firmware
// holds the two equal): after the input ends, the live region equals the offline one
// cell for cell. Faults injected while running: inhibit asserted and released, vcan0 down
// and up, the lidar falling silent, SIGTERM; a stuck map task (its own run); a bad
// configuration (refused before anything opens). Figures print as `hil: name value unit`.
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
#include "test/vm/hil_rig.hpp"
#include "test/vm/vm_support.hpp"

using namespace terrastat;             // NOLINT(google-build-using-namespace)
using namespace terrastat::test::hil;  // NOLINT(google-build-using-namespace)
using terrastat::cancost::OutputState;
using terrastat::test::vm::monotonic_now_ns;

namespace {

constexpr TimeNs kCycleNs = 100 * kNsPerMs;  // [can_output] period_s
constexpr TimeNs kToggleNs = 50 * kNsPerMs;  // [gpio] heartbeat_toggle_s

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `first number before label` in the summary, or -1.
long long count_before(const std::string& text, const std::string& label) {
  const auto at = text.find(" " + label);
  if (at == std::string::npos) {
    return -1;
  }
  auto b = at;
  while (b > 0 && text[b - 1] >= '0' && text[b - 1] <= '9') {
    --b;
  }
  return b == at ? -1 : std::stoll(text.substr(b, at - b));
}

void set_link(const char* ifname, bool up) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  REQUIRE(fd >= 0);
  ifreq r{};
  std::strncpy(r.ifr_name, ifname, IFNAMSIZ - 1);
  REQUIRE(ioctl(fd, SIOCGIFFLAGS, &r) == 0);
  r.ifr_flags = static_cast<short>(up ? (r.ifr_flags | IFF_UP) : (r.ifr_flags & ~IFF_UP));
  REQUIRE(ioctl(fd, SIOCSIFFLAGS, &r) == 0);
  close(fd);
}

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

TimeNs percentile(std::vector<TimeNs> v, double q) {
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
long long monitor_misses(const std::string& summary) {
  const auto at = summary.find("\n  monitor ");
  if (at == std::string::npos) {
    return -1;
  }
  return count_before(summary.substr(at + 1, summary.find('\n', at + 1) - at - 1), "misses");
}

// Milestones on stdout (the VM console), for the budget.
void mark(const char* what) {
  static const TimeNs start = monotonic_now_ns();
  std::printf("hil: t+%.1f s %s\n", static_cast<double>(monotonic_now_ns() - start) * 1e-9, what);
  std::fflush(stdout);
}

std::vector<std::string> daemon_args(const std::string& cfg, const std::string& out) {
  return {TERRASTATD_PATH, "--config", cfg, "--out", out, "--no-progress"};
}

}  // namespace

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

TEST_CASE("HIL: live terrastatd on vcan0, UART, UDP and gpio-sim equals the offline replay",
          "[vm][hil]") {
  const std::string dir = scratch("live");
  const std::uint16_t dport = free_udp_port();
  std::uint16_t pport = free_udp_port();
  while (pport == dport) {
    pport = free_udp_port();
  }
  const std::string cfg = write_config(dir + "/hil.toml", dport, pport, kVmTaskSet);
  mark("live run");
  const bool two_cpus = harness_on_last_cpu();
  std::printf("hil: harness %s\n", two_cpus ? "on its own CPU" : "sharing the one CPU");
  // Timing claims hold only where the platform's own wake-up latency is below the tightest
  // deadline (the VM's monitor, 5 ms); under emulation on a loaded host it is not, and those
  // checks are reported as not decidable (as test/firmware/threaded_replay_test.cpp does).
  const TimeNs platform = platform_wakeup_latency_ns(500);
  const bool decidable = platform >= 0 && platform < 5 * kNsPerMs;
  std::printf("hil: platform_wakeup_latency_max %.2f ms (timing %s)\n",
              static_cast<double>(platform) * 1e-6, decidable ? "decidable" : "NOT decidable");

  REQUIRE(drive_input(kEstopIn, false));
  REQUIRE(drive_input(kPpsIn, false));
  Candump dump;
  const bool recording = dump.start(dir + "/bus.log");
  if (!recording) {
    WARN("no candump in this guest (can-utils come from the x86-64 host root): bus checks skipped");
  }
  Sampler lines;
  lines.start();
  Child d = spawn(daemon_args(cfg, dir + "/out"), dir + "/stdout.txt");
  ChildGuard guard{d.pid};
  std::string said;
  read_until(d.err, "init complete", 120.0, said);
  INFO(said);
  REQUIRE(said.find("init complete") != std::string::npos);
  mark("terrastatd initialised");
  const int irq_threads = raise_gpio_irq_threads(90);
  std::printf("hil: gpio irq threads raised to SCHED_FIFO 90: %d\n", irq_threads);

  // The drive: INS from t0, lidar from t0 + the INS lead, both at 1x on their data clocks.
  FeedTimes times = feed_times();
  const TimeNs t0 = monotonic_now_ns() + 200 * kNsPerMs;
  const TimeNs rt_minus_mono = realtime_ns() - monotonic_now_ns();
  std::atomic<bool> stop_ins{false};
  std::thread ins([&] { feed_ins(uart_device(), t0, stop_ins); });
  std::thread lidar([&] { feed_lidar(dport, pport, t0, times); });
  // PPS: a rising edge at each whole GPS second of the data's clock (as the INS's receiver
  // would put it out), 100 ms high.
  std::thread pps([&] {  // started below, before the main thread turns real-time
    const TimeNs first_s = (times.first_ins_gps / kNsPerS + 1) * kNsPerS;
    for (TimeNs s = first_s; s < times.last_ins_gps; s += kNsPerS) {
      const TimeNs edge = t0 + (s - times.first_ins_gps);
      while (monotonic_now_ns() < edge) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      (void)drive_input(kPpsIn, true);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      (void)drive_input(kPpsIn, false);
    }
  });
  // The main thread alone runs above terrastatd (SCHED_FIFO 90): it mostly sleeps, and its
  // stamps must sit next to the edges it makes (a starved thread stamped 64 s early here).
  // The feeders stay SCHED_OTHER: given the CPU terrastatd leaves, they stretch, which a
  // slow platform must survive.
  REQUIRE(harness_realtime());
  const NormalAtExit normal_at_exit;
  const auto at = [&](TimeNs since_lidar_ns) {
    return t0 + (times.first_pcap_gps - times.first_ins_gps) + since_lidar_ns;
  };
  const auto sleep_to = [](TimeNs mono) {
    while (monotonic_now_ns() < mono) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  // Fault 9: inhibit asserted 1.0 s into the lidar data, released 0.4 s later.
  sleep_to(at(1000 * kNsPerMs));
  // Stamped after the write returns: the edge is no later (a starved write took seconds).
  REQUIRE(drive_input(kEstopIn, true));
  const TimeNs inhibit_rt = realtime_ns();
  sleep_to(at(1250 * kNsPerMs));
  const bool ready_while_inhibited = read_output(kReadyOut);
  sleep_to(at(1400 * kNsPerMs));
  const TimeNs release_rt = realtime_ns();
  REQUIRE(drive_input(kEstopIn, false));
  // Fault 8: vcan0 down 1.9 s in, up 0.3 s later.
  sleep_to(at(1900 * kNsPerMs));
  set_link("vcan0", false);
  sleep_to(at(2200 * kNsPerMs));
  set_link("vcan0", true);
  const TimeNs up_rt = realtime_ns();
  // candump ends on "Network is down": a second one records from here.
  Candump dump2;
  if (recording) {
    dump.stop();
    CHECK(dump2.start(dir + "/bus2.log"));
  }
  lidar.join();  // fault 4 from here: the lidar falls silent, the INS runs 0.5 s longer
  const TimeNs lidar_end_rt = realtime_ns();
  ins.join();
  pps.join();
  mark("inputs ended");
  // Did the harness deliver the inputs at their real rate? On a platform too slow for it
  // they stretch, and what depends on the data's timing (validity, the final region, the
  // packet -> CAN latency) cannot be judged.
  const double stretch = static_cast<double>(monotonic_now_ns() - t0) /
                         static_cast<double>(times.last_ins_gps - times.first_ins_gps);
  // The output settles on the last scan and pose (lidar timeout 0.5 s, a few cycles).
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const TimeNs hb_window_end = monotonic_now_ns();
  // Fault 12: SIGTERM; clean exit within its second, the maps saved.
  const TimeNs term = monotonic_now_ns();
  kill(d.pid, SIGTERM);
  const int rc = wait_exit(d.pid, 20.0);
  const TimeNs exit_ns = monotonic_now_ns() - term;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  lines.join();
  dump2.stop();
  read_until(d.err, "\x01", 0.5, said);  // the rest of its stderr
  mark("terrastatd stopped");
  if (rc != 0) {
    std::printf("hil: terrastatd said:\n%s\n", said.c_str());
  }
  const std::string summary = slurp(dir + "/out/summary.txt");
  INFO(summary);
  CHECK(rc == 0);
  std::printf("hil: sigterm_to_exit %.1f ms\n", static_cast<double>(exit_ns) * 1e-6);
  CHECK(std::filesystem::exists(dir + "/out/terrain.tstat"));
  CHECK(std::filesystem::exists(dir + "/out/traversability.tstat"));

  // Zero allocations after init; the pipeline mapped the drive.
  CHECK(summary.find("  alloc:  0 heap allocations after init complete") != std::string::npos);
  const long long ingested = count_before(summary, "scans ingested");
  const long long no_pose = count_before(summary, "dropped without pose");
  const long long datagrams = count_before(summary, "data packets");
  // The drive's 2261 data packets (hil_drive); the equality below needs every one mapped.
  const bool lossless = datagrams == 2261 && no_pose == 0;
  // Timing is decidable where the platform wakes tasks in time (the probe before the run,
  // and the monitor, the highest task, missed nothing during it) and the inputs came at
  // their rate.
  const long long mon_misses = monitor_misses(summary);
  const bool real_rate = stretch < 1.25;
  const bool timing = decidable && mon_misses == 0 && real_rate;
  std::printf("hil: inputs stretch %.2fx of real time, monitor misses %lld: timing %s\n", stretch,
              mon_misses, timing ? "decidable" : "NOT decidable");
  if (timing) {
    CHECK(exit_ns < 2 * kNsPerS);  // 1 s on the ECU; the emulated guest is slower
  }

  std::printf("hil: scans_ingested %lld, dropped_without_pose %lld, data_packets %lld (%s)\n",
              ingested, no_pose, datagrams, lossless ? "nothing lost" : "inputs LOST");
  CHECK(ingested > 0);
  const long long misses = count_before(summary, "deadline misses,");
  std::printf("hil: deadline_misses %lld\n", misses);
  const std::string lat = "latency scan -> snapshot p50 ";
  if (const auto p = summary.find(lat); p != std::string::npos) {
    std::printf("hil: %s\n", summary.substr(p, summary.find('\n', p) - p).c_str());
  }
  // Fault 8 counted per cause: frames refused while the link was down, one link-down event.
  CHECK(count_before(summary, "link down,") > 0);
  CHECK(count_before(summary, "link-down events") >= 1);
  // PPS edges taken into the clock (none refused: each within a few ms of its second).
  // At real rate every edge sits within a few ms of its second; with the INS stretched the
  // mapping drifts off the edges' schedule and the clock rightly refuses some.
  CHECK(count_before(summary, "PPS edges") >= 2);
  std::printf("hil: pps edges taken %lld, rejected %lld\n", count_before(summary, "PPS edges"),
              count_before(summary, "PPS rejected"));
  if (real_rate) {
    CHECK(count_before(summary, "PPS rejected") == 0);
  }

  // Heartbeat: toggling at its rate while the tasks ran (the monitor toggles every 50 ms),
  // low and still once terrastatd stopped (outputs back to their safe state).
  const TimeNs hb_from = t0 + kNsPerS;
  const std::size_t toggles = lines.toggles(hb_from, hb_window_end);
  const double expected =
      static_cast<double>(hb_window_end - hb_from) / static_cast<double>(kToggleNs);
  std::printf("hil: heartbeat_toggles %zu of %.0f due, longest gap %.1f ms\n", toggles, expected,
              static_cast<double>(lines.longest_gap(hb_from, hb_window_end)) * 1e-6);
  if (timing) {
    CHECK(static_cast<double>(toggles) > 0.5 * expected);
  } else {
    WARN(
        "heartbeat rate not decidable here: the monitor withholds toggles after deadline "
        "misses, which this platform's wake-up latency causes");
  }
  CHECK_FALSE(read_output(kHeartbeatOut));
  CHECK(lines.toggles(term + kNsPerS, monotonic_now_ns()) == 0);
  // Map-valid: high while the output was valid, low while inhibited and after the stop.
  if (timing) {
    CHECK(
        std::any_of(lines.ready.begin(), lines.ready.end(), [](const auto& e) { return e.level; }));
  }
  CHECK_FALSE(ready_while_inhibited);
  CHECK_FALSE(read_output(kReadyOut));

  if (!recording) {
    return;
  }
  const BusLog bus = read_bus_log({dump.path, dump2.path});
  CHECK(bus.counters.crc_errors == 0);
  // A sample for the bus-load bound and the latency percentiles below. How many snapshots
  // the bus carries depends on how fast the emulated guest runs the pipeline (10-40 seen on
  // a loaded 2-core host without KVM); fewer than 5 means the live run itself failed.
  REQUIRE(bus.commits.size() >= 5);
  // Inhibit within one CAN cycle: the first status frame after the edge that could see it
  // (the monitor reads the edge within 1 ms, the next cost job sends the status first) says
  // inhibited; no cell frame goes out until the release; valid again after it.
  TimeNs first_inhibited = -1;
  TimeNs first_valid_after = -1;
  for (const StatusSeen& s : bus.status) {
    if (first_inhibited < 0 && s.realtime_ns >= inhibit_rt &&
        s.info.state == OutputState::inhibited) {
      first_inhibited = s.realtime_ns;
    }
    if (first_valid_after < 0 && s.realtime_ns >= release_rt &&
        s.info.state == OutputState::valid) {
      first_valid_after = s.realtime_ns;
    }
  }
  REQUIRE(first_inhibited > 0);
  const TimeNs inhibit_latency = first_inhibited - inhibit_rt;
  // Counted in cycles (independent of the platform's speed): the status frames sent after
  // the edge; the first may have been planned before the monitor read the edge, the second
  // must say inhibited.
  const auto status_after = [&](TimeNs from, TimeNs until) {
    return std::count_if(bus.status.begin(), bus.status.end(), [&](const StatusSeen& x) {
      return x.realtime_ns > from && x.realtime_ns < until;
    });
  };
  const auto frames_before_inhibited = status_after(inhibit_rt, first_inhibited);
  std::printf("hil: inhibit_to_status %.1f ms, %ld status frames before it (cycle %.0f ms)\n",
              static_cast<double>(inhibit_latency) * 1e-6,
              static_cast<long>(frames_before_inhibited), static_cast<double>(kCycleNs) * 1e-6);
  CHECK(frames_before_inhibited <= 1);
  if (timing) {
    // One cycle plus the monitor's period (5 ms here).
    CHECK(inhibit_latency <= kCycleNs + 5 * kNsPerMs);
  }
  const auto cells_between =
      std::count_if(bus.cell_frames.begin(), bus.cell_frames.end(),
                    [&](TimeNs t) { return t > first_inhibited && t < release_rt; });
  CHECK(cells_between == 0);
  if (timing) {
    CHECK(first_valid_after > 0);
    CHECK(first_valid_after - release_rt <= 2 * kCycleNs + 5 * kNsPerMs);
  }
  // Link down and up: the status after it reports the recovery and counts the event.
  const auto recovered = std::find_if(
      bus.status.begin(), bus.status.end(),
      [&](const StatusSeen& s) { return s.realtime_ns > up_rt && s.info.link_down_count >= 1; });
  CHECK(recovered != bus.status.end());
  // Fault 4, lidar silent: once the lidar timeout (0.5 s) and a cycle have passed, the status
  // says LidarStale and never valid -- the last cells are not sent as fresh.
  // (The status frames after it are counted from the cycle after the timeout's.)
  const TimeNs stale_from = lidar_end_rt + 500 * kNsPerMs + 2 * kCycleNs;
  std::size_t after = 0;
  for (const StatusSeen& s : bus.status) {
    if (s.realtime_ns > stale_from) {
      ++after;
      CHECK(s.info.state != OutputState::valid);
      CHECK((s.info.reasons & cancost::kReasonLidarStale) != 0);
    }
  }
  CHECK(after > 3);
  // Bus load within budget: every cycle's frames, counted at worst-case stuffing, within
  // budget_fraction x period = 40 ms; the mean over the run.
  std::int64_t worst_cycle = 0;
  for (const CommitSeen& c : bus.commits) {
    worst_cycle = std::max(worst_cycle, c.cycle_worst_ns);
  }
  const TimeNs span = bus.frames.back().realtime_ns - bus.frames.front().realtime_ns;
  std::printf("hil: bus_load_mean %.2f %% (worst-case bits), worst_cycle %.2f ms of 40 ms budget\n",
              100.0 * static_cast<double>(bus.worst_ns_total) / static_cast<double>(span),
              static_cast<double>(worst_cycle) * 1e-6);
  CHECK(worst_cycle <= 40 * kNsPerMs);
  // Latency lidar packet -> CAN: a commit on the bus closes a snapshot whose watermark W is
  // its header timestamp; the packet stamped W left the replayer at lidar_start + (W - first
  // packet time) on the guest's clock. Commits while data flowed only.
  std::vector<TimeNs> lat_ns;
  for (const CommitSeen& c : bus.commits) {
    if (c.realtime_ns > lidar_end_rt) {
      break;
    }
    // The full watermark from its low 32 bits (ms), near the data's span.
    const std::uint64_t first_ms = static_cast<std::uint64_t>(times.first_pcap_gps / kNsPerMs);
    std::uint64_t w_ms = (first_ms & ~0xFFFFFFFFULL) | c.header.timestamp_ms;
    if (w_ms + 0x80000000ULL < first_ms) {
      w_ms += 0x100000000ULL;
    }
    const TimeNs sent =
        times.lidar_start_realtime + (static_cast<TimeNs>(w_ms) * kNsPerMs - times.first_pcap_gps);
    if (static_cast<TimeNs>(w_ms) * kNsPerMs >= times.first_pcap_gps) {
      lat_ns.push_back(c.realtime_ns - sent);
    }
  }
  std::printf("hil: latency_packet_to_can_commit p50 %.1f ms p99 %.1f ms (%zu commits)%s\n",
              static_cast<double>(percentile(lat_ns, 0.5)) * 1e-6,
              static_cast<double>(percentile(lat_ns, 0.99)) * 1e-6, lat_ns.size(),
              real_rate ? "" : " -- inputs not at real rate: not a latency");
  (void)rt_minus_mono;

  // The reference: terrastatd's offline replay of the same files on the virtual clock, its
  // candump log decoded the same way. After the input ended, the region on the bus is the
  // offline run's last region, cell for cell, at the same placement.
  const std::string off = dir + "/offline";
  mark("offline replay");
  Child r = spawn({TERRASTATD_PATH, "--replay", drive().pcap, "--ins", drive().ins, "--config", cfg,
                   "--virtual-clock", "--out", off, "--no-progress"});
  std::string rsaid;
  read_until(r.err, "\x01", 300.0, rsaid);
  INFO(rsaid);
  REQUIRE(wait_exit(r.pid, 60.0) == 0);
  mark("offline replay done");
  const BusLog ref = read_bus_log({off + "/cost.candump"});
  REQUIRE_FALSE(ref.commits.empty());
  const CommitSeen& want = ref.commits.back();
  const CommitSeen& got = bus.commits.back();
  CHECK(got.header.nx == want.header.nx);
  CHECK(got.header.ny == want.header.ny);
  REQUIRE(got.codes.size() == want.codes.size());
  const bool same_place = got.header.origin_x_cm == want.header.origin_x_cm &&
                          got.header.origin_y_cm == want.header.origin_y_cm &&
                          got.header.heading_raw == want.header.heading_raw;
  std::size_t differ = 0;
  std::size_t known = 0;
  for (std::size_t k = 0; k < got.codes.size(); ++k) {
    differ += got.codes[k] != want.codes[k] ? 1U : 0U;
    known += want.codes[k] != 15 ? 1U : 0U;
  }
  std::printf("hil: final_region %zu cells, %zu known, %zu differ from the offline replay\n",
              got.codes.size(), known, differ);
  if (lossless && real_rate) {
    CHECK(known > 100);  // the comparison covers mapped cells, not an empty region
  }
  std::printf("hil: final_region placement %s the offline one\n",
              same_place ? "equals" : "DIFFERS from");
  if (lossless && real_rate) {
    CHECK(same_place);
    CHECK(differ == 0);
  } else {
    WARN(
        "the live run lost inputs on this platform (see the hil: lines): the region is "
        "compared, not asserted equal");
  }
  close(d.err);
  close(r.err);
}

TEST_CASE("HIL fault 10: a stuck map task stops the heartbeat; it resumes after", "[vm][hil]") {
  mark("stuck task");
  const std::string dir = scratch("stuck");
  const std::uint16_t dport = free_udp_port();
  const std::uint16_t pport = static_cast<std::uint16_t>(dport == 65535 ? 1024 : dport + 1);
  const std::string cfg = write_config(dir + "/hil.toml", dport, pport, kVmTaskSet);
  const TimeNs platform = platform_wakeup_latency_ns(500);
  const bool decidable = platform >= 0 && platform < 5 * kNsPerMs;
  Sampler lines;
  lines.start();
  // Map job 75 (1.5 s after start at the VM's 20 ms) busy-runs 0.8 s: a stuck task.
  std::vector<std::string> args = daemon_args(cfg, dir + "/out");
  args.insert(args.end(), {"--inject-map-stall", "75:0.8"});
  Child d = spawn(args);
  ChildGuard guard{d.pid};
  std::string said;
  read_until(d.err, "init complete", 120.0, said);
  REQUIRE(said.find("init complete") != std::string::npos);
  const TimeNs start = monotonic_now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(4000));
  kill(d.pid, SIGTERM);
  const int rc = wait_exit(d.pid, 20.0);
  lines.join();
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
