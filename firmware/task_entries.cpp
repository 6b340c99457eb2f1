#include "firmware/task_entries.hpp"

#include <array>

#include "firmware/host_clock.hpp"
#include "firmware/monitor_task.hpp"

namespace terrastat::firmware {
namespace {

using pipeline::GpsNs;
using pipeline::MonoNs;

void lidar_entry(void* ctx, const sched::JobContext& job) noexcept {
  RunState& r = *static_cast<RunState*>(ctx);
  (void)r.lidar->poll(r.clock().to_gps(MonoNs{job.release_ns}), *r.p);
}

void ins_entry(void* ctx, const sched::JobContext& job) noexcept {
  RunState& r = *static_cast<RunState*>(ctx);
  const MonoNs now{job.release_ns};
  (void)r.ins->poll(r.clock().to_gps(now), *r.p);
  const hal::ins::InsGateStats& g = r.p->ins().gate();
  if (g.accepted + g.rejected_status != 0) {  // a status was judged (the gate's own test)
    const std::uint32_t st = r.p->ins().last_status();
    const bool good = st < 32U && ((r.p->config().gate.good_status_mask >> st) & 1U) != 0U;
    r.ins_status_bad.store(!good, std::memory_order_relaxed);
  }
  if (const auto mapped = r.ins->gps_minus_mono(now)) {  // live: the INS clock mapping
    r.gps_minus_mono.store(*mapped, std::memory_order_relaxed);
  }
}

void map_entry(void* ctx, const sched::JobContext& job) noexcept {
  RunState& r = *static_cast<RunState*>(ctx);
  if (r.stall_ns > 0 && job.job == r.stall_job) {
    // Fault injection (tests): a job that runs long without blocking, as a stuck one does.
    const TimeNs until = sched::Executive::now_ns() + r.stall_ns;
    while (sched::Executive::now_ns() < until) {
    }
  }
  const GpsNs release_gps = r.clock().to_gps(MonoNs{job.release_ns});
  const pipeline::MapJobResult res =
      r.p->map_job(GpsNs{release_gps.ns - r.lag_ns}, MonoNs{job.release_ns});
  if (res.scans == 0) {
    return;
  }
  // Published when this job ends: modelled on the virtual clock, measured on threads.
  const TimeNs published_gps =
      r.virtual_clock
          ? release_gps.ns + r.tasks[static_cast<std::size_t>(TaskId::kMap)].modelled_cost_ns
          : r.clock().to_gps(MonoNs{sched::Executive::now_ns()}).ns;
  if (r.latencies.size() < r.latencies.capacity()) {
    r.latencies.push_back(published_gps - res.oldest_last_gps_ns);  // within capacity
  } else {
    ++r.latency_overflow;
  }
}

void cost_entry(void* ctx, const sched::JobContext& job) noexcept {
  RunState& r = *static_cast<RunState*>(ctx);
  if (r.shutdown.load(std::memory_order_acquire)) {
    r.publisher.invalidate();
    if (r.can != nullptr) {
      r.can->invalidate();
    }
  }
  if (r.p->snapshots().update()) {
    r.have_snapshot = true;
  }
  const pipeline::CostSnapshot* latest = r.have_snapshot ? &r.p->snapshots().front() : nullptr;
  const AuditTotals audit = r.exec != nullptr ? audit_totals(*r.exec) : AuditTotals{};
  const auto misses = static_cast<std::uint32_t>(audit.misses);
  const auto overruns = static_cast<std::uint32_t>(audit.overruns);
  const GpsNs now_gps = r.clock().to_gps(MonoNs{job.release_ns});
  // The candump log's stamps. A replay: the data's clock, so a virtual-clock run writes the
  // same log every time. Live: the host's CLOCK_REALTIME, as the kernel stamps a frame on a
  // bus. (The data's clock moves back when the INS clock mapping takes over from the
  // host's, and the log's stamps then advanced by bus time alone until it caught up.)
  const TimeNs now_rt =
      r.live ? host_realtime_now().ns : pipeline::realtime_from_gps(now_gps, r.leap).ns;
  r.publisher.job(latest, misses, overruns, now_rt);
  const bool inhibit = r.gpio != nullptr && r.gpio->inhibited();
  const bool stopping = r.shutdown.load(std::memory_order_acquire);
  // The map-valid line drops before the status frame that says why goes out, so a
  // controller that sees `inhibited` (or a snapshot that is not valid) on the bus never
  // reads the line still high. It used to follow the frame (set after the job): on a busy
  // CPU the cost task was preempted between the two and the line stayed high while the bus
  // said inhibited (a HIL failure). It rises only after a `valid` frame has gone out.
  if (r.gpio != nullptr && (inhibit || stopping || latest == nullptr || !latest->valid())) {
    r.gpio->set_map_valid(false);
  }
  if (r.can != nullptr) {
    // Live, the time is synchronised once the INS clock mapping exists (before it the host's
    // CLOCK_REALTIME is only assumed to be GPS-disciplined); a replay's clock is the data's.
    const bool synced = !r.live || r.ins->gps_minus_mono(MonoNs{job.release_ns}).has_value();
    r.can->set_conditions(synced, inhibit, now_gps.ns,
                          r.ins_status_bad.load(std::memory_order_relaxed));
    r.can->job(latest, misses, overruns, now_rt);
  }
  if (r.gpio != nullptr) {
    const bool valid =
        r.can != nullptr ? r.can->output_valid() : latest != nullptr && latest->valid() && !inhibit;
    r.gpio->set_map_valid(valid && !inhibit && !stopping);
  }
}

TimeNs modelled_cost(void* ctx, const sched::JobContext& job) noexcept {
  const RunState& r = *static_cast<const RunState*>(ctx);
  return r.tasks[job.task].modelled_cost_ns;
}

constexpr std::array<sched::TaskEntry, static_cast<std::size_t>(TaskId::kCount)> kEntries = {
    monitor_entry, lidar_entry, ins_entry, map_entry, cost_entry};

}  // namespace

sched::TaskSpec task_spec(std::size_t i, RunState& run) noexcept {
  const TaskParams& t = run.tasks[i];
  sched::TaskSpec s;
  s.name = t.name;
  s.period_ns = t.period_ns;
  s.deadline_ns = t.deadline_ns;
  s.budget_ns = t.budget_ns;
  s.entry = kEntries[i];
  s.context = &run;
  s.cpu = t.cpu;
  s.cost = run.virtual_clock ? modelled_cost : nullptr;
  s.task_class = i == static_cast<std::size_t>(TaskId::kMonitor) ? sched::TaskClass::kMonitor
                                                                 : sched::TaskClass::kData;
  return s;
}

}  // namespace terrastat::firmware
