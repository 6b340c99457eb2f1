// HIL: the live run against the offline replay (docs/hil.md; the suite is described in
// vm_hil_test.cpp): inhibit asserted and released, vcan0 down and up, the lidar falling
// silent, SIGTERM; global maps and the final region equal to the offline run when nothing
// was lost.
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

namespace {

constexpr TimeNs kCycleNs = 100 * kNsPerMs;  // [can_output] period_s
constexpr TimeNs kToggleNs = 50 * kNsPerMs;  // [gpio] heartbeat_toggle_s

}  // namespace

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
  const TimeNs platform = platform_wakeup_latency_ns(500);  // before the run, idle
  std::printf("hil: platform_wakeup_latency_max %.2f ms before the run\n",
              static_cast<double>(platform) * 1e-6);
  // Two kinds of check (docs/hil.md). Behaviour -- reason codes, counters, the order of the
  // map-valid line and the status frames, no cells while inhibited, no stale cells as
  // fresh, recovery -- must hold on any platform: each fault is held until the test has
  // seen terrastatd act on it (counted in its own frames or jobs, bounded only by a
  // generous timeout), never for a fixed time. Timing -- within one CAN cycle, the
  // heartbeat's rate, exit within 2 s -- is asserted only where the platform can decide
  // it: PlatformProbe measures the platform's own wake-up latency during the run, above
  // every task, and a figure over half the tightest deadline (the VM's monitor, 5 ms), a
  // monitor miss or inputs stretched past 1.25x make those checks undecidable (printed,
  // not passed, not failed), as test/firmware/threaded_replay_test.cpp does.
  constexpr double kActWithin_s = 20.0;  // a fault not acted on in 20 s of jobs: a failure
  PlatformProbe probe;
  const RmemMaxRaised rmem;  // the equality needs every datagram

  REQUIRE(drive_input(kEstopIn, false));
  REQUIRE(drive_input(kPpsIn, false));
  Candump dump;
  REQUIRE(dump.start(dir + "/bus.log"));  // terrastat can-record, in either guest
  BusWatch watch;
  REQUIRE(watch.start());
  Sampler lines;
  lines.start();
  std::string said;
  Child d = start_daemon(daemon_args(cfg, dir + "/out"), said, dir + "/stdout.txt");
  ChildGuard guard{d.pid};
  INFO(said);
  mark("terrastatd initialised");
  const int irq_threads = raise_gpio_irq_threads(90);
  std::printf("hil: gpio irq threads raised to SCHED_FIFO 90: %d\n", irq_threads);

  // The drive: INS from t0, lidar from t0 + the INS lead, both at 1x on their data clocks.
  FeedTimes times = feed_times();
  const TimeNs t0 = monotonic_now_ns() + 200 * kNsPerMs;
  std::atomic<bool> stop_ins{false};
  std::thread ins([&] { feed_ins(ins_line().feeder_end, t0, stop_ins); });
  std::thread lidar([&] { feed_lidar(dport, pport, t0, times); });
  // PPS: a rising edge at each whole GPS second of the data's clock (as the INS's receiver
  // would put it out), 100 ms high.
  std::atomic<int> pps_sent{0};
  std::thread pps([&] {  // started below, before the main thread turns real-time
    const TimeNs first_s = (times.first_ins_gps / kNsPerS + 1) * kNsPerS;
    for (TimeNs s = first_s; s < times.last_ins_gps; s += kNsPerS) {
      const TimeNs edge = t0 + (s - times.first_ins_gps);
      while (monotonic_now_ns() < edge) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      (void)drive_input(kPpsIn, true);
      ++pps_sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      (void)drive_input(kPpsIn, false);
    }
  });
  // The main thread alone runs above terrastatd (SCHED_FIFO 90): it mostly sleeps, and its
  // stamps must sit next to the edges it makes (a starved thread stamped 64 s early here).
  // The feeders stay SCHED_OTHER: given the CPU terrastatd leaves, they stretch, which a
  // slow platform must survive.
  const JoinAtExit join_at_exit{stop_ins, {&ins, &lidar, &pps}};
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
  const auto state_is = [](OutputState st) {
    return [st](const LiveStatus& s) { return s.info.state == st; };
  };
  // Fault 9: inhibit asserted 1.0 s into the lidar data, held until the bus has said
  // inhibited and three more status frames went out, then released.
  sleep_to(at(1000 * kNsPerMs));
  const std::size_t before_inhibit = watch.count();
  // Stamped after the write returns: the edge is no later (a starved write took seconds).
  REQUIRE(drive_input(kEstopIn, true));
  const TimeNs inhibit_rt = realtime_ns();
  const long first_inh =
      watch.wait_for(before_inhibit, state_is(OutputState::inhibited), kActWithin_s);
  mark(first_inh >= 0 ? "inhibited on the bus" : "inhibit NOT seen on the bus");
  REQUIRE(first_inh >= 0);  // the inhibit reached the bus
  (void)watch.wait_for(
      static_cast<std::size_t>(first_inh) + 3, [](const LiveStatus&) { return true; },
      kActWithin_s);
  const TimeNs release_mono = monotonic_now_ns();
  const TimeNs release_rt = realtime_ns();
  REQUIRE(drive_input(kEstopIn, false));
  const long released = watch.wait_for(
      static_cast<std::size_t>(first_inh),
      [&](const LiveStatus& s) {
        return s.mono_ns > release_mono && s.info.state != OutputState::inhibited;
      },
      kActWithin_s);
  mark("inhibit released");
  CHECK(released >= 0);  // recovery: the output leaves `inhibited` after the release
  // Fault 8: vcan0 down from 1.9 s in (or now, if the inhibit took longer), held until the
  // cost task has finished two jobs (its thread's voluntary switches: one per job that
  // sleeps to its next release), so at least one whole job sent into the down link.
  sleep_to(at(1900 * kNsPerMs));
  const long long sw_down = thread_switches(d.pid, "cost_tx");
  set_link("vcan0", false);
  const TimeNs down_mono = monotonic_now_ns();
  long long sw_now = sw_down;
  while (sw_down >= 0 && sw_now < sw_down + 2 &&
         monotonic_now_ns() < down_mono + static_cast<TimeNs>(kActWithin_s * 1e9)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    sw_now = thread_switches(d.pid, "cost_tx");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // at least 0.05 s down
  const bool cost_ran_while_down = sw_down >= 0 && sw_now >= sw_down + 2;
  const TimeNs down_ns = monotonic_now_ns() - down_mono;
  set_link("vcan0", true);
  const TimeNs up_mono = monotonic_now_ns();
  mark("vcan0 up");
  std::printf("hil: vcan0 down %.0f ms, cost jobs while down %lld\n",
              static_cast<double>(down_ns) * 1e-6, sw_now - sw_down);
  long recovered = -1;
  if (cost_ran_while_down) {
    recovered = watch.wait_for(
        0,
        [&](const LiveStatus& s) {
          return s.mono_ns > up_mono && s.info.link_down_count >= 1 &&
                 (s.info.reasons & cancost::kReasonLinkDownRecovered) != 0;
        },
        kActWithin_s);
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
  // Fault 4: the output settles on LidarStale (the lidar timeout, 0.5 s of data time), then
  // 20 more frames: two refresh periods (1 s each), so the final map's region completes on
  // the bus (a 0.4 budget sends a changed region over more than one cycle) for the
  // comparison with the offline run.
  const std::size_t at_end = watch.count();
  const long lidar_stale = watch.wait_for(
      at_end,
      [](const LiveStatus& s) { return (s.info.reasons & cancost::kReasonLidarStale) != 0; },
      kActWithin_s);
  if (lidar_stale >= 0) {
    (void)watch.wait_for(
        static_cast<std::size_t>(lidar_stale) + 20, [](const LiveStatus&) { return true; },
        kActWithin_s);
  }
  const std::size_t before_term = watch.count();
  mark(lidar_stale >= 0 ? "LidarStale on the bus" : "LidarStale NOT seen");
  const TimeNs hb_window_end = monotonic_now_ns();
  // Fault 12: SIGTERM; clean exit, the maps saved.
  const TimeNs term = monotonic_now_ns();
  kill(d.pid, SIGTERM);
  const int rc = wait_exit(d.pid, 60.0);
  const TimeNs exit_ns = monotonic_now_ns() - term;
  // After the exit the outputs stay in their safe state: sampled for 0.3 s, never high.
  bool high_after_exit = false;
  for (int i = 0; i < 30; ++i) {
    high_after_exit = high_after_exit || read_output(kHeartbeatOut) || read_output(kReadyOut);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  lines.join();
  watch.stop();
  dump.stop();
  const TimeNs platform_run = probe.finish();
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
  CHECK_FALSE(high_after_exit);

  // Zero allocations after init; the pipeline mapped the drive.
  CHECK(summary.find("  alloc:  0 heap allocations after init complete") != std::string::npos);
  const long long ingested = count_before(summary, "scans ingested");
  const long long no_pose = count_before(summary, "dropped without pose");
  const long long datagrams = count_before(summary, "data packets");
  // The drive's 2261 data packets (hil_drive); the equality below needs every one mapped.
  // ... and every INS message became a pose, no scan or pose refused by a full ring, no
  // packet lost for want of a scan buffer (a map task far behind).
  const long long poses = count_before(summary, "poses accepted");
  const bool lossless =
      datagrams == 2261 && no_pose == 0 && poses == static_cast<long long>(drive_ins_frames()) &&
      count_after(summary, "refused scans") == 0 && count_after(summary, "scans 0, poses") == 0 &&
      count_before(summary, "with the scan ring full") == 0 &&
      count_before(summary, "packets with no free scan buffer") == 0;
  const long long mon_misses = monitor_misses(summary);
  const bool real_rate = stretch < 1.25;
  const TimeNs tightest = 5 * kNsPerMs;  // the VM's monitor period (kVmTaskSet)
  const bool timing = platform >= 0 && platform_run >= 0 && platform_run < tightest / 2 &&
                      mon_misses == 0 && real_rate;
  std::printf(
      "hil: platform_latency_during_run %.2f ms (half the tightest deadline %.1f ms), inputs "
      "stretch %.2fx, monitor misses %lld: timing %s\n",
      static_cast<double>(platform_run) * 1e-6, static_cast<double>(tightest) * 0.5e-6, stretch,
      mon_misses, timing ? "decidable" : "NOT decidable");
  if (timing) {
    CHECK(exit_ns < 2 * kNsPerS);  // 1 s on the ECU; the emulated guest is slower
  }

  std::printf("hil: scans_ingested %lld, dropped_without_pose %lld, data_packets %lld (%s)\n",
              ingested, no_pose, datagrams, lossless ? "nothing lost" : "inputs LOST");
  CHECK(ingested > 0);
  const long long misses = count_before(summary, "deadline misses,");
  std::printf("hil: deadline_misses %lld\n", misses);
  for (const char* what : {"serial: ", "ins framing: ", "ins:    "}) {  // the INS path's counts
    if (const auto p = summary.find(what); p != std::string::npos) {
      std::printf("hil: %s\n", summary.substr(p, summary.find('\n', p) - p).c_str());
    }
  }
  const std::string lat = "latency scan -> snapshot p50 ";
  if (const auto p = summary.find(lat); p != std::string::npos) {
    std::printf("hil: %s\n", summary.substr(p, summary.find('\n', p) - p).c_str());
  }
  // Fault 8 counted per cause: frames refused while the link was down, one link-down
  // event, the recovery on a status frame. Decidable once a cost job ran while it was down.
  if (cost_ran_while_down) {
    CHECK(count_before(summary, "link down,") > 0);
    CHECK(count_before(summary, "link-down events") >= 1);
    CHECK(recovered >= 0);
  } else {
    WARN("no cost job ran in " << kActWithin_s
                               << " s with vcan0 down: the link-down count is not decidable");
  }
  // PPS: every edge reached the clock, counted taken or rejected; none refused at real rate
  // (with the INS stretched the mapping drifts off the edges' schedule and the clock rightly
  // refuses some).
  const long long pps_taken = count_before(summary, "PPS edges");
  const long long pps_rejected = count_before(summary, "PPS rejected");
  std::printf("hil: pps edges sent %d, taken %lld, rejected %lld\n", pps_sent.load(), pps_taken,
              pps_rejected);
  CHECK(pps_taken + pps_rejected >= 2);
  if (timing) {
    CHECK(pps_rejected == 0);
  }

  // Heartbeat: toggling at its rate while the tasks ran (timing only: the monitor rightly
  // withholds toggles after misses, which a slow platform causes).
  const TimeNs hb_from = t0 + kNsPerS;
  const std::size_t toggles = lines.toggles(hb_from, hb_window_end);
  const double expected =
      static_cast<double>(hb_window_end - hb_from) / static_cast<double>(kToggleNs);
  std::printf("hil: heartbeat_toggles %zu of %.0f due, longest gap %.1f ms\n", toggles, expected,
              static_cast<double>(lines.longest_gap(hb_from, hb_window_end)) * 1e-6);
  if (timing) {
    CHECK(static_cast<double>(toggles) > 0.5 * expected);
  }

  // The live status frames: the map-valid line against them (an order, on any platform).
  const std::vector<LiveStatus> st = watch.seen();
  std::size_t inhibited_reads = 0;
  std::size_t valid_reads = 0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    // Inhibited (the operator's line or the shutdown): the firmware dropped map-valid before
    // it sent the frame, and nothing can raise it while the test still holds the inhibit
    // (or terrastatd stops), so a read after the frame must see it low.
    const bool held = (static_cast<long>(i) >= first_inh && st[i].read_done_ns < release_mono) ||
                      i >= before_term;
    if (st[i].info.state == OutputState::inhibited && held) {
      ++inhibited_reads;
      CHECK_FALSE(st[i].ready_after);
    }
    // Valid: frames i-1, i and i+1 valid and the read done before i+1 was sent (its kernel
    // stamp): the line rose after frame i-1 and no job since could have dropped it.
    if (i > 0 && i + 1 < st.size() && st[i - 1].info.state == OutputState::valid &&
        st[i].info.state == OutputState::valid && st[i + 1].info.state == OutputState::valid &&
        st[i + 1].kernel_rt_ns > st[i].read_done_rt_ns) {
      ++valid_reads;
      CHECK(st[i].ready_after);
    }
  }
  std::printf("hil: map-valid read after %zu inhibited and %zu valid status frames\n",
              inhibited_reads, valid_reads);
  CHECK(inhibited_reads >= 3);  // the negative control's ground: the reads were made
  // Fault 4: once LidarStale is on the bus, no frame says valid again (no new scan can make
  // the last cells fresh), every one carries LidarStale, until the shutdown.
  REQUIRE(lidar_stale >= 0);
  for (std::size_t i = static_cast<std::size_t>(lidar_stale); i < before_term; ++i) {
    CHECK(st[i].info.state != OutputState::valid);
    CHECK((st[i].info.reasons & cancost::kReasonLidarStale) != 0);
  }
  CHECK(before_term - static_cast<std::size_t>(lidar_stale) >= 3);

  const BusLog bus = read_bus_log({dump.path});
  CHECK(bus.counters.crc_errors == 0);
  // Snapshots on the bus: how many depends on how fast the emulated guest runs the pipeline
  // (a sample for the bus-load bound and the latency figures); at least one.
  std::printf("hil: commits on the bus %zu\n", bus.commits.size());
  REQUIRE(!bus.commits.empty());
  // Inhibit: no cell frame between the first inhibited status and the release (cells follow
  // their own cycle's status frame; an inhibited cycle has none); timing: within one cycle.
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
  const auto frames_before_inhibited =
      std::count_if(bus.status.begin(), bus.status.end(), [&](const StatusSeen& x) {
        return x.realtime_ns > inhibit_rt && x.realtime_ns < first_inhibited;
      });
  std::printf("hil: inhibit_to_status %.1f ms, %ld status frames before it (cycle %.0f ms)\n",
              static_cast<double>(inhibit_latency) * 1e-6,
              static_cast<long>(frames_before_inhibited), static_cast<double>(kCycleNs) * 1e-6);
  const auto cells_between =
      std::count_if(bus.cell_frames.begin(), bus.cell_frames.end(),
                    [&](TimeNs t) { return t > first_inhibited && t < release_rt; });
  CHECK(cells_between == 0);
  if (timing) {
    // The first status frame after the edge may have been planned before the monitor read
    // it; the second must say inhibited, within one cycle plus the monitor's period.
    CHECK(frames_before_inhibited <= 1);
    CHECK(inhibit_latency <= kCycleNs + 5 * kNsPerMs);
    CHECK(first_valid_after > 0);
    CHECK(first_valid_after - release_rt <= 2 * kCycleNs + 5 * kNsPerMs);
  }
  // Bus load within budget: every cycle's frames, counted at worst-case stuffing, within
  // budget_fraction x period = 40 ms (the encoder plans to it: any platform); the mean.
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

  // The reference: terrastatd's offline replay of the same files on the virtual clock, its
  // candump log decoded the same way. After the input ended, the region on the bus is the
  // offline run's last region, cell for cell, at the same placement.
  const std::string off = dir + "/offline";
  mark("offline replay");
  // The reference's bus carries every snapshot whole: CAN FD (64-byte frames at 2 Mbit/s:
  // the 75 x 50 region in ~10 ms of bus time), the whole cycle as its budget and a cycle
  // at the map task's period (20 ms), so each region it sends is complete and every map job's
  // snapshot is sent. The live bus (classic, 0.4, 100 ms) completes a region only when a
  // snapshot stays for enough cycles. The CAN output moves no map cell; the regions decode
  // to the same cells in either layout.
  std::string off_cfg = slurp(cfg);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"fd = false ", "fd = true "},
           {"budget_fraction = 0.4", "budget_fraction = 1.0"},
           {"period_s = 0.1               # one snapshot cycle", "period_s = 0.02"},
           {"[tasks.cost_tx]\ncpu = 0\n", "[tasks.cost_tx]\ncpu = 0\nperiod_s = 0.02\n"}}) {
    REQUIRE(off_cfg.find(from) != std::string::npos);
    off_cfg.replace(off_cfg.find(from), from.size(), to);
  }
  std::ofstream(dir + "/offline.toml") << off_cfg;
  Child r = spawn({TERRASTATD_PATH, "--replay", drive().pcap, "--ins", drive().ins, "--config",
                   dir + "/offline.toml", "--virtual-clock", "--out", off, "--no-progress"});
  std::string rsaid;
  read_until(r.err, "\x01", 300.0, rsaid);
  INFO(rsaid);
  REQUIRE(wait_exit(r.pid, 60.0) == 0);
  mark("offline replay done");
  const BusLog ref = read_bus_log({off + "/cost.candump"}, 0x600, true);
  REQUIRE_FALSE(ref.commits.empty());
  // Every region the live bus completed (a commit with no block lagging the map) must be one
  // the offline replay completed too, cell for cell at the same placement, and in the same
  // order: the live run ingests the same scans with the same poses (event time), only later
  // (the cost task's cycle, and on a stretched platform the inputs' arrival). Which of the
  // regions each run sent depends on when its cost jobs ran, so the check is membership and
  // order, not index or watermark (the live watermark is the host's GPS time, the replay's
  // the data's), nor the vehicle position (the newest pose when the map job ran).
  const auto complete = [](const CommitSeen& c) { return c.header.pending_blocks == 0; };
  const auto same_region = [](const CommitSeen& a, const CommitSeen& b) {
    return a.header.origin_x_cm == b.header.origin_x_cm &&
           a.header.origin_y_cm == b.header.origin_y_cm &&
           a.header.heading_raw == b.header.heading_raw && a.header.nx == b.header.nx &&
           a.header.ny == b.header.ny && a.header.resolution_mm == b.header.resolution_mm &&
           a.codes == b.codes;
  };
  const auto known_cells = [](const CommitSeen& c) {
    return static_cast<std::size_t>(
        std::count_if(c.codes.begin(), c.codes.end(), [](std::uint8_t v) { return v != 15; }));
  };
  // Regions with no mapped cell carry nothing to compare (their placement follows the
  // first pose, which the live run may not have had yet): counted, not compared.
  std::size_t live_complete = 0;
  std::size_t with_cells = 0;
  std::size_t matched = 0;
  std::size_t out_of_order = 0;
  std::size_t most_known = 0;
  std::size_t cursor = 0;  // the offline region the previous live one equalled
  const CommitSeen* last_live = nullptr;
  for (const CommitSeen& c : bus.commits) {
    if (!complete(c)) {
      continue;
    }
    ++live_complete;
    const std::size_t known = known_cells(c);
    if (known == 0) {
      continue;
    }
    ++with_cells;
    last_live = &c;
    const auto equal = [&](const CommitSeen& o) { return complete(o) && same_region(o, c); };
    const auto hit = std::find_if(ref.commits.begin() + static_cast<std::ptrdiff_t>(cursor),
                                  ref.commits.end(), equal);
    if (hit != ref.commits.end()) {
      ++matched;
      cursor = static_cast<std::size_t>(hit - ref.commits.begin());
      most_known = std::max(most_known, known);
    } else if (std::any_of(ref.commits.begin(), ref.commits.end(), equal)) {
      ++out_of_order;
    } else {
      std::size_t fewest = SIZE_MAX;
      for (const CommitSeen& o : ref.commits) {
        if (complete(o) && o.codes.size() == c.codes.size()) {
          std::size_t n = 0;
          for (std::size_t k = 0; k < c.codes.size(); ++k) {
            n += o.codes[k] != c.codes[k] ? 1U : 0U;
          }
          fewest = std::min(fewest, n);
        }
      }
      std::printf(
          "hil: a live region (%zu known cells) equals no offline region: the closest "
          "differs in %zu cells\n",
          known, fewest);
    }
  }
  // The offline run's last complete region with mapped cells: the map after every scan.
  const auto final_off = std::find_if(ref.commits.rbegin(), ref.commits.rend(), [&](const auto& o) {
    return complete(o) && known_cells(o) > 0;
  });
  const bool final_equal = last_live != nullptr && final_off != ref.commits.rend() &&
                           same_region(*last_live, *final_off);
  std::printf(
      "hil: live regions: %zu of %zu commits complete, %zu with mapped cells, %zu of them equal "
      "an offline region in order (up to %zu known cells), %zu out of order; the last equals "
      "the offline run's final region: %s; offline %zu commits, %lld scans ingested (live "
      "%lld)\n",
      live_complete, bus.commits.size(), with_cells, matched, most_known, out_of_order,
      final_equal ? "yes" : "no", ref.commits.size(),
      count_before(slurp(off + "/summary.txt"), "scans ingested"), ingested);
  // Asserted: the final region. Before the inputs end a region is placed at the vehicle's
  // newest pose when its map job ran, which depends on when the INS arrived against that
  // job (timing), so an intermediate live region may be one the offline run never had
  // (seen in the slower arm64 guest: 14 of 15, the odd one 227 cells off): printed. Once
  // the inputs ended and the last pose arrived, the map and its placement are the inputs'
  // alone.
  if (lossless) {
    CHECK(with_cells > 0);  // the final region completes in the 2 s waited above
    CHECK(final_equal);
  } else {
    WARN(
        "the live run lost inputs on this platform (see the hil: lines): its regions are "
        "compared, not asserted equal");
  }
  // The global maps at the end hold every scan either run ingested: byte for byte the same
  // when the live run lost nothing (test/firmware/live_test.cpp asserts the same on the
  // host's pty and loopback; here through the guest's 8250s, kernel UDP and SocketCAN).
  for (const char* map : {"/terrain.tstat", "/traversability.tstat"}) {
    const bool same = slurp(dir + "/out" + map) == slurp(off + map);
    std::printf("hil: global map %s %s the offline replay's\n", map + 1,
                same ? "equals" : "DIFFERS from");
    if (lossless) {
      CHECK(same);
    }
  }
  close(d.err);
  close(r.err);
}
