#pragma once
// One live terrastatd run on the HIL rig whose INS the test breaks on purpose (issue 12
// faults 1-3, 7): the bus watched, terrastatd started on `dir`/hil.toml (kVmTaskSet) into
// `dir`/out, the drive's INS fed through `faults` into the INS line and its datagrams to
// loopback UDP, both paced from t0 (0.2 s after start-up), the harness SCHED_FIFO. The test
// switches `faults` while it runs and reads `watch`; finish() lets the feeders end, waits
// 0.5 s for the last map jobs and SIGTERMs. Leaving early (a REQUIRE) puts the harness back
// to SCHED_OTHER, joins the feeders and kills terrastatd, in that order (the members below,
// destroyed last to first).
//
// Not copyable or movable: the feeder threads hold references to its members.
#include <atomic>
#include <string>
#include <thread>

#include "core/common/time.hpp"
#include "test/vm/hil_helpers.hpp"
#include "test/vm/hil_rig.hpp"

namespace terrastat::test::hil {

class InsFaultRun {
 public:
  // `corrupt_from_start`: faults.corrupt set before the INS feeder's first frame.
  InsFaultRun(const std::string& dir, bool corrupt_from_start);
  InsFaultRun(const InsFaultRun&) = delete;
  InsFaultRun& operator=(const InsFaultRun&) = delete;
  InsFaultRun(InsFaultRun&&) = delete;
  InsFaultRun& operator=(InsFaultRun&&) = delete;
  ~InsFaultRun() = default;

  // Seconds from now until `mono` (CLOCK_MONOTONIC), at least 0: a wait_for limit.
  static double until(TimeNs mono);
  // Sleeps until `mono` (CLOCK_MONOTONIC) in 1 ms steps.
  static void sleep_to(TimeNs mono);

  // The feeders joined, 0.5 s for the last map jobs, SIGTERM; terrastatd's exit code (-1:
  // killed after 60 s), the watcher stopped, `term_mono` and `summary` set.
  int finish();

  BusWatch watch;
  InsFaults faults;
  InsFed fed;
  std::string said;      // terrastatd's stderr up to "init complete"
  TimeNs t0 = 0;         // CLOCK_MONOTONIC: the feeders' start
  TimeNs ins_end = 0;    // CLOCK_MONOTONIC: when the drive's INS data is all due
  TimeNs term_mono = 0;  // CLOCK_MONOTONIC: SIGTERM sent (the fault checks end here)
  std::string summary;   // out/summary.txt after finish()

 private:
  std::string dir_;
  Child daemon_;
  ChildGuard guard_{daemon_.pid};
  FeedTimes times_;
  std::atomic<bool> stop_ins_{false};
  std::thread ins_;
  std::thread lidar_;
  JoinAtExit join_{stop_ins_, {&ins_, &lidar_}};
  NormalAtExit normal_;
};

}  // namespace terrastat::test::hil
