// HIL fault 1 at its long length (docs/hil.md): the INS silent for 5 s of its stream on the
// guest's 8250 line while the lidar goes on, in its own run on the 18 m drive (9 s of
// lidar, 10 s of INS). The pose history bridges at most max_gap_s, so the scans of the gap
// are dropped and counted, never mapped on a guessed pose; the bus says InsStale and never
// valid while the INS is away; the output recovers once it is back. Recovery within the
// drive's data is a timing claim (gated on the platform probe, like the 0.5 s case);
// test/firmware/live_test.cpp asserts it at real rate on the host.
#include <signal.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "test/vm/hil_helpers.hpp"
#include "test/vm/hil_rig.hpp"

using namespace terrastat;             // NOLINT(google-build-using-namespace)
using namespace terrastat::test::hil;  // NOLINT(google-build-using-namespace)
using cancost::OutputState;

TEST_CASE("HIL fault 1 at 5 s: the INS silent, scans dropped and counted, InsStale, recovery",
          "[vm][hil]") {
  mark("ins silent 5 s");
  select_drive("hil-drive-long");
  struct Back {
    Back(const Back&) = delete;
    Back& operator=(const Back&) = delete;
    Back(Back&&) = delete;
    Back& operator=(Back&&) = delete;
    Back() = default;
    ~Back() { select_drive("hil-drive"); }
  } const back;
  const std::string dir = scratch("inssilence");
  const std::uint16_t dport = free_udp_port();
  const std::uint16_t pport = static_cast<std::uint16_t>(dport == 65535 ? 1024 : dport + 1);
  const std::string cfg = write_config(dir + "/hil.toml", dport, pport, kVmTaskSet);
  constexpr double kActWithin_s = 20.0;
  PlatformProbe probe;
  const RmemMaxRaised rmem;
  REQUIRE(drive_input(kEstopIn, false));
  BusWatch watch;
  REQUIRE(watch.start());
  std::string said;
  Child d = start_daemon(daemon_args(cfg, dir + "/out"), said, dir + "/stdout.txt");
  ChildGuard guard{d.pid};
  INFO(said);
  FeedTimes times = feed_times();
  const TimeNs t0 = monotonic_now_ns() + 200 * kNsPerMs;
  const TimeNs ins_end = t0 + (times.last_ins_gps - times.first_ins_gps);
  std::atomic<bool> stop_ins{false};
  InsFaults faults;
  InsFed fed;
  std::thread ins([&] { feed_ins(ins_line().feeder_end, t0, stop_ins, &faults, &fed); });
  std::thread lidar([&] { feed_lidar(dport, pport, t0, times); });
  const JoinAtExit join_at_exit{stop_ins, {&ins, &lidar}};
  REQUIRE(harness_realtime());
  const NormalAtExit normal_at_exit;
  const auto until = [](TimeNs mono) {
    return std::max(0.0, static_cast<double>(mono - monotonic_now_ns()) * 1e-9);
  };
  const auto has_stale = [](const LiveStatus& s) {
    return (s.info.reasons & cancost::kReasonInsStale) != 0;
  };
  // Silent from 2 s of the INS stream until 5 s of it were withheld (250 frames at 50 Hz:
  // counted by the feeder, so a stretched guest withholds the same data) and the bus said
  // InsStale.
  while (monotonic_now_ns() < t0 + 2 * kNsPerS) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::size_t before = watch.count();
  faults.silent = true;
  const long stale = watch.wait_for(before, has_stale, kActWithin_s);
  while (fed.frames_silenced.load() < 250 && monotonic_now_ns() < ins_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  faults.silent = false;
  mark(stale >= 0 ? "INS silent 5 s: InsStale on the bus" : "INS silent 5 s: InsStale NOT seen");
  const long back_ok = stale >= 0 ? watch.wait_for(
                                        static_cast<std::size_t>(stale),
                                        [](const LiveStatus& s) {
                                          return (s.info.reasons & cancost::kReasonInsStale) == 0;
                                        },
                                        until(ins_end))
                                  : -1;
  lidar.join();
  ins.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const TimeNs term_mono = monotonic_now_ns();  // the checks end at SIGTERM (shutdown frames)
  kill(d.pid, SIGTERM);
  const int rc = wait_exit(d.pid, 60.0);
  watch.stop();
  const TimeNs platform_run = probe.finish();
  const std::string summary = slurp(dir + "/out/summary.txt");
  INFO(summary);
  CHECK(rc == 0);
  CHECK(summary.find("  alloc:  0 heap allocations after init complete") != std::string::npos);
  // The silence happened as designed: 5 s of the stream withheld.
  CHECK(fed.frames_silenced.load() >= 250);
  REQUIRE(stale >= 0);
  // No valid frame from the first InsStale until it cleared (or SIGTERM).
  const std::vector<LiveStatus> st = watch.seen();
  std::size_t stretch = 0;
  for (std::size_t i = static_cast<std::size_t>(stale);
       i < st.size() && st[i].mono_ns < term_mono && has_stale(st[i]); ++i) {
    ++stretch;
    CHECK(st[i].info.state != OutputState::valid);
  }
  // Every scan accounted for, the gap's dropped without pose, none mapped on a bridged pose.
  const long long assembled = count_before(summary, "assembled;");
  const long long ingested = count_before(summary, "scans ingested");
  const long long no_pose = count_before(summary, "dropped without pose");
  const long long empty = count_before(summary, "empty,");
  CHECK(assembled == ingested + no_pose + empty);
  // Whole revolutions in the VM: 10 scans a second, ~45 in 5 s less the pose wait; half of
  // that leaves room for scans the lidar lost meanwhile on a stalled guest.
  CHECK(no_pose >= 20);
  CHECK(ingested > 0);
  const bool decidable = platform_run >= 0 && platform_run < 5 * kNsPerMs / 2;
  std::printf(
      "hil: ins_silence_5s withheld %llu frames; InsStale frames %zu, none valid; scans %lld "
      "assembled = %lld mapped + %lld without pose + %lld empty; recovered %s; platform "
      "%.1f ms (recovery %s)\n",
      static_cast<unsigned long long>(fed.frames_silenced.load()), stretch, assembled, ingested,
      no_pose, empty, back_ok >= 0 ? "yes" : "no", static_cast<double>(platform_run) * 1e-6,
      decidable ? "decidable" : "NOT decidable");
  if (decidable) {
    CHECK(back_ok >= 0);
  }
}
