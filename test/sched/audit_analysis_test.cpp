#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "sched/audit_analysis.hpp"
#include "sched/audit_log.hpp"
#include "sched/virtual_executive.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

void nop(void*, const JobContext&) noexcept {}
TimeNs cost_of(void* ctx, const JobContext&) noexcept { return *static_cast<TimeNs*>(ctx); }

}  // namespace

// End to end through the log: the Burns & Wellings set (C,T) = (3,7), (3,12), (5,20) ms run
// on the virtual clock for a hyperperiod, logged, read back and analysed. The observed
// WCETs are the modelled 3, 3, 5 ms, the top task never waits (J = 0), so the analysis
// must give the hand-computed R = 3, 6, 20 ms (see rta_test.cpp), the Liu-Layland test
// must be inconclusive (U = 0.929 > 0.780), and the observed maxima (which reach R at the
// critical instant) must not exceed the bounds.
TEST_CASE("Audit analysis of a logged virtual run matches the hand-computed RTA",
          "[sched][audit][rta]") {
  TimeNs c3 = 3 * kNsPerMs;
  TimeNs c5 = 5 * kNsPerMs;
  TaskTable table;
  const TimeNs periods[] = {20, 7, 12};
  TimeNs* costs[] = {&c5, &c3, &c3};
  const char* names[] = {"c", "a", "b"};  // added out of priority order on purpose
  for (int i = 0; i < 3; ++i) {
    TaskSpec s;
    s.name = names[i];
    s.period_ns = periods[i] * kNsPerMs;
    s.entry = &nop;
    s.cost = &cost_of;
    s.context = costs[i];
    REQUIRE(table.add(s) == SchedError::kOk);
  }
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(420 * kNsPerMs);
  const auto path = std::filesystem::temp_directory_path() /
                    ("terrastat_analysis_" + std::to_string(::getpid()) + ".bin");
  AuditLogWriter w;
  REQUIRE(w.open(path.c_str(), table, kAuditFlagVirtualClock, 0));
  REQUIRE(w.write_snapshot(ex->audits(), ex->now()));
  w.close();
  AuditLog log;
  REQUIRE(read_audit_log(path.string(), log).empty());
  std::filesystem::remove(path);

  const AuditAnalysis a = analyse_audit(log, 0);
  REQUIRE(a.rows.size() == 3);
  const char* order[] = {"a", "b", "c"};
  const TimeNs response_ms[] = {3, 6, 20};
  for (std::size_t k = 0; k < 3; ++k) {
    CAPTURE(k);
    REQUIRE(a.rows[k].name == order[k]);
    REQUIRE(a.rows[k].rta_in.jitter_ns == 0);
    REQUIRE(a.rows[k].rta.response_ns == response_ms[k] * kNsPerMs);
    REQUIRE(a.rows[k].response_max_ns == response_ms[k] * kNsPerMs);
    REQUIRE(a.rows[k].misses == 0);
  }
  REQUIRE(a.rows[2].rta.slack_ns == 0);
  REQUIRE(a.rta_pass);
  REQUIRE_FALSE(a.liu_layland_pass);
  REQUIRE(a.utilisation == Approx(3.0 / 7 + 0.25 + 0.25));
  REQUIRE(a.model_violations == 0);

  // One unit of blocking on a and b leaves c's bound at 20 (the lowest is never blocked)
  // but raises b's from 6 to 7 ms: R_b = 3 + 1 + ceil(7/7) * 3.
  const AuditAnalysis blocked = analyse_audit(log, 1 * kNsPerMs);
  REQUIRE(blocked.rows[0].rta.response_ns == 4 * kNsPerMs);
  REQUIRE(blocked.rows[1].rta.response_ns == 7 * kNsPerMs);
  REQUIRE(blocked.rows[2].rta.response_ns == 20 * kNsPerMs);
}
