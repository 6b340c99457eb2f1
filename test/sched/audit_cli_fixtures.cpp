// Writes the audit logs audit_cli_test.sh feeds to `terrastat audit`, each from a run on
// the virtual clock with modelled costs (so each log's verdict is known by construction):
//   good.tslog     (C, T) = (1, 10), (2, 20) ms: schedulable, nothing missed -> exit 0
//   dlt.tslog      the same with D_b = 15 ms < T_b: Liu-Layland does not apply -> exit 0
//   never.tslog    a task whose first release (offset 900 ms) is after the run -> exit 1
//   overrun.tslog  a task with a 1 ms budget whose jobs cost 2 ms -> exit 1
//   escape.tslog   a task named "../escaped" (the PNG path traversal) -> exit 0
// usage: audit_cli_fixtures DIR
#include <cstdio>
#include <memory>
#include <string>

#include "sched/audit_log.hpp"
#include "sched/virtual_executive.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

void nop(void*, const JobContext&) noexcept {}
TimeNs cost_of(void* ctx, const JobContext&) noexcept { return *static_cast<TimeNs*>(ctx); }

TimeNs g_c1 = 1 * kNsPerMs;
TimeNs g_c2 = 2 * kNsPerMs;

bool write(const std::string& path, const TaskTable& table, TimeNs run_ns) {
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(run_ns);
  std::remove(path.c_str());  // the fixtures' own files, rewritten each run
  AuditLogWriter w;
  if (!w.open(path.c_str(), table, kAuditFlagVirtualClock, 0) ||
      !w.write_snapshot(ex->audits(), ex->now())) {
    std::fprintf(stderr, "audit_cli_fixtures: cannot write %s\n", path.c_str());
    return false;
  }
  w.close();
  return true;
}

TaskSpec task(const char* name, TimeNs period_ms, TimeNs* cost) {
  return {.name = name,
          .period_ns = period_ms * kNsPerMs,
          .entry = &nop,
          .context = cost,
          .cost = &cost_of};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: audit_cli_fixtures DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  bool ok = true;
  {
    TaskTable t;
    t.add(task("a", 10, &g_c1));
    t.add(task("b", 20, &g_c2));
    ok = ok && t.freeze() == SchedError::kOk && write(dir + "/good.tslog", t, 400 * kNsPerMs);
  }
  {
    TaskTable t;
    t.add(task("a", 10, &g_c1));
    TaskSpec b = task("b", 20, &g_c2);
    b.deadline_ns = 15 * kNsPerMs;
    t.add(b);
    ok = ok && t.freeze() == SchedError::kOk && write(dir + "/dlt.tslog", t, 400 * kNsPerMs);
  }
  {
    TaskTable t;
    t.add(task("a", 10, &g_c1));
    TaskSpec late = task("late", 1000, &g_c1);
    late.offset_ns = 900 * kNsPerMs;
    t.add(late);
    ok = ok && t.freeze() == SchedError::kOk && write(dir + "/never.tslog", t, 500 * kNsPerMs);
  }
  {
    TaskTable t;
    TaskSpec a = task("a", 10, &g_c2);
    a.budget_ns = 1 * kNsPerMs;
    t.add(a);
    ok = ok && t.freeze() == SchedError::kOk && write(dir + "/overrun.tslog", t, 400 * kNsPerMs);
  }
  {
    TaskTable t;
    t.add(task("../escaped", 10, &g_c1));
    ok = ok && t.freeze() == SchedError::kOk && write(dir + "/escape.tslog", t, 400 * kNsPerMs);
  }
  return ok ? 0 : 1;
}
