// HIL faults 1, 2, 3, 7 in one live run (docs/hil.md; the suite is described in
// vm_hil_test.cpp): the INS silent for 0.5 s, its status bad, 1 % of its bytes corrupted,
// CLOCK_REALTIME stepped 5 s and back. Fault 1 at 5 s has its own run
// (vm_hil_ins_silence_test.cpp).
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "test/vm/hil_helpers.hpp"
#include "test/vm/hil_ins_fault_run.hpp"
#include "test/vm/hil_rig.hpp"
#include "test/vm/vm_support.hpp"

using namespace terrastat;             // NOLINT(google-build-using-namespace)
using namespace terrastat::test::hil;  // NOLINT(google-build-using-namespace)
using terrastat::cancost::OutputState;
using terrastat::test::vm::monotonic_now_ns;

TEST_CASE("HIL faults 1, 2, 3, 7: INS silent, INS status bad, corrupted bytes, clock stepped",
          "[vm][hil]") {
  // One live run, the INS faults switched by this thread in turn, each held until the bus
  // shows terrastatd acting on it (at least its nominal length), then cleared and the
  // recovery awaited: 1 % of the bytes corrupted for the first second of INS data (fault 3),
  // the INS silent for 0.5 s (fault 1), its status INS_ALIGNING for 0.5 s (fault 2).
  mark("ins faults");
  constexpr double kActWithin_s = 20.0;
  PlatformProbe probe;  // recovery within the drive's INS data is a timing claim
  InsFaultRun run(scratch("insfaults"), true);  // fault 3 from the first frame
  INFO(run.said);
  BusWatch& watch = run.watch;
  const InsFed& fed = run.fed;
  const TimeNs t0 = run.t0;
  const TimeNs ins_end = run.ins_end;
  const auto sleep_to = InsFaultRun::sleep_to;
  const auto until = InsFaultRun::until;
  const auto has = [](std::uint16_t bit) {
    return [bit](const LiveStatus& s) { return (s.info.reasons & bit) != 0; };
  };
  const auto lacks = [](std::uint16_t bit) {
    return [bit](const LiveStatus& s) { return (s.info.reasons & bit) == 0; };
  };
  // Fault 3 for the first second of INS data.
  sleep_to(t0 + kNsPerS);
  run.faults.corrupt = false;
  // Fault 7: CLOCK_REALTIME stepped 5 s forward, and 0.3 s later back (an NTP step or an
  // operator), once the bus says the time is synchronised (the INS clock mapping exists; a
  // lossy start takes a while). terrastatd's tasks and its GPS <-> host mapping run on
  // CLOCK_MONOTONIC, so nothing may notice: the status frames go on, none says
  // TimeUnsynced until the INS falls silent below.
  // Awaited until 1.1 s at most: the INS faults below need the drive's INS data left.
  const long synced =
      watch.wait_for(0, lacks(cancost::kReasonTimeUnsynced), until(t0 + 1100 * kNsPerMs));
  const std::size_t before_step = watch.count();
  const bool stepped = synced >= 0 && step_realtime(5 * kNsPerS);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const bool stepped_back = stepped && step_realtime(-5 * kNsPerS);
  const TimeNs stepped_back_mono = monotonic_now_ns();
  if (stepped_back) {  // a status frame after the steps, if one comes before the silence
    (void)watch.wait_for(
        watch.count() + 1, [](const LiveStatus&) { return true; }, until(t0 + 1150 * kNsPerMs));
  }
  mark(stepped_back ? "CLOCK_REALTIME stepped +5 s and back" : "clock NOT stepped");
  // Fault 1: silent from 1.2 s, at least 0.5 s and until the bus says InsStale.
  sleep_to(t0 + 1200 * kNsPerMs);
  const std::size_t before_silent = watch.count();
  run.faults.silent = true;
  const TimeNs silent_from = monotonic_now_ns();
  const long stale = watch.wait_for(before_silent, has(cancost::kReasonInsStale), kActWithin_s);
  sleep_to(silent_from + 500 * kNsPerMs);
  run.faults.silent = false;
  mark(stale >= 0 ? "INS silent: InsStale on the bus" : "INS silent: InsStale NOT seen");
  const TimeNs silent_ns = monotonic_now_ns() - silent_from;
  // Recovery awaited until the bad-status phase is due (2.3 s), so that phase keeps its data.
  const bool ins_left_1 = monotonic_now_ns() + 500 * kNsPerMs < ins_end;
  const long back_1 =
      stale >= 0 ? watch.wait_for(static_cast<std::size_t>(stale), lacks(cancost::kReasonInsStale),
                                  until(t0 + 2300 * kNsPerMs))
                 : -1;
  // Fault 2: status bad from 2.4 s (or now), at least 0.5 s and until the bus says InsBad.
  sleep_to(t0 + 2400 * kNsPerMs);
  const std::size_t before_bad = watch.count();
  run.faults.bad = true;
  const TimeNs bad_from = monotonic_now_ns();
  const long bad = watch.wait_for(before_bad, has(cancost::kReasonInsBad), kActWithin_s);
  sleep_to(bad_from + 500 * kNsPerMs);
  const std::size_t bad_cleared = watch.count();
  run.faults.bad = false;
  mark(bad >= 0 ? "INS status bad: InsBad on the bus" : "INS status bad: InsBad NOT seen");
  const bool ins_left_2 = monotonic_now_ns() + 500 * kNsPerMs < ins_end;
  const long back_2 =
      bad >= 0 ? watch.wait_for(bad_cleared, lacks(cancost::kReasonInsBad), until(ins_end)) : -1;
  const int rc = run.finish();
  const TimeNs term_mono = run.term_mono;
  const std::string& summary = run.summary;
  INFO(summary);
  CHECK(rc == 0);
  CHECK(summary.find("  alloc:  0 heap allocations after init complete") != std::string::npos);
  const std::vector<LiveStatus> st = watch.seen();
  std::printf(
      "hil: ins_faults frames sent %llu, corrupted %llu (%llu bytes), silenced %llu (%.0f ms), "
      "bad status %llu\n",
      static_cast<unsigned long long>(fed.frames_sent.load()),
      static_cast<unsigned long long>(fed.frames_corrupted.load()),
      static_cast<unsigned long long>(fed.bytes_corrupted.load()),
      static_cast<unsigned long long>(fed.frames_silenced.load()),
      static_cast<double>(silent_ns) * 1e-6,
      static_cast<unsigned long long>(fed.frames_bad_status.load()));

  // Fault 3: every corrupted frame is dropped by the framer and counted (CRC, length or,
  // where the sync itself was hit, skipped as garbage); none reaches the gate, so at most the
  // intact frames become poses. A clean run has no CRC error (control: the live run's bus).
  const long long crc = count_before(summary, "CRC errors");
  const long long len = count_before(summary, "length errors");
  const long long accepted = count_before(summary, "poses accepted");
  const long long rejected_status = count_before(summary, "status,");
  std::printf(
      "hil: ins_faults framer %lld CRC + %lld length errors, %lld poses accepted, %lld "
      "rejected for status\n",
      crc, len, accepted, rejected_status);
  CHECK(fed.frames_corrupted.load() > 0);
  // A corrupted body always fails the CRC (CRC-32 catches every error within 32 bits, and
  // all but 2^-32 of the rest); a frame whose only hit was a sync byte is skipped as
  // garbage instead, 3 bytes in 158: so at least half of them are CRC or length errors. No
  // upper bound: on the emulated guest the UART itself drops bytes when the vCPU stalls
  // (QEMU's 16-byte receive FIFO; docs/benchvm.md), which fails CRCs too (68 errors for 35
  // corrupted frames in one run).
  CHECK(2 * (crc + len) >= static_cast<long long>(fed.frames_corrupted.load()));
  CHECK(accepted <= static_cast<long long>(fed.frames_sent.load() - fed.frames_corrupted.load() -
                                           fed.frames_bad_status.load()));
  // Fault 2 counted per cause: the gate refused the bad frames that arrived intact, and the
  // bus said InsBad, never valid, until a good status came back. Decidable where at least
  // one bad frame reached the gate: on the emulated guest the UART can lose all of them.
  CHECK(rejected_status <= static_cast<long long>(fed.frames_bad_status.load()));
  if (rejected_status >= 1) {
    REQUIRE(bad >= 0);
    for (std::size_t i = static_cast<std::size_t>(bad); i < st.size() && st[i].mono_ns < term_mono;
         ++i) {
      if ((st[i].info.reasons & cancost::kReasonInsBad) == 0) {
        break;
      }
      CHECK(st[i].info.state == OutputState::invalid);
    }
  } else {
    CHECK(bad < 0);  // no bad status reached the gate: none may be reported
    WARN("no bad-status frame reached the gate intact (UART losses): fault 2 not decidable");
  }
  // Fault 1: InsStale on the bus while the INS was silent, never valid meanwhile. Exercised
  // only where the silence withheld frames (the drive's INS data not yet over).
  if (fed.frames_silenced.load() > 0) {
    REQUIRE(stale >= 0);
    for (std::size_t i = static_cast<std::size_t>(stale);
         i < st.size() && st[i].mono_ns < term_mono; ++i) {
      if ((st[i].info.reasons & cancost::kReasonInsStale) == 0) {
        break;
      }
      CHECK(st[i].info.state != OutputState::valid);
    }
  } else {
    WARN("the INS data ended before the silence began: fault 1 not exercised");
  }
  // Fault 7: status frames kept coming across both steps, not one with TimeUnsynced from
  // the first step to the INS silence.
  if (synced >= 0) {
    CHECK(stepped);
    CHECK(stepped_back);
    std::size_t after_step = 0;
    for (std::size_t i = before_step; i < st.size(); ++i) {
      if (i < before_silent) {  // the silence may rightly end the synchronisation
        CHECK((st[i].info.reasons & cancost::kReasonTimeUnsynced) == 0);
      }
      after_step += st[i].mono_ns > stepped_back_mono ? 1U : 0U;
    }
    std::printf("hil: clock_step status frames after the steps: %zu\n", after_step);
    CHECK(after_step >= 1);
  } else {
    WARN("the time never showed synchronised in " << kActWithin_s
                                                  << " s: the clock step is not decidable");
  }
  // Recovery needs poses at their rate again: the map says NoPose while the newest pose is
  // more than pose_wait_s (0.2 s) behind its watermark, and the map task must publish
  // within the drive's remaining INS data -- a timing claim. Decidable only where the
  // platform probe stayed under half the 5 ms deadline, the monitor missed nothing and the
  // INS path kept up -- the feeder no more than 0.1 s behind its schedule and the UART losing under
  // 10 % of the bytes (the summary's serial count against the bytes written) -- and INS
  // data was left after the fault (0.5 s at least); printed otherwise.
  const long long bytes_read = count_before(summary, "bytes in");
  const TimeNs platform = probe.finish();
  const bool ins_kept_up =
      platform >= 0 && platform < 5 * kNsPerMs / 2 && monitor_misses(summary) == 0 &&
      fed.max_late_ns.load() < 100 * kNsPerMs &&
      static_cast<double>(bytes_read) >= 0.9 * static_cast<double>(fed.bytes_sent.load());
  std::printf(
      "hil: ins_faults platform %.1f ms; INS path: %lld of %llu bytes read, feeder %.0f ms "
      "late at worst: recovery %s\n",
      static_cast<double>(platform) * 1e-6, bytes_read,
      static_cast<unsigned long long>(fed.bytes_sent.load()),
      static_cast<double>(fed.max_late_ns.load()) * 1e-6,
      ins_kept_up ? "decidable" : "NOT decidable");
  if (ins_kept_up && ins_left_1) {
    CHECK(back_1 >= 0);
  }
  if (ins_kept_up && ins_left_2 && bad >= 0) {
    CHECK(back_2 >= 0);
  }
  std::printf("hil: ins_faults InsStale seen %s, recovered %s; InsBad seen %s, recovered %s\n",
              stale >= 0 ? "yes" : "no", back_1 >= 0 ? "yes" : "no", bad >= 0 ? "yes" : "no",
              back_2 >= 0 ? "yes" : "no");
}
