#include "firmware/replay_run.hpp"

#include "firmware/can_publisher.hpp"
#include "firmware/can_socket_output.hpp"
#include "firmware/gpio_roles.hpp"
#include "firmware/live_can_ins.hpp"
#include "firmware/live_source.hpp"
#include "firmware/replay_source.hpp"
#include "firmware/sd_notify.hpp"
#include "firmware/summary_format.hpp"
#include "firmware/watchdog_gate.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/storage/file_tile_store.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/replay/replay_feed.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/encoder.hpp"
#include "sched/cpu_placement.hpp"
#include "sched/executive.hpp"
#include "sched/task_table.hpp"
#include "sched/task_watch.hpp"
#include "sched/virtual_executive.hpp"
#include "sched/worker_thread.hpp"

extern "C" void openblas_set_num_threads(int num_threads);

namespace terrastat::firmware {
namespace {

using pipeline::GpsNs;
using pipeline::MonoNs;

// Everything the tasks share. Each member has one writer: the comment says which task.
struct Run {
  pipeline::Pipeline* p = nullptr;
  LidarSource* lidar = nullptr;  // lidar task
  InsSource* ins = nullptr;      // ins task
  // gps − mono: fixed for a replay (the data's clock is the replay's); live, written by the
  // INS task from its clock evidence. One word, relaxed: any recent value is a mapping.
  std::atomic<TimeNs> gps_minus_mono{0};
  [[nodiscard]] pipeline::MonoGpsMap clock() const noexcept {
    return pipeline::MonoGpsMap(gps_minus_mono.load(std::memory_order_relaxed));
  }
  int leap = pipeline::kDefaultLeapSeconds;
  TimeNs lag_ns = 0;
  bool virtual_clock = false;
  TaskSetParams tasks{};
  CountingPublisher publisher;      // cost task
  bool have_snapshot = false;       // cost task
  CanCostPublisher* can = nullptr;  // cost task (its line ring: the worker)
  bool live = false;                // live input: the clock is the INS mapping, not the data's
  GpioRoles* gpio = nullptr;        // monitor (inhibit, heartbeat), cost task (map-valid)
  ByteSink* can_log = nullptr;      // worker (virtual clock: the main loop)
  std::uint64_t can_log_failures = 0;
  std::vector<TimeNs> latencies;  // map task (capacity reserved at start-up)
  std::uint64_t latency_overflow = 0;
  std::atomic<bool> shutdown{false};  // main → cost task
  // INS task → cost task: the newest solution's INS status is outside the gate's good set
  // (the status frame then says InsBad, not just InsStale once the poses run out).
  std::atomic<bool> ins_status_bad{false};
  const sched::Executive* exec = nullptr;
  sched::TaskWatch watch;             // monitor
  TimeNs map_late_detection_ns = -1;  // monitor; read after the executive stopped
  std::uint64_t stall_job = 0;        // fault injection: this map job runs stall_ns long
  TimeNs stall_ns = 0;
  SdNotifier* notify = nullptr;         // systemd: READY/STOPPING from main, WATCHDOG from monitor
  WatchdogGate gate;                    // monitor; read after the executive stopped
  std::array<char, 192> notify_text{};  // monitor: the WATCHDOG/STATUS datagram, reused
};

void lidar_entry(void* ctx, const sched::JobContext& job) noexcept {
  Run& r = *static_cast<Run*>(ctx);
  (void)r.lidar->poll(r.clock().to_gps(MonoNs{job.release_ns}), *r.p);
}

void ins_entry(void* ctx, const sched::JobContext& job) noexcept {
  Run& r = *static_cast<Run*>(ctx);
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
  Run& r = *static_cast<Run*>(ctx);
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
  Run& r = *static_cast<Run*>(ctx);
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
  std::uint64_t misses = 0;
  std::uint64_t overruns = 0;
  if (r.exec != nullptr) {
    for (const auto& a : r.exec->audits()) {
      misses += a.deadline_misses();
      overruns += a.budget_overruns();
    }
  }
  // Stamped on the data's clock, so a virtual-clock run writes the same log every time.
  const GpsNs now_gps = r.clock().to_gps(MonoNs{job.release_ns});
  const TimeNs now_rt = pipeline::realtime_from_gps(now_gps, r.leap).ns;
  r.publisher.job(latest, static_cast<std::uint32_t>(misses), static_cast<std::uint32_t>(overruns),
                  now_rt);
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
    r.can->job(latest, static_cast<std::uint32_t>(misses), static_cast<std::uint32_t>(overruns),
               now_rt);
  }
  if (r.gpio != nullptr) {
    const bool valid =
        r.can != nullptr ? r.can->output_valid() : latest != nullptr && latest->valid() && !inhibit;
    r.gpio->set_map_valid(valid && !inhibit && !stopping);
  }
}

// Non-real-time side of the CAN log: the cost task's lines into the file.
std::size_t drain_can(Run& r) noexcept {
  if (r.can == nullptr || r.can_log == nullptr) {
    return 0;
  }
  std::size_t n = 0;
  CandumpLine line;
  while (r.can->lines().pop(line)) {  // bounded by the ring's capacity per producer burst
    if (!r.can_log->write(std::as_bytes(std::span<const char>(line.text.data(), line.size)))) {
      ++r.can_log_failures;
    }
    ++n;
  }
  return n;
}

// The executive's deadline misses over every task so far.
std::uint64_t total_misses(const sched::Executive& exec) noexcept {
  std::uint64_t misses = 0;
  for (const auto& a : exec.audits()) {
    misses += a.deadline_misses();
  }
  return misses;
}

// The health lines, into the Run's fixed buffer (truncated to it); their length.
std::size_t format_healthy(Run& r, std::uint64_t misses) noexcept {
  const int n = std::snprintf(r.notify_text.data(), r.notify_text.size(),
                              "WATCHDOG=1\nSTATUS=healthy: no task late, %llu deadline misses in "
                              "the last interval, %llu since start",
                              u64(r.gate.last_window_misses()), u64(misses));
  return n > 0 ? std::min(static_cast<std::size_t>(n), r.notify_text.size() - 1) : 0;
}

std::size_t format_unhealthy(Run& r, std::uint32_t late) noexcept {
  std::size_t len = 0;
  const auto advance = [&](int n) {
    if (n > 0) {
      len = std::min(len + static_cast<std::size_t>(n), r.notify_text.size() - 1);
    }
  };
  advance(std::snprintf(r.notify_text.data(), r.notify_text.size(),
                        "STATUS=UNHEALTHY, watchdog ping withheld: %llu deadline misses in the "
                        "last interval, %u tasks late:",
                        u64(r.gate.last_window_misses()), late));
  for (std::size_t i = 0; i < r.exec->table().size(); ++i) {  // bounded: the task table
    if (r.watch.late(i)) {
      const std::string_view name = r.exec->table()[i].name_view();
      advance(std::snprintf(r.notify_text.data() + len, r.notify_text.size() - len, " %.*s",
                            static_cast<int>(name.size()), name.data()));
    }
  }
  return len;
}

// The monitor's systemd beat (watchdog_gate.hpp): WATCHDOG=1 with a health line when the
// interval just ended was healthy, the health line alone (saying why) when it was not.
// Formatted into the Run's fixed buffer, one non-blocking send; stops at shutdown, so
// STOPPING=1 is the last word.
void watchdog_beat(Run& r, TimeNs now_ns) noexcept {
  if (r.notify == nullptr || r.shutdown.load(std::memory_order_acquire)) {
    return;
  }
  const std::uint64_t misses = total_misses(*r.exec);
  const std::uint32_t late = r.watch.late_now();
  const WatchdogBeat beat = r.gate.pass(now_ns, misses, late);
  if (beat == WatchdogBeat::kNotDue) {
    return;
  }
  const std::size_t len =
      beat == WatchdogBeat::kPing ? format_healthy(r, misses) : format_unhealthy(r, late);
  if (len > 0) {
    (void)r.notify->send(std::string_view(r.notify_text.data(), len));  // failures counted
  }
}

// Threaded only: sched's TaskWatch sees a task that is late (running past its deadline, or
// unable to start) within one monitor period, while it happens.
void monitor_entry(void* ctx, const sched::JobContext&) noexcept {
  Run& r = *static_cast<Run*>(ctx);
  if (r.exec != nullptr) {
    (void)r.watch.check(*r.exec, sched::Executive::now_ns());
    if (r.gpio != nullptr) {
      // Inhibit edges in; the heartbeat only while no task is late and none missed.
      r.gpio->monitor_tick(sched::Executive::now_ns(), r.watch.late_now(), total_misses(*r.exec));
    }
    // The first map late episode: how long after its deadline the monitor saw it.
    const auto map = static_cast<std::size_t>(TaskId::kMap);
    if (r.map_late_detection_ns < 0 && r.watch.late(map)) {
      r.map_late_detection_ns = r.watch.detected_ns(map) -
                                (r.watch.late_release_ns(map) + r.exec->table()[map].deadline_ns);
    }
    watchdog_beat(r, sched::Executive::now_ns());
  }
}

TimeNs modelled_cost(void* ctx, const sched::JobContext& job) noexcept {
  const Run& r = *static_cast<const Run*>(ctx);
  return r.tasks[job.task].modelled_cost_ns;
}

constexpr std::array<sched::TaskEntry, static_cast<std::size_t>(TaskId::kCount)> kEntries = {
    monitor_entry, lidar_entry, ins_entry, map_entry, cost_entry};

template <class Table>
const char* add_tasks(Table& table, Run& run) {
  for (std::size_t i = 0; i < run.tasks.size(); ++i) {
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
    if (table.add(s) != sched::SchedError::kOk) {
      return "a task's period, deadline or budget was refused (0 < budget <= deadline <= period)";
    }
  }
  return nullptr;
}

// The global-map worker (sched::WorkerThread: SCHED_OTHER, named, signals blocked,
// pinned away from the real-time CPU when asked): drains the hand-over rings, then sleeps
// until the next 2 ms or a stop.
// Every global.checkpoint_period_ns of wall time it checkpoints both global maps (this
// thread only; a failure is counted and the previous checkpoint stays loadable).
void worker_entry(void* ctx, sched::WorkerThread& self) noexcept {
  Run& r = *static_cast<Run*>(ctx);
  const TimeNs period = r.p->config().global.checkpoint_period_ns;
  TimeNs next_checkpoint = sched::Executive::now_ns() + period;
  while (!self.stop_requested()) {
    if (period > 0 && r.p->global().has_store() && sched::Executive::now_ns() >= next_checkpoint) {
      (void)r.p->global_checkpoint();
      next_checkpoint = sched::Executive::now_ns() + period;
    }
    if (r.p->global_step(8192) + drain_can(r) == 0) {
      (void)self.wait_until(sched::Executive::now_ns() + 2 * kNsPerMs);
    }
  }
}

TimeNs percentile(std::vector<TimeNs>& v, double q) {
  if (v.empty()) {
    return 0;
  }
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

template <class Exec>
void collect(const Exec& exec, const sched::TaskTable& table, ReplayRunReport& rep) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    sched::TaskAuditCounts c;
    exec.audit(i).snapshot(c);
    TaskFigures f;
    f.name = std::string(table[i].name_view());
    f.jobs = c.jobs;
    f.misses = c.deadline_misses;
    f.overruns = c.budget_overruns;
    f.skipped = c.skipped_releases;
    f.wcet_ns = c.max_exec_ns;
    f.p99_exec_ns = c.exec.quantile(0.99);
    f.period_ns = table[i].period_ns;
    f.priority = table[i].priority;
    rep.tasks.push_back(f);
  }
}

void progress_line(double data_s, double total_s, const Run& run) {
  std::fprintf(stderr, "\rterrastatd: %6.1f / %.1f s of data, %llu scans, %llu snapshots", data_s,
               total_s, u64(run.p->map().counters().scans_ingested),
               u64(run.p->map().counters().publications));
}

}  // namespace

void warm_up(const pipeline::PipelineConfig& config) {
  // OpenBLAS: one thread (its own pool would compete with the real-time tasks), and its
  // first call's mapping and locking of its buffers done now rather than on a job.
  openblas_set_num_threads(1);
  TerrainMap map(config.map.terrain, 0.0, 0.0);
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      (void)map.add_sample(0.1 * i, 0.1 * j, 0.01 * i, 1.0);
    }
  }
  RolloverAnalysis roll(RolloverConfig{}, map.resolution());
  const PathPose pose{0.0, 0.0, 0.0};
  RollResult out;
  (void)roll.evaluate_path(map, std::span<const PathPose>(&pose, 1),
                           std::span<RollResult>(&out, 1));
  // One lidar packet through a decoder, one INS log through framer and decoder.
  namespace hv = hal::velodyne;
  if (const auto cal = hv::default_calibration(config.lidar.model)) {
    hv::PacketEncoder enc;
    hv::PacketDecoder dec;
    hv::DecoderConfig dc;
    dc.model = config.lidar.model;
    if (enc.init(hv::Model::kVlp16, *cal, hv::ReturnMode::kStrongest, 10.0, 0.0, 0) &&
        dec.init(dc, *cal)) {
      const hv::DataPacket pkt = enc.next_packet([](std::uint8_t, double, double) {
        return hv::SceneReturn{10.0, 50};
      });
      std::array<LidarPoint, hv::kMaxPointsPerPacket> pts{};
      (void)dec.decode(pkt, 0, pts);
    }
  }
  std::array<std::byte, hal::novatel::kInsPvaXFrameBytes> buf{};
  hal::novatel::Header h;
  h.week = 2400;
  hal::novatel::InsPva v;
  v.week = 2400;
  const std::size_t n = hal::novatel::encode_inspvax(h, v, buf);
  hal::novatel::Framer framer;
  (void)framer.write(std::span<const std::byte>(buf.data(), n));
  hal::novatel::Frame f;
  hal::novatel::Message m;
  while (framer.next(f)) {
    (void)hal::novatel::decode(f, m);
  }
}

namespace {

// The data's time span: first datum to the end of the replay (or the stop-after limit).
struct DataSpan {
  TimeNs first_gps = 0;
  TimeNs end_gps = 0;
};

DataSpan data_span(const hal::replay::ReplayFeed& feed, const ReplayRunOptions& o, int leap) {
  DataSpan d;
  d.first_gps = std::min(capture_gps(feed.datagrams().front(), leap), feed.first_ins_gps_ns());
  d.end_gps =
      std::max(capture_gps(feed.datagrams().back(), leap), feed.last_ins_gps_ns()) + 200 * kNsPerMs;
  if (o.stop_after_ns > 0) {
    d.end_gps = std::min(d.end_gps, d.first_gps + o.stop_after_ns);
  }
  return d;
}

// The CAN cost output live on SocketCAN: the socket, the transmitter on it, the device
// queue checked. False with rep.error set.
bool open_can_socket(const ReplayRunOptions& o, Run& run, std::unique_ptr<CanCostPublisher>& can,
                     std::unique_ptr<CanSocketOutput>& sock, ReplayRunReport& rep) {
  sock = std::make_unique<CanSocketOutput>();
  config::CanOutputSection section = o.can_section;
  section.protocol = *o.can;
  if (!sock->open(section, &rep.error)) {
    return false;
  }
  can = std::make_unique<CanCostPublisher>();
  if (const char* why = can->init(*o.can, o.can->bit_rate, o.can->data_bit_rate, &sock->port())) {
    rep.error = std::string("CAN output: ") + why;
    return false;
  }
  std::string warning;
  if (!sock->check_queue(section, can->transmitter_state().frames_per_slice(), &rep.error,
                         &warning)) {
    return false;
  }
  if (!warning.empty()) {
    std::fprintf(stderr, "terrastatd: warning: %s\n", warning.c_str());
  }
  run.can = can.get();
  return true;
}

// The CAN cost output to a candump log (committed at the end), or live on SocketCAN.
// False with rep.error set.
bool open_can(const ReplayRunOptions& o, Run& run, std::unique_ptr<CanCostPublisher>& can,
              std::unique_ptr<hal::AtomicFileSink>& log, std::unique_ptr<CanSocketOutput>& sock,
              ReplayRunReport& rep) {
  if (o.can && o.can_socket) {
    return open_can_socket(o, run, can, sock, rep);
  }
  if (!o.can || o.can_log_path.empty()) {
    return true;
  }
  can = std::make_unique<CanCostPublisher>();
  if (const char* why = can->init(*o.can, o.can->bit_rate, o.can->data_bit_rate)) {
    rep.error = std::string("CAN output: ") + why;
    return false;
  }
  log = std::make_unique<hal::AtomicFileSink>(o.can_log_path);
  if (!log->is_open()) {
    rep.error = "cannot create " + o.can_log_path + ": " + log->error();
    return false;
  }
  run.can = can.get();
  run.can_log = log.get();
  return true;
}

void note_allocations(const ReplayRunOptions& o, std::uint64_t at_init, ReplayRunReport& rep) {
  if (o.allocation_count != nullptr) {
    rep.allocations_after_init = o.allocation_count() - at_init;
    rep.allocations_counted = true;
  }
}

// Single thread, simulated time; the global maps and the CAN log drained between slices.
void run_virtual(const ReplayRunOptions& o, Run& run, const DataSpan& span, ReplayRunReport& rep) {
  sched::TaskTable table;
  if (const char* why = add_tasks(table, run)) {
    rep.error = why;
    return;
  }
  if (table.freeze(o.top_priority) != sched::SchedError::kOk) {
    rep.error = "task table refused";
    return;
  }
  // The simulated clock starts at 0 = the first datum, on a period boundary of every task.
  run.gps_minus_mono.store(span.first_gps);
  sched::VirtualExecutive vx(table, 0);
  std::fprintf(stderr, "terrastatd: init complete (virtual clock)\n");
  if (run.notify != nullptr) {
    // No monitor runs in real time here: readiness and stopping only, never pings.
    (void)run.notify->send("READY=1\nSTATUS=running (virtual clock; no watchdog pings)");
  }
  const std::uint64_t alloc0 = o.allocation_count != nullptr ? o.allocation_count() : 0;
  TimeNs last_progress = sched::Executive::now_ns();
  // Checkpoints on the simulated clock, so a virtual run writes the same ones every time.
  const TimeNs period = run.p->config().global.checkpoint_period_ns;
  TimeNs next_checkpoint = period;
  for (TimeNs t = 0; span.first_gps + t <= span.end_gps; t += 100 * kNsPerMs) {
    vx.run_until(t);
    while (run.p->global_step(pipeline::kCellRingCapacity) != 0) {
    }
    if (period > 0 && run.p->global().has_store() && t >= next_checkpoint) {
      (void)run.p->global_checkpoint();
      next_checkpoint += period;
    }
    (void)drain_can(run);
    if (o.stop_request != nullptr && o.stop_request->load()) {
      rep.stopped_by_signal = true;
      break;
    }
    if (o.progress && sched::Executive::now_ns() - last_progress > kNsPerS) {
      last_progress = sched::Executive::now_ns();
      progress_line(to_seconds(t), rep.data_seconds, run);
    }
  }
  if (run.notify != nullptr) {
    (void)run.notify->send("STOPPING=1\nSTATUS=stopping: final checkpoint and summary");
  }
  note_allocations(o, alloc0, rep);
  collect(vx, table, rep);
}

// Tasks added and the executive initialised (threads parked). False with rep.error set.
bool init_executive(const ReplayRunOptions& o, Run& run, sched::Executive& exec,
                    ReplayRunReport& rep) {
  if (const char* why = add_tasks(exec, run)) {
    rep.error = why;
    return false;
  }
  sched::ExecutiveConfig ec;
  ec.top_priority = o.top_priority;
  ec.stop_timeout_ns = o.stop_timeout_ns;
  ec.allow_non_rt = o.allow_non_rt;
  // One log per boot in the output folder (audit-NNNNNN.tslog, the previous ones kept).
  ec.audit_log_dir = o.audit_log_dir.empty() ? nullptr : o.audit_log_dir.c_str();
  if (exec.init(ec) != sched::SchedError::kOk) {
    rep.error = "executive init failed (real-time privileges refused? --allow-non-rt runs without)";
    return false;
  }
  rep.realtime = exec.rt_status().fifo && exec.rt_status().memory_locked;
  run.exec = &exec;
  return true;
}

// The main thread while the tasks run: progress, the end of the data, a stop request.
void wait_for_end(const ReplayRunOptions& o, const Run& run, const DataSpan& span,
                  ReplayRunReport& rep) {
  TimeNs last_progress = sched::Executive::now_ns();
  while (rep.error.empty()) {
    const timespec pause{0, 50'000'000};
    (void)nanosleep(&pause, nullptr);
    const TimeNs now_gps = run.clock().to_gps(MonoNs{sched::Executive::now_ns()}).ns;
    if (o.stop_request != nullptr && o.stop_request->load()) {
      rep.stopped_by_signal = true;
      return;
    }
    if (now_gps > span.end_gps) {
      return;
    }
    if (o.progress && sched::Executive::now_ns() - last_progress > kNsPerS) {
      last_progress = sched::Executive::now_ns();
      progress_line(to_seconds(now_gps - span.first_gps), rep.data_seconds, run);
    }
  }
}

// systemd: READY=1 once initialised, the watchdog gate armed so that the first ping is due
// one interval after the tasks start (epoch); STOPPING=1 when shutdown begins (after the
// shutdown flag, so the monitor sends nothing after it).
void notify_ready(const ReplayRunOptions& o, Run& run, TimeNs epoch, bool realtime) {
  if (run.notify == nullptr) {
    return;
  }
  run.gate.start(run.notify->watchdog_interval_ns(), o.watchdog_max_misses, epoch, 0);
  (void)run.notify->send(realtime ? "READY=1\nSTATUS=running: SCHED_FIFO, memory locked"
                                  : "READY=1\nSTATUS=running: NOT real-time");
}

void notify_stopping(Run& run) {
  if (run.notify != nullptr) {
    (void)run.notify->send("STOPPING=1\nSTATUS=stopping: output invalidated, final checkpoint");
  }
}

// The global-map worker (SCHED_OTHER). False with rep.error set.
bool start_worker(const ReplayRunOptions& o, const sched::Executive& exec, Run& run,
                  sched::WorkerThread& worker, ReplayRunReport& rep) {
  sched::WorkerConfig wc;
  wc.name = "global_maps";
  // Shutdown may find it mid-checkpoint: its bound is the shutdown's second, not 200 ms,
  // or the tasks' stop bound where that is longer (a slow guest starves this SCHED_OTHER
  // thread behind the real-time tasks: 1 s left it behind in a HIL run, exit 1, no maps).
  wc.stop_timeout_ns = std::max(kNsPerS, o.stop_timeout_ns);
  // Away from the real-time tasks' CPUs where the machine has one to spare.
  wc.cpu =
      o.global_worker_cpu >= 0 ? o.global_worker_cpu : sched::pick_non_rt_cpu(exec.table().tasks());
  if (worker.start(wc, worker_entry, &run) != sched::SchedError::kOk) {
    rep.error = "cannot start the global-map worker";
    return false;
  }
  return true;
}

void run_threaded(const ReplayRunOptions& o, Run& run, const DataSpan& span, ReplayRunReport& rep) {
  auto exec = std::make_unique<sched::Executive>();
  if (!init_executive(o, run, *exec, rep)) {
    return;
  }
  sched::WorkerThread worker;
  if (!start_worker(o, *exec, run, worker, rep)) {
    return;
  }
  // Start on a boundary of the longest period, far enough ahead for the threads to park.
  TimeNs longest = 0;
  for (const auto& t : o.tasks) {
    longest = std::max(longest, t.period_ns);
  }
  const TimeNs epoch = ((sched::Executive::now_ns() + 50 * kNsPerMs) / longest + 1) * longest;
  if (o.live) {
    // Until the INS clock mapping exists: the host's CLOCK_REALTIME, taken as GPS-disciplined.
    timespec rt{};
    (void)clock_gettime(CLOCK_REALTIME, &rt);
    const TimeNs rt_ns = static_cast<TimeNs>(rt.tv_sec) * kNsPerS + rt.tv_nsec;
    run.gps_minus_mono.store(pipeline::gps_from_realtime(pipeline::RealtimeNs{rt_ns}, run.leap).ns -
                             sched::Executive::now_ns());
  } else {
    run.gps_minus_mono.store(span.first_gps - epoch);
  }
  std::fprintf(stderr, "terrastatd: init complete (threaded, %s)\n",
               rep.realtime ? "SCHED_FIFO, memory locked" : "NOT real-time");
  notify_ready(o, run, epoch, rep.realtime);
  const std::uint64_t alloc0 = o.allocation_count != nullptr ? o.allocation_count() : 0;
  if (exec->start(epoch) != sched::SchedError::kOk) {
    rep.error = "executive start failed";
  }
  wait_for_end(o, run, span, rep);
  // Output invalid first, then the tasks stop; the monitor's pings end with it.
  run.shutdown.store(true, std::memory_order_release);
  notify_stopping(run);
  const timespec grace{0, 120'000'000};  // one cost-task period and some
  (void)nanosleep(&grace, nullptr);
  note_allocations(o, alloc0, rep);
  const TimeNs stop0 = sched::Executive::now_ns();
  exec->stop();
  rep.stop_ns = sched::Executive::now_ns() - stop0;
  if (!worker.stop() && rep.error.empty()) {
    rep.error = "the global-map worker did not stop";
  }
  for (std::size_t i = 0; i < exec->table().size(); ++i) {
    rep.stuck_reports += run.watch.late_episodes(i);
  }
  rep.abandoned_tasks = exec->abandoned_count();
  rep.map_late_detection_ns = run.map_late_detection_ns;
  rep.audit_log_file = exec->audit_log_file();
  rep.watchdog_pings = run.gate.pings();
  rep.watchdog_withheld = run.gate.withheld();
  collect(*exec, exec->table(), rep);
}

// The run's inputs behind the source interfaces: a replay's files in memory, or live the
// UDP receiver and the serial port (opened after the pipeline's allocation, before
// anything starts).
struct Sources {
  std::unique_ptr<hal::replay::ReplayFeed> feed;
  std::unique_ptr<LidarSource> lidar;
  std::unique_ptr<InsSource> ins;
  const LiveLidarSource* live_lidar = nullptr;  // the same objects, for their counters
  const LiveInsSource* live_ins = nullptr;
  const LiveCanInsSource* live_can_ins = nullptr;  // [ins] source = "can" instead
  LiveInsSource* live_ins_mut = nullptr;           // the same, for the PPS line
};

// Live: no end but a stop request; latencies kept for the first hour.
constexpr TimeNs kLiveLatencyWindowNs = 3600 * kNsPerS;

bool load_replay(const ReplayRunOptions& o, Sources& s, ReplayRunReport& rep) {
  s.feed = std::make_unique<hal::replay::ReplayFeed>();
  if (!s.feed->load(o.pcap_path, o.ins_path, o.max_replay_bytes, &rep.error)) {
    return false;
  }
  s.lidar = std::make_unique<ReplayLidarSource>(*s.feed, o.pipeline.lidar.leap_seconds);
  s.ins = std::make_unique<ReplayInsSource>(*s.feed);
  return true;
}

bool open_live(const ReplayRunOptions& o, Sources& s, ReplayRunReport& rep) {
  auto lidar = std::make_unique<LiveLidarSource>();
  if (!lidar->open(o.live_input, &rep.error)) {
    return false;
  }
  if (lidar->receive_buffer_granted() < lidar->receive_buffer_asked()) {
    // Not fatal (the receiver works), but a sensor burst or a stall then overflows it: said
    // at start-up, where the bring-up sees it, and in the summary's udp line.
    std::fprintf(stderr,
                 "terrastatd: warning: lidar receive buffer %d KiB of %d KiB asked: "
                 "net.core.rmem_max caps it (raise it, docs/hardening.md)\n",
                 lidar->receive_buffer_granted() / 1024, lidar->receive_buffer_asked() / 1024);
  }
  if (o.live_input.ins_source == "can") {
    auto can = std::make_unique<LiveCanInsSource>();
    if (!can->open(o.live_input, o.pipeline.lidar.leap_seconds, &rep.error)) {
      return false;
    }
    s.live_can_ins = can.get();
    s.ins = std::move(can);
  } else {
    auto ins = std::make_unique<LiveInsSource>();
    if (!ins->open(o.live_input, o.tasks[static_cast<std::size_t>(TaskId::kIns)].period_ns,
                   &rep.error)) {
      return false;
    }
    s.live_ins = ins.get();
    s.live_ins_mut = ins.get();
    s.ins = std::move(ins);
  }
  s.live_lidar = lidar.get();
  s.lidar = std::move(lidar);
  return true;
}

// The CAN INS source's counters by cause, for the summary.
std::string can_ins_counts(const LiveCanInsSource& c) {
  const LiveCanInsCounters& k = c.counters();
  const hal::ins::InsCanStats& d = c.decoder();
  const hal::n2k::FastPacketStats& f = c.fast_packets();
  const hal::ins::ClockMappingStats& clk = c.clock();
  return format(
      "  can:    %llu frames, %llu INS samples, %llu error frames, %llu link down, "
      "%llu receive errors, %llu without kernel stamp, %llu jobs at the frame limit; "
      "decoder: %llu messages, %llu ignored PGN, %llu bad payload, %llu waiting for "
      "the week, %llu unpaired; fast packets: %llu completed, %llu sequence errors, "
      "%llu orphans, %llu stale, %llu no slot; INS clock: %llu observations, %llu "
      "rejected\n",
      u64(k.frames), u64(k.samples), u64(k.error_frames), u64(k.link_down), u64(k.receive_errors),
      u64(k.no_stamp), u64(k.frame_limit), u64(d.messages), u64(d.ignored_pgn), u64(d.bad_payload),
      u64(d.waiting_for_week), u64(d.unpaired), u64(f.completed), u64(f.sequence_errors),
      u64(f.orphan), u64(f.stale), u64(f.no_slot), u64(clk.observations),
      u64(clk.rejected_latency));
}

// The live sources' own counters by cause, for the summary (after the run).
std::string udp_counts(const LiveLidarSource& l) {
  const hal::velodyne::ReceiverCounters& rx = l.receiver().counters();
  return format(
      "  udp:    %llu datagrams, %llu wrong source, %llu wrong size, %llu without "
      "kernel stamp, %llu receive errors, %llu jobs at the batch limit; receive buffer %d of "
      "%d KiB\n",
      u64(rx.datagrams), u64(rx.wrong_source), u64(rx.wrong_size), u64(rx.missing_timestamp),
      u64(rx.receive_errors), u64(l.counters().batch_limit), l.receive_buffer_granted() / 1024,
      l.receive_buffer_asked() / 1024);
}

std::string serial_counts(const LiveInsSource& ins) {
  const hal::serial::SerialStats& ser = ins.port().stats();
  const hal::ins::ClockMappingStats& clk = ins.clock();
  return format(
      "  serial: %llu bytes in %llu reads, %llu full reads, %llu read errors, %llu "
      "hang-ups; INS clock: %llu observations, %llu rejected, %llu PPS edges, %llu "
      "PPS rejected\n",
      u64(ser.bytes_read), u64(ser.reads), u64(ser.full_reads), u64(ins.counters().read_errors),
      u64(ins.counters().hangups), u64(clk.observations), u64(clk.rejected_latency),
      u64(clk.pps_edges), u64(clk.pps_rejected));
}

std::string live_counts(const Sources& s) {
  return udp_counts(*s.live_lidar) +
         (s.live_can_ins != nullptr ? can_ins_counts(*s.live_can_ins) : serial_counts(*s.live_ins));
}

std::unique_ptr<Run> make_run(const ReplayRunOptions& o, pipeline::Pipeline& p,
                              const Sources& sources) {
  auto run = std::make_unique<Run>();
  run->p = &p;
  run->lidar = sources.lidar.get();
  run->ins = sources.ins.get();
  run->leap = o.pipeline.lidar.leap_seconds;
  run->lag_ns = o.watermark_lag_ns;
  run->virtual_clock = o.virtual_clock;
  run->live = o.live;
  run->tasks = o.tasks;
  run->stall_job = o.stall_map_job;
  run->stall_ns = o.stall_map_ns;
  run->notify = o.notify != nullptr && o.notify->enabled() ? o.notify : nullptr;
  return run;
}

void fill_results(Run& run, ReplayRunReport& rep) {
  rep.published = run.publisher.counts();
  rep.snapshot_hash = rep.pipeline->snapshot_hash();
  rep.snapshots = rep.pipeline->map().counters().publications;
  rep.latency_p50_ns = percentile(run.latencies, 0.50);
  rep.latency_p99_ns = percentile(run.latencies, 0.99);
  rep.latency_max_ns = percentile(run.latencies, 1.0);
}

// The data span (live: unbounded) and the latency record's capacity, at start-up.
DataSpan plan_span(const ReplayRunOptions& o, const Sources& sources, Run& run,
                   ReplayRunReport& rep) {
  const DataSpan span = o.live ? DataSpan{0, std::numeric_limits<TimeNs>::max()}
                               : data_span(*sources.feed, o, run.leap);
  const TimeNs map_period = o.tasks[static_cast<std::size_t>(TaskId::kMap)].period_ns;
  run.latencies.reserve(
      static_cast<std::size_t>((o.live ? kLiveLatencyWindowNs : span.end_gps - span.first_gps) /
                               map_period) +
      16);
  rep.data_seconds = o.live ? 0.0 : to_seconds(span.end_gps - span.first_gps);
  return span;
}

// The pipeline, with its global maps over the map folder's tile store when one is set.
// False with rep.error set (nothing started).
bool open_global(const ReplayRunOptions& o, ReplayRunReport& rep) {
  const auto cal = o.lidar_calibration ? o.lidar_calibration
                                       : hal::velodyne::default_calibration(o.pipeline.lidar.model);
  if (!cal) {
    rep.error = "no built-in calibration for the configured lidar model";
    return false;
  }
  if (!o.map_dir.empty()) {
    std::string err;
    rep.store = hal::FileTileStore::open(o.map_dir, err);
    if (!rep.store) {
      rep.error = "map folder: " + err;
      return false;
    }
  }
  try {
    rep.pipeline =
        std::make_unique<pipeline::Pipeline>(o.pipeline, *cal, 0.0, 0.0, rep.store.get());
  } catch (const std::invalid_argument& e) {
    rep.error = e.what();
    return false;
  }
  pipeline::GlobalStage& g = rep.pipeline->global();
  const std::string err =
      g.start(o.resume ? pipeline::GlobalStart::kResumeOrFresh : pipeline::GlobalStart::kFresh);
  if (!err.empty()) {
    rep.error = "map folder " + o.map_dir + ": " + err +
                (o.resume ? "" : " (--resume continues it; or choose another --out)");
    return false;
  }
  if (o.resume && !o.map_dir.empty()) {
    // Said on stderr at start-up: which checkpoint a restart continues, or that there was none.
    const auto what = [](bool resumed, std::uint64_t seq) {
      return resumed ? "checkpoint #" + std::to_string(seq) + " resumed"
                     : std::string("no checkpoint: fresh");
    };
    std::fprintf(stderr, "terrastatd: map folder %s: terrain %s, traversability %s\n",
                 o.map_dir.c_str(),
                 what(g.resumed_terrain(), g.terrain().checkpoint_sequence()).c_str(),
                 what(g.resumed_trav(), g.trav().checkpoint_sequence()).c_str());
  }
  return true;
}

// The transmitter's counters by cause, for the summary.
std::string can_counts(const CanCostPublisher& can) {
  const hal::CostTxCounters& c = can.transmitter();
  const cancost::LinkReport& l = can.transmitter_state().link();
  return format(
      "  can tx: %llu frames, %llu cycles planned, %llu completed, %llu deferred, %llu "
      "abandoned; refused: %llu no buffer (ENOBUFS), %llu would block, %llu bus-off, "
      "%llu link down, %llu errors; %u bus-off and %u link-down events; %llu jobs "
      "inhibited\n",
      u64(c.frames_sent), u64(c.cycles_planned), u64(c.cycles_completed), u64(c.cycles_deferred),
      u64(c.cycles_abandoned), u64(c.tx_no_buffer), u64(c.tx_would_block), u64(c.tx_bus_off),
      u64(c.tx_link_down), u64(c.tx_errors), l.bus_off_events, l.link_down_events,
      u64(can.inhibited_jobs()));
}

// 4. The end: last hand-overs and the local maps into the global maps, single-threaded;
// the final checkpoint; the CAN log committed.
void finish_run(const ReplayRunOptions& o, Run& run, CanCostPublisher* can,
                hal::AtomicFileSink* can_log, ReplayRunReport& rep) {
  if (run.gpio != nullptr) {
    run.gpio->safe_state();  // before the final checkpoint: nothing claims a valid map now
  }
  rep.pipeline->finish();
  // The final checkpoint: every cell of the run is in the map folder.
  if (rep.store && !rep.pipeline->global_checkpoint() && rep.error.empty()) {
    rep.error = "the final checkpoint of the global maps in " + o.map_dir + " failed";
  }
  fill_results(run, rep);
  if (can != nullptr) {
    (void)drain_can(run);
    rep.can_frames = can->counts().frames;
    rep.can_counts = can_counts(*can);
    if (can_log != nullptr) {
      rep.can_lines_lost = can->lines().refused() + run.can_log_failures;
      if (!can_log->commit() && rep.error.empty()) {
        rep.error = "writing " + o.can_log_path + " failed: " + can_log->error();
      }
    }
  }
  if (run.gpio != nullptr) {
    rep.gpio_counts = run.gpio->describe();
  }
}

}  // namespace

ReplayRunReport run_replay(const ReplayRunOptions& o) {
  ReplayRunReport rep;
  if (o.live && o.virtual_clock) {
    rep.error = "live input runs on the threaded executive only (no --virtual-clock)";
    return rep;
  }
  // 1. A replay's inputs, whole, into memory (the tasks never touch a file).
  Sources sources;
  if (!o.live && !load_replay(o, sources, rep)) {
    return rep;
  }
  // 2. Every map, ring and buffer; the global maps' folder opened (locked) and started.
  if (!open_global(o, rep)) {
    return rep;
  }
  // Live devices after the allocation: a missing one is an error with nothing started.
  if (o.live && !open_live(o, sources, rep)) {
    return rep;
  }
  auto run = make_run(o, *rep.pipeline, sources);
  const DataSpan span = plan_span(o, sources, *run, rep);
  std::unique_ptr<CanCostPublisher> can;
  std::unique_ptr<hal::AtomicFileSink> can_log;
  std::unique_ptr<CanSocketOutput> can_socket;
  if (!open_can(o, *run, can, can_log, can_socket, rep)) {
    return rep;
  }
  // GPIO roles: outputs requested in their safe state; the PPS line to the INS source.
  GpioRoles gpio;
  if (!gpio.open(o.gpio, &rep.error)) {
    return rep;
  }
  if (gpio.any()) {
    run->gpio = &gpio;
    if (sources.live_ins != nullptr && gpio.pps() != nullptr) {
      sources.live_ins_mut->set_pps(gpio.pps());
    }
  }
  // 3. Warm-up, then the tasks.
  warm_up(o.pipeline);
  const TimeNs wall0 = sched::Executive::now_ns();
  if (o.virtual_clock) {
    run_virtual(o, *run, span, rep);
  } else {
    run_threaded(o, *run, span, rep);
  }
  if (o.progress) {
    std::fputc('\n', stderr);
  }
  rep.wall_seconds = to_seconds(sched::Executive::now_ns() - wall0);
  finish_run(o, *run, can.get(), can_log.get(), rep);
  if (o.live) {
    rep.data_seconds = rep.wall_seconds;  // rates in the summary: per second of the run
    rep.live_counts = live_counts(sources);
  }
  return rep;
}

}  // namespace terrastat::firmware
