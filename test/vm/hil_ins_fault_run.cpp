#include "test/vm/hil_ins_fault_run.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>

namespace terrastat::test::hil {

InsFaultRun::InsFaultRun(const std::string& dir, bool corrupt_from_start) : dir_(dir) {
  const auto ports = free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t dport = ports[0];
  const std::uint16_t pport = ports[1];
  const std::string cfg = write_config(dir + "/hil.toml", dport, pport, kVmTaskSet);
  REQUIRE(drive_input(kEstopIn, false));
  REQUIRE(watch.start());
  daemon_ = start_daemon(daemon_args(cfg, dir + "/out"), said, dir + "/stdout.txt");
  times_ = feed_times();
  t0 = monotonic_now_ns() + 200 * kNsPerMs;
  ins_end = t0 + (times_.last_ins_gps - times_.first_ins_gps);
  faults.corrupt = corrupt_from_start;
  ins_ = std::thread([this] { feed_ins(ins_line().feeder_end, t0, stop_ins_, &faults, &fed); });
  lidar_ = std::thread([this, dport, pport] { feed_lidar(dport, pport, t0, times_); });
  REQUIRE(harness_realtime());
}

double InsFaultRun::until(TimeNs mono) {
  return std::max(0.0, static_cast<double>(mono - monotonic_now_ns()) * 1e-9);
}

void InsFaultRun::sleep_to(TimeNs mono) {
  while (monotonic_now_ns() < mono) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

int InsFaultRun::finish() {
  lidar_.join();
  ins_.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // The frames from here on say `inhibited` (shutdown) and may still carry the last fault's
  // reason: the fault checks end at SIGTERM.
  term_mono = monotonic_now_ns();
  kill(daemon_.pid, SIGTERM);
  const int rc = wait_exit(daemon_.pid, 60.0);
  close(daemon_.err);
  daemon_.err = -1;
  watch.stop();
  summary = slurp(dir_ + "/out/summary.txt");
  return rc;
}

}  // namespace terrastat::test::hil
