// HIL: the live run against the offline replay (docs/hil.md; the suite is described in
// vm_hil_test.cpp): inhibit asserted and released, vcan0 down and up, the lidar falling
// silent, SIGTERM; global maps and the final region equal to the offline run when nothing
// was lost. The rig is set up and the inputs fed here; each fault and each group of checks
// is a function of hil_live_phases.hpp (hil_live_faults.cpp, hil_live_checks.cpp,
// hil_live_offline.cpp).
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "pipeline/clock_domains.hpp"
#include "test/vm/hil_helpers.hpp"
#include "test/vm/hil_live_phases.hpp"
#include "test/vm/hil_rig.hpp"
#include "test/vm/vm_support.hpp"

using namespace terrastat;             // NOLINT(google-build-using-namespace)
using namespace terrastat::test::hil;  // NOLINT(google-build-using-namespace)
using terrastat::test::vm::monotonic_now_ns;
namespace live = terrastat::test::hil::live;

TEST_CASE("HIL: live terrastatd on vcan0, UART, UDP and gpio-sim equals the offline replay",
          "[vm][hil]") {
  const std::string dir = scratch("live");
  const auto ports = free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t dport = ports[0];
  const std::uint16_t pport = ports[1];
  const std::string cfg = write_config(dir + "/hil.toml", dport, pport, kVmTaskSet);
  mark("live run");
  const bool two_cpus = harness_on_last_cpu();
  std::printf("hil: harness %s\n", two_cpus ? "on its own CPU" : "sharing the one CPU");
  const TimeNs platform = platform_wakeup_latency_ns(500);  // before the run, idle
  std::printf("hil: platform_wakeup_latency_max %.2f ms before the run\n",
              static_cast<double>(platform) * 1e-6);
  // Behaviour and timing checks (hil_live_phases.hpp): PlatformProbe measures the platform's
  // own wake-up latency during the run, above every task, and a figure over half the
  // tightest deadline (the VM's monitor, 5 ms), a monitor miss or inputs stretched past
  // 1.25x make the timing checks undecidable (printed, not passed, not failed), as
  // test/firmware/threaded_replay_test.cpp does.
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
  live::DriveClock clock{feed_times(), monotonic_now_ns() + 200 * kNsPerMs};
  FeedTimes& times = clock.times;
  const TimeNs t0 = clock.t0;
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
  // Fault 9: inhibit; fault 8: vcan0 down (hil_live_faults.cpp).
  const live::InhibitSeen inhibit = live::fault_inhibit(watch, clock);
  const live::LinkDownSeen link = live::fault_link_down(d.pid, watch, clock);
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
  // Fault 4: LidarStale; fault 12: SIGTERM.
  const live::StopSeen stop = live::lidar_silent_then_sigterm(d.pid, watch);
  lines.join();
  watch.stop();
  dump.stop();
  const TimeNs platform_run = probe.finish();
  read_until(d.err, "\x01", 0.5, said);  // the rest of its stderr
  mark("terrastatd stopped");
  if (stop.rc != 0) {
    std::printf("hil: terrastatd said:\n%s\n", said.c_str());
  }
  const std::string summary = slurp(dir + "/out/summary.txt");
  INFO(summary);
  CHECK(stop.rc == 0);
  std::printf("hil: sigterm_to_exit %.1f ms\n", static_cast<double>(stop.exit_ns) * 1e-6);
  CHECK(std::filesystem::exists(dir + "/out/terrain.tstat"));
  CHECK(std::filesystem::exists(dir + "/out/traversability.tstat"));
  CHECK_FALSE(stop.high_after_exit);

  // What terrastatd did (hil_live_checks.cpp), then the offline reference
  // (hil_live_offline.cpp).
  const live::Verdict v =
      live::judge_summary(summary, {platform, platform_run, stretch, stop.exit_ns});
  live::check_summary_counts(summary, v, link, pps_sent.load());
  live::check_heartbeat(lines, t0, stop.hb_window_end, v.timing);
  live::check_status_frames(watch, inhibit, stop);
  const BusLog bus = read_bus_log({dump.path});
  live::check_bus(bus, inhibit, v, times, lidar_end_rt);
  live::compare_with_offline(dir, cfg, bus, v);
  close(d.err);
}
