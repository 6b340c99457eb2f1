#pragma once
// The phases of the HIL live scenario (vm_hil_live_test.cpp; docs/hil.md), one function
// each: the faults made while terrastatd runs live on the rig (hil_live_faults.cpp: inhibit,
// vcan0 down, the lidar falling silent, SIGTERM), the checks of what it did
// (hil_live_checks.cpp: its summary, the heartbeat, the map-valid line against the status
// frames, the bus log) and the comparison with its offline replay of the same drive
// (hil_live_offline.cpp).
//
// Two kinds of check (docs/hil.md). Behaviour -- reason codes, counters, the order of the
// map-valid line and the status frames, no cells while inhibited, no stale cells as
// fresh, recovery -- must hold on any platform: each fault is held until the test has
// seen terrastatd act on it (counted in its own frames or jobs, bounded only by
// kActWithin_s), never for a fixed time. Timing -- within one CAN cycle, the heartbeat's
// rate, exit within 2 s -- is asserted only where the platform can decide it (`timing`,
// from judge_summary).
//
// Test code: blocks, allocates, asserts through Catch (a REQUIRE leaves the test case);
// runs on the harness's main thread (SCHED_FIFO 90 during the run).
#include <sys/types.h>

#include <cstddef>
#include <string>

#include "core/common/time.hpp"
#include "test/vm/hil_helpers.hpp"
#include "test/vm/hil_rig.hpp"

namespace terrastat::test::hil::live {

inline constexpr TimeNs kCycleNs = 100 * kNsPerMs;  // [can_output] period_s
inline constexpr TimeNs kToggleNs = 50 * kNsPerMs;  // [gpio] heartbeat_toggle_s
inline constexpr double kActWithin_s = 20.0;  // a fault not acted on in 20 s of jobs: a failure

// The drive's clock: the feeders started at t0 (CLOCK_MONOTONIC), on the data's times.
struct DriveClock {
  FeedTimes times;
  TimeNs t0 = 0;
  // CLOCK_MONOTONIC when the lidar data is `since_lidar_ns` in.
  [[nodiscard]] TimeNs at(TimeNs since_lidar_ns) const {
    return t0 + (times.first_pcap_gps - times.first_ins_gps) + since_lidar_ns;
  }
};
// Sleeps until `mono` (CLOCK_MONOTONIC) in 1 ms steps.
void sleep_to(TimeNs mono);

// Fault 9: inhibit asserted 1.0 s into the lidar data, held until the bus said inhibited
// and three more status frames went out, then released. REQUIREs the inhibit on the bus.
struct InhibitSeen {
  long first_inh = -1;      // the first inhibited status frame after the edge
  TimeNs inhibit_rt = 0;    // CLOCK_REALTIME: asserted (stamped after the write returned)
  TimeNs release_mono = 0;  // released: CLOCK_MONOTONIC
  TimeNs release_rt = 0;    // and CLOCK_REALTIME
};
InhibitSeen fault_inhibit(const BusWatch& watch, const DriveClock& clock);

// Fault 8: vcan0 down from 1.9 s in (or at once, if the inhibit took longer), held until
// terrastatd's cost task finished two jobs, then up; the recovery awaited on the bus.
struct LinkDownSeen {
  bool cost_ran_while_down = false;  // the link-down counts are decidable
  long recovered = -1;               // the status frame saying LinkDownRecovered, or -1
};
LinkDownSeen fault_link_down(pid_t daemon, const BusWatch& watch, const DriveClock& clock);

// Fault 4 (the inputs have ended): the output settles on LidarStale, then 20 more frames
// (two refresh periods, so the final region completes on the bus). Fault 12: SIGTERM, the
// exit awaited (60 s at most), the output lines sampled for 0.3 s after it.
struct StopSeen {
  long lidar_stale = -1;         // the first status frame with LidarStale, or -1
  std::size_t before_term = 0;   // status frames seen before the SIGTERM
  TimeNs hb_window_end = 0;      // CLOCK_MONOTONIC: the heartbeat's window ends
  int rc = -1;                   // terrastatd's exit code (-1: killed)
  TimeNs exit_ns = 0;            // SIGTERM to exit
  bool high_after_exit = false;  // heartbeat or map-valid seen high after the exit
};
StopSeen lidar_silent_then_sigterm(pid_t daemon, const BusWatch& watch);

// From terrastatd's summary: lossless (every input mapped: the equality with the offline
// run is asserted only then) and timing (decidable, above). Checks the allocations after
// init, and the exit time where timing.
struct RunFacts {
  TimeNs platform = -1;      // the platform's wake-up latency before the run
  TimeNs platform_run = -1;  // and during it (PlatformProbe)
  double stretch = 0.0;      // the inputs' duration over their data's
  TimeNs exit_ns = 0;
};
struct Verdict {
  bool lossless = false;
  bool timing = false;
  bool real_rate = false;  // the inputs arrived at (near) their real rate
  long long ingested = 0;  // scans
};
Verdict judge_summary(const std::string& summary, const RunFacts& facts);
// The summary's counts: scans ingested, fault 8 per cause (when decidable), PPS edges.
void check_summary_counts(const std::string& summary, const Verdict& v, const LinkDownSeen& link,
                          int pps_sent);
// The heartbeat toggling at its rate from t0 + 1 s to the window's end (timing only).
void check_heartbeat(const Sampler& lines, TimeNs t0, TimeNs hb_window_end, bool timing);
// The map-valid line against the live status frames (an order: any platform), and fault 4:
// after LidarStale no frame says valid.
void check_status_frames(const BusWatch& watch, const InhibitSeen& inhibit, const StopSeen& stop);
// The recorded bus: no CRC error, commits, no cell frame while inhibited (and the inhibit's
// latency where timing), the bus load within budget, the packet -> CAN latency printed.
void check_bus(const BusLog& bus, const InhibitSeen& inhibit, const Verdict& v,
               const FeedTimes& times, TimeNs lidar_end_rt);

// The reference: terrastatd's offline replay of the same drive on the virtual clock into
// `dir`/offline, configured from `cfg` (the live configuration) with a CAN output that
// sends every snapshot whole; its final region and global maps equal to the live run's
// (asserted when v.lossless, else printed).
void compare_with_offline(const std::string& dir, const std::string& cfg, const BusLog& bus,
                          const Verdict& v);

}  // namespace terrastat::test::hil::live
