// The faults of the HIL live scenario (hil_live_phases.hpp): inhibit, vcan0 down, the
// lidar falling silent, SIGTERM; each held until terrastatd was seen to act on it.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "core/cancost/wire/layout.hpp"
#include "test/vm/hil_live_phases.hpp"

namespace terrastat::test::hil::live {
namespace {

using terrastat::cancost::OutputState;

auto state_is(OutputState st) {
  return [st](const LiveStatus& s) { return s.info.state == st; };
}

}  // namespace

void sleep_to(TimeNs mono) {
  while (monotonic_now_ns() < mono) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

InhibitSeen fault_inhibit(const BusWatch& watch, const DriveClock& clock) {
  InhibitSeen r;
  sleep_to(clock.at(1000 * kNsPerMs));
  const std::size_t before_inhibit = watch.count();
  // Stamped after the write returns: the edge is no later (a starved write took seconds).
  REQUIRE(drive_input(kEstopIn, true));
  r.inhibit_rt = realtime_ns();
  r.first_inh = watch.wait_for(before_inhibit, state_is(OutputState::inhibited), kActWithin_s);
  mark(r.first_inh >= 0 ? "inhibited on the bus" : "inhibit NOT seen on the bus");
  REQUIRE(r.first_inh >= 0);  // the inhibit reached the bus
  (void)watch.wait_for(
      static_cast<std::size_t>(r.first_inh) + 3, [](const LiveStatus&) { return true; },
      kActWithin_s);
  r.release_mono = monotonic_now_ns();
  r.release_rt = realtime_ns();
  REQUIRE(drive_input(kEstopIn, false));
  const TimeNs release_mono = r.release_mono;
  const long released = watch.wait_for(
      static_cast<std::size_t>(r.first_inh),
      [&](const LiveStatus& s) {
        return s.mono_ns > release_mono && s.info.state != OutputState::inhibited;
      },
      kActWithin_s);
  mark("inhibit released");
  CHECK(released >= 0);  // recovery: the output leaves `inhibited` after the release
  return r;
}

LinkDownSeen fault_link_down(pid_t daemon, const BusWatch& watch, const DriveClock& clock) {
  // Held until the cost task has finished two jobs (its thread's voluntary switches: one
  // per job that sleeps to its next release), so at least one whole job sent into the down
  // link.
  LinkDownSeen r;
  sleep_to(clock.at(1900 * kNsPerMs));
  const long long sw_down = thread_switches(daemon, "cost_tx");
  set_link("vcan0", false);
  const TimeNs down_mono = monotonic_now_ns();
  long long sw_now = sw_down;
  while (sw_down >= 0 && sw_now < sw_down + 2 &&
         monotonic_now_ns() < down_mono + static_cast<TimeNs>(kActWithin_s * 1e9)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    sw_now = thread_switches(daemon, "cost_tx");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // at least 0.05 s down
  r.cost_ran_while_down = sw_down >= 0 && sw_now >= sw_down + 2;
  const TimeNs down_ns = monotonic_now_ns() - down_mono;
  set_link("vcan0", true);
  const TimeNs up_mono = monotonic_now_ns();
  mark("vcan0 up");
  std::printf("hil: vcan0 down %.0f ms, cost jobs while down %lld\n",
              static_cast<double>(down_ns) * 1e-6, sw_now - sw_down);
  if (r.cost_ran_while_down) {
    r.recovered = watch.wait_for(
        0,
        [&](const LiveStatus& s) {
          return s.mono_ns > up_mono && s.info.link_down_count >= 1 &&
                 (s.info.reasons & cancost::kReasonLinkDownRecovered) != 0;
        },
        kActWithin_s);
  }
  return r;
}

StopSeen lidar_silent_then_sigterm(pid_t daemon, const BusWatch& watch) {
  // Fault 4: the output settles on LidarStale (the lidar timeout, 0.5 s of data time), then
  // 20 more frames: two refresh periods (1 s each), so the final map's region completes on
  // the bus (a 0.4 budget sends a changed region over more than one cycle) for the
  // comparison with the offline run.
  StopSeen r;
  const std::size_t at_end = watch.count();
  r.lidar_stale = watch.wait_for(
      at_end,
      [](const LiveStatus& s) { return (s.info.reasons & cancost::kReasonLidarStale) != 0; },
      kActWithin_s);
  if (r.lidar_stale >= 0) {
    (void)watch.wait_for(
        static_cast<std::size_t>(r.lidar_stale) + 20, [](const LiveStatus&) { return true; },
        kActWithin_s);
  }
  r.before_term = watch.count();
  mark(r.lidar_stale >= 0 ? "LidarStale on the bus" : "LidarStale NOT seen");
  r.hb_window_end = monotonic_now_ns();
  // Fault 12: SIGTERM; clean exit, the maps saved.
  const TimeNs term = monotonic_now_ns();
  kill(daemon, SIGTERM);
  r.rc = wait_exit(daemon, 60.0);
  r.exit_ns = monotonic_now_ns() - term;
  // After the exit the outputs stay in their safe state: sampled for 0.3 s, never high.
  for (int i = 0; i < 30; ++i) {
    r.high_after_exit = r.high_after_exit || read_output(kHeartbeatOut) || read_output(kReadyOut);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return r;
}

}  // namespace terrastat::test::hil::live
