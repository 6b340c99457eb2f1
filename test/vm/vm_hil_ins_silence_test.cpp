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
#include "test/vm/hil_ins_fault_run.hpp"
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
  constexpr double kActWithin_s = 20.0;
  PlatformProbe probe;
  const RmemMaxRaised rmem;
  InsFaultRun run(scratch("inssilence"), false);
  INFO(run.said);
  const auto has_stale = [](const LiveStatus& s) {
    return (s.info.reasons & cancost::kReasonInsStale) != 0;
  };
  // Silent from 2 s of the INS stream until 5 s of it were withheld (250 frames at 50 Hz:
  // counted by the feeder, so a stretched guest withholds the same data) and the bus said
  // InsStale.
  InsFaultRun::sleep_to(run.t0 + 2 * kNsPerS);
  const std::size_t before = run.watch.count();
  run.faults.silent = true;
  const long stale = run.watch.wait_for(before, has_stale, kActWithin_s);
  while (run.fed.frames_silenced.load() < 250 && monotonic_now_ns() < run.ins_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run.faults.silent = false;
  mark(stale >= 0 ? "INS silent 5 s: InsStale on the bus" : "INS silent 5 s: InsStale NOT seen");
  const long back_ok = stale >= 0 ? run.watch.wait_for(
                                        static_cast<std::size_t>(stale),
                                        [](const LiveStatus& s) {
                                          return (s.info.reasons & cancost::kReasonInsStale) == 0;
                                        },
                                        InsFaultRun::until(run.ins_end))
                                  : -1;
  const int rc = run.finish();
  const TimeNs platform_run = probe.finish();
  const std::string& summary = run.summary;
  INFO(summary);
  CHECK(rc == 0);
  CHECK(summary.find("  alloc:  0 heap allocations after init complete") != std::string::npos);
  // The silence happened as designed: 5 s of the stream withheld.
  CHECK(run.fed.frames_silenced.load() >= 250);
  REQUIRE(stale >= 0);
  // No valid frame from the first InsStale until it cleared (or SIGTERM).
  const std::vector<LiveStatus> st = run.watch.seen();
  std::size_t stretch = 0;
  for (std::size_t i = static_cast<std::size_t>(stale);
       i < st.size() && st[i].mono_ns < run.term_mono && has_stale(st[i]); ++i) {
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
      static_cast<unsigned long long>(run.fed.frames_silenced.load()), stretch, assembled, ingested,
      no_pose, empty, back_ok >= 0 ? "yes" : "no", static_cast<double>(platform_run) * 1e-6,
      decidable ? "decidable" : "NOT decidable");
  if (decidable) {
    CHECK(back_ok >= 0);
  }
}
