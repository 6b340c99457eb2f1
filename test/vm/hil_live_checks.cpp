// The checks of the HIL live scenario (hil_live_phases.hpp) on what terrastatd did: its
// summary, the heartbeat, the map-valid line against the status frames, the recorded bus.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/cancost/wire/layout.hpp"
#include "test/vm/hil_live_phases.hpp"

namespace terrastat::test::hil::live {
namespace {

using terrastat::cancost::OutputState;

// Prints the summary line that starts with `what`, if there is one.
void print_line(const std::string& summary, const std::string& what) {
  if (const auto p = summary.find(what); p != std::string::npos) {
    std::printf("hil: %s\n", summary.substr(p, summary.find('\n', p) - p).c_str());
  }
}

// Inhibit: no cell frame between the first inhibited status and the release (cells follow
// their own cycle's status frame; an inhibited cycle has none); timing: within one cycle.
void check_bus_inhibit(const BusLog& bus, const InhibitSeen& inhibit, bool timing) {
  TimeNs first_inhibited = -1;
  TimeNs first_valid_after = -1;
  for (const StatusSeen& s : bus.status) {
    if (first_inhibited < 0 && s.realtime_ns >= inhibit.inhibit_rt &&
        s.info.state == OutputState::inhibited) {
      first_inhibited = s.realtime_ns;
    }
    if (first_valid_after < 0 && s.realtime_ns >= inhibit.release_rt &&
        s.info.state == OutputState::valid) {
      first_valid_after = s.realtime_ns;
    }
  }
  REQUIRE(first_inhibited > 0);
  const TimeNs inhibit_latency = first_inhibited - inhibit.inhibit_rt;
  const auto frames_before_inhibited =
      std::count_if(bus.status.begin(), bus.status.end(), [&](const StatusSeen& x) {
        return x.realtime_ns > inhibit.inhibit_rt && x.realtime_ns < first_inhibited;
      });
  std::printf("hil: inhibit_to_status %.1f ms, %ld status frames before it (cycle %.0f ms)\n",
              static_cast<double>(inhibit_latency) * 1e-6,
              static_cast<long>(frames_before_inhibited), static_cast<double>(kCycleNs) * 1e-6);
  const auto cells_between =
      std::count_if(bus.cell_frames.begin(), bus.cell_frames.end(),
                    [&](TimeNs t) { return t > first_inhibited && t < inhibit.release_rt; });
  CHECK(cells_between == 0);
  if (timing) {
    // The first status frame after the edge may have been planned before the monitor read
    // it; the second must say inhibited, within one cycle plus the monitor's period.
    CHECK(frames_before_inhibited <= 1);
    CHECK(inhibit_latency <= kCycleNs + 5 * kNsPerMs);
    CHECK(first_valid_after > 0);
    CHECK(first_valid_after - inhibit.release_rt <= 2 * kCycleNs + 5 * kNsPerMs);
  }
}

// Latency lidar packet -> CAN: a commit on the bus closes a snapshot whose watermark W is
// its header timestamp; the packet stamped W left the replayer at lidar_start + (W - first
// packet time) on the guest's clock. Commits while data flowed only.
void print_latency(const BusLog& bus, const FeedTimes& times, TimeNs lidar_end_rt, bool real_rate) {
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
}

}  // namespace

Verdict judge_summary(const std::string& summary, const RunFacts& facts) {
  // Zero allocations after init; the pipeline mapped the drive.
  CHECK(summary.find("  alloc:  0 heap allocations after init complete") != std::string::npos);
  Verdict v;
  v.ingested = count_before(summary, "scans ingested");
  const long long no_pose = count_before(summary, "dropped without pose");
  const long long datagrams = count_before(summary, "data packets");
  // The drive's 2261 data packets (hil_drive); the equality below needs every one mapped.
  // ... and every INS message became a pose, no scan or pose refused by a full ring, no
  // packet lost for want of a scan buffer (a map task far behind).
  const long long poses = count_before(summary, "poses accepted");
  v.lossless =
      datagrams == 2261 && no_pose == 0 && poses == static_cast<long long>(drive_ins_frames()) &&
      count_after(summary, "refused scans") == 0 && count_after(summary, "scans 0, poses") == 0 &&
      count_before(summary, "with the scan ring full") == 0 &&
      count_before(summary, "packets with no free scan buffer") == 0;
  const long long mon_misses = monitor_misses(summary);
  v.real_rate = facts.stretch < 1.25;
  const TimeNs tightest = 5 * kNsPerMs;  // the VM's monitor period (kVmTaskSet)
  v.timing = facts.platform >= 0 && facts.platform_run >= 0 && facts.platform_run < tightest / 2 &&
             mon_misses == 0 && v.real_rate;
  std::printf(
      "hil: platform_latency_during_run %.2f ms (half the tightest deadline %.1f ms), inputs "
      "stretch %.2fx, monitor misses %lld: timing %s\n",
      static_cast<double>(facts.platform_run) * 1e-6, static_cast<double>(tightest) * 0.5e-6,
      facts.stretch, mon_misses, v.timing ? "decidable" : "NOT decidable");
  if (v.timing) {
    CHECK(facts.exit_ns < 2 * kNsPerS);  // 1 s on the ECU; the emulated guest is slower
  }
  std::printf("hil: scans_ingested %lld, dropped_without_pose %lld, data_packets %lld (%s)\n",
              v.ingested, no_pose, datagrams, v.lossless ? "nothing lost" : "inputs LOST");
  return v;
}

void check_summary_counts(const std::string& summary, const Verdict& v, const LinkDownSeen& link,
                          int pps_sent) {
  CHECK(v.ingested > 0);
  const long long misses = count_before(summary, "deadline misses,");
  std::printf("hil: deadline_misses %lld\n", misses);
  for (const char* what : {"serial: ", "ins framing: ", "ins:    "}) {  // the INS path's counts
    print_line(summary, what);
  }
  print_line(summary, "latency scan -> snapshot p50 ");
  // Fault 8 counted per cause: frames refused while the link was down, one link-down
  // event, the recovery on a status frame. Decidable once a cost job ran while it was down.
  if (link.cost_ran_while_down) {
    CHECK(count_before(summary, "link down,") > 0);
    CHECK(count_before(summary, "link-down events") >= 1);
    CHECK(link.recovered >= 0);
  } else {
    WARN("no cost job ran in " << kActWithin_s
                               << " s with vcan0 down: the link-down count is not decidable");
  }
  // PPS: every edge reached the clock, counted taken or rejected; none refused at real rate
  // (with the INS stretched the mapping drifts off the edges' schedule and the clock rightly
  // refuses some).
  const long long pps_taken = count_before(summary, "PPS edges");
  const long long pps_rejected = count_before(summary, "PPS rejected");
  std::printf("hil: pps edges sent %d, taken %lld, rejected %lld\n", pps_sent, pps_taken,
              pps_rejected);
  CHECK(pps_taken + pps_rejected >= 2);
  if (v.timing) {
    CHECK(pps_rejected == 0);
  }
}

void check_heartbeat(const Sampler& lines, TimeNs t0, TimeNs hb_window_end, bool timing) {
  // Toggling at its rate while the tasks ran (timing only: the monitor rightly withholds
  // toggles after misses, which a slow platform causes).
  const TimeNs hb_from = t0 + kNsPerS;
  const std::size_t toggles = lines.toggles(hb_from, hb_window_end);
  const double expected =
      static_cast<double>(hb_window_end - hb_from) / static_cast<double>(kToggleNs);
  std::printf("hil: heartbeat_toggles %zu of %.0f due, longest gap %.1f ms\n", toggles, expected,
              static_cast<double>(lines.longest_gap(hb_from, hb_window_end)) * 1e-6);
  if (timing) {
    CHECK(static_cast<double>(toggles) > 0.5 * expected);
  }
}

void check_status_frames(const BusWatch& watch, const InhibitSeen& inhibit, const StopSeen& stop) {
  const std::vector<LiveStatus> st = watch.seen();
  std::size_t inhibited_reads = 0;
  std::size_t valid_reads = 0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    // Inhibited (the operator's line or the shutdown): the firmware dropped map-valid before
    // it sent the frame, and nothing can raise it while the test still holds the inhibit
    // (or terrastatd stops), so a read after the frame must see it low.
    const bool held =
        (static_cast<long>(i) >= inhibit.first_inh && st[i].read_done_ns < inhibit.release_mono) ||
        i >= stop.before_term;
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
  REQUIRE(stop.lidar_stale >= 0);
  for (std::size_t i = static_cast<std::size_t>(stop.lidar_stale); i < stop.before_term; ++i) {
    CHECK(st[i].info.state != OutputState::valid);
    CHECK((st[i].info.reasons & cancost::kReasonLidarStale) != 0);
  }
  CHECK(stop.before_term - static_cast<std::size_t>(stop.lidar_stale) >= 3);
}

void check_bus(const BusLog& bus, const InhibitSeen& inhibit, const Verdict& v,
               const FeedTimes& times, TimeNs lidar_end_rt) {
  CHECK(bus.counters.crc_errors == 0);
  // Snapshots on the bus: how many depends on how fast the emulated guest runs the pipeline
  // (a sample for the bus-load bound and the latency figures); at least one.
  std::printf("hil: commits on the bus %zu\n", bus.commits.size());
  REQUIRE(!bus.commits.empty());
  check_bus_inhibit(bus, inhibit, v.timing);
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
  print_latency(bus, times, lidar_end_rt, v.real_rate);
}

}  // namespace terrastat::test::hil::live
