#include "firmware/outputs.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "firmware/pipeline_setup.hpp"
#include "firmware/sd_notify.hpp"
#include "firmware/summary_format.hpp"
#include "hal/storage/atomic_file.hpp"

namespace terrastat::firmware {
namespace {

// Gathers small writes into 1 MiB ones (the map writers emit one record at a time).
class BufferedSink final : public ByteSink {
 public:
  explicit BufferedSink(ByteSink& inner) : inner_(inner) { buf_.reserve(kSize); }
  bool write(std::span<const std::byte> data) noexcept override {
    if (buf_.size() + data.size() > kSize && !flush()) {
      return false;
    }
    if (data.size() >= kSize) {
      return inner_.write(data);
    }
    buf_.insert(buf_.end(), data.begin(), data.end());  // within the reserved capacity
    return true;
  }
  bool flush() noexcept {
    const bool ok = buf_.empty() || inner_.write(buf_);
    buf_.clear();
    return ok;
  }

 private:
  static constexpr std::size_t kSize = std::size_t{1} << 20U;
  ByteSink& inner_;
  std::vector<std::byte> buf_;
};

template <class Save>
std::string save_file(const std::string& path, Save save) {
  hal::AtomicFileSink file(path);
  BufferedSink sink(file);
  if (!save(sink) || !sink.flush() || !file.commit()) {
    return "saving " + path + " failed: " + file.error();
  }
  return {};
}

// One map's tile figures and its drops by cause (TileDrop), so nothing is lost unsaid.
void tile_line(const char* name, std::uint64_t kept, const TileCounters& c, std::size_t known,
               std::size_t resident, std::ostringstream& s) {
  s << format(
      "  %-7s %llu cells kept in %zu tiles (%zu resident), %llu evictions, %llu tile "
      "writes, %llu reads; dropped: %llu pool exhausted, %llu store write failed, "
      "%llu store read failed, %llu directory full, %llu invalid\n",
      name, u64(kept), known, resident, u64(c.evictions), u64(c.tile_writes), u64(c.tile_reads),
      u64(c.dropped_by(TileDrop::kPoolExhausted)), u64(c.dropped_by(TileDrop::kStoreWriteFailed)),
      u64(c.dropped_by(TileDrop::kStoreReadFailed)), u64(c.dropped_by(TileDrop::kDirectoryFull)),
      u64(c.dropped_by(TileDrop::kInvalid)));
}

void global_lines(const pipeline::GlobalStage& g, std::ostringstream& s) {
  tile_line("global:", g.terrain().absorbed(), g.terrain().counters(), g.terrain().known_tiles(),
            g.terrain().resident_tiles(), s);
  tile_line("trav:", g.trav().fused(), g.trav().counters(), g.trav().known_tiles(),
            g.trav().resident_tiles(), s);
  const auto& c = g.counters();
  s << format("  checkpoints: %llu committed, %llu failed%s (terrain #%llu, trav #%llu)\n",
              u64(c.checkpoints), u64(c.checkpoint_failures),
              g.has_store() ? "" : ", no map folder (RAM only)",
              u64(g.terrain().checkpoint_sequence()), u64(g.trav().checkpoint_sequence()));
}

// systemd's notifications (sd_notify.hpp) and the watchdog gate, by cause.
void notify_line(const RunReport& r, const RunOptions& o, std::ostringstream& s) {
  if (o.notify == nullptr || !o.notify->enabled()) {
    s << "  systemd: off (no NOTIFY_SOCKET)\n";
    return;
  }
  const NotifyCounts n = o.notify->counts();
  s << format(
      "  systemd: %llu notifications sent, %llu queue full, %llu no listener, %llu "
      "other errors; watchdog interval %.3f s: %llu pings, %llu withheld\n",
      u64(n.sent), u64(n.queue_full), u64(n.no_listener), u64(n.other_errors),
      static_cast<double>(o.notify->watchdog_interval_ns()) * 1e-9, u64(r.watchdog_pings),
      u64(r.watchdog_withheld));
}

// The "rates and counts" part of the summary: every stage's counters by cause.
void map_lines(const RunReport& r, const RunOptions& o, std::ostringstream& s);

void counts_lines(const RunReport& r, const RunOptions& o, std::ostringstream& s) {
  const pipeline::Pipeline& p = *r.pipeline;
  const auto& lc = p.lidar().counters();
  const auto& dc = p.lidar().decoder();
  const auto& gate = p.ins().gate();
  s << "\nrates and counts\n" << r.live_counts;
  s << format(
      "  lidar:  %llu data packets (%.0f /s), %llu position packets, %llu bad stamps, "
      "%llu decoded packets\n",
      u64(lc.data_packets),
      r.data_seconds > 0 ? static_cast<double>(lc.data_packets) / r.data_seconds : 0.0,
      u64(lc.position_packets), u64(lc.bad_stamp), u64(dc.packets));
  const auto& po = p.lidar().packet_order();
  s << format(
      "  lidar order: dropped %llu duplicates, %llu overtaken, %llu held at a clock "
      "jump; ~%llu lost; %llu silences, %llu clock jumps back\n",
      u64(po.duplicates), u64(po.out_of_order), u64(po.held_at_jump), u64(po.lost_packets),
      u64(po.silences), u64(po.clock_jumps_back));
  // The assembler's drops: a map task too far behind leaves no free scan buffer, and the
  // packets decoded meanwhile are lost with a count here, not silently.
  const auto& ac = p.lidar().assembler();
  s << format(
      "  scans:  %llu assembled; dropped: %llu with the scan ring full, %llu packets with no "
      "free scan buffer, %llu returns past a buffer's capacity\n",
      u64(ac.scans_published), u64(ac.scans_rejected), u64(ac.no_free_slot), u64(ac.points_lost));
  s << format(
      "  ins:    %llu messages, %llu poses accepted, rejected: %llu status, %llu range, "
      "%llu no sigma, %llu time, %llu ring full\n",
      u64(p.ins().counters().messages), u64(gate.accepted), u64(gate.rejected_status),
      u64(gate.rejected_out_of_range), u64(gate.rejected_no_sigma),
      u64(gate.rejected_time_backwards), u64(gate.rejected_history));
  const auto& fr = p.ins().framer();
  s << format(
      "  ins framing: %llu binary + %llu ASCII frames, dropped: %llu CRC errors, "
      "%llu length errors, %llu ASCII format errors, %llu garbage bytes\n",
      u64(fr.frames_binary), u64(fr.frames_ascii), u64(fr.crc_errors), u64(fr.length_errors),
      u64(fr.ascii_format_errors), u64(fr.garbage_bytes));
  map_lines(r, o, s);
}

// The map, rings, global maps, output and CAN counters of the summary.
void map_lines(const RunReport& r, const RunOptions& o, std::ostringstream& s) {
  const pipeline::Pipeline& p = *r.pipeline;
  const auto& mc = p.map().counters();
  s << format(
      "  map:    %llu scans ingested, %llu dropped without pose, %llu empty, %llu returns "
      "mapped (%llu out of range, %llu out of band, %llu outside), %llu snapshots\n",
      u64(mc.scans_ingested), u64(mc.scans_no_pose), u64(mc.scans_empty), u64(mc.ingest.accepted),
      u64(mc.ingest.out_of_range), u64(mc.ingest.out_of_band), u64(mc.ingest.outside_map),
      u64(mc.publications));
  s << format(
      "  rings:  refused scans %llu, poses %llu, terrain hand-overs %llu, trav "
      "hand-overs %llu\n",
      u64(p.scan_ring().refused()), u64(p.pose_ring().refused()), u64(p.cell_ring().refused()),
      u64(p.trav_ring().refused()));
  global_lines(p.global(), s);
  s << format(
      "  output: %llu snapshots to the publisher: %llu valid, %llu invalid, %llu "
      "stale; latency scan -> snapshot p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
      u64(r.published.published), u64(r.published.valid), u64(r.published.invalid),
      u64(r.published.stale), static_cast<double>(r.latency_p50_ns) * 1e-6,
      static_cast<double>(r.latency_p99_ns) * 1e-6, static_cast<double>(r.latency_max_ns) * 1e-6);
  if (!o.can_log_path.empty()) {
    s << format("  can:    %llu cost-cell frames -> %s (%llu lines lost)\n", u64(r.can_frames),
                o.can_log_path.c_str(), u64(r.can_lines_lost));
  } else if (o.can_socket) {
    s << format("  can:    %llu cost-cell frames -> SocketCAN %s\n", u64(r.can_frames),
                o.can_section.interface.c_str());
  }
  s << r.can_counts << r.gpio_counts;
}

// "health at the end": sensors, map, output, tasks, memory, allocations, the hash.
void health_lines(const RunReport& r, std::uint64_t misses, std::ostringstream& s) {
  const pipeline::Pipeline& p = *r.pipeline;
  const std::uint32_t f = p.last_flags();
  s << "\nhealth at the end\n";
  s << "  ins:    " << ((f & pipeline::kSnapshotNoPose) != 0U ? "stale (no pose)" : "ok")
    << ", last INS status " << p.ins().last_status() << "\n";
  s << "  lidar:  " << ((f & pipeline::kSnapshotNoLidar) != 0U ? "stale (no scan)" : "ok")
    << ", PPS " << static_cast<int>(p.lidar().pps()) << " (2 = locked)\n";
  s << "  map:    " << ((f & pipeline::kSnapshotValid) != 0U ? "valid" : "not valid") << "\n";
  if (r.published.invalidations > 0) {
    s << "  output invalidated at shutdown (" << r.published.invalidations << " cost-task jobs)\n";
  }
  s << format("  tasks:  %llu deadline misses, %llu stuck-task reports\n", u64(misses),
              u64(r.stuck_reports));
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  s << format("  memory: %.1f MiB peak resident; planned %s\n",
              static_cast<double>(u.ru_maxrss) / 1024.0, memory_plan_line(r.memory_plan).c_str());
  if (r.allocations_counted) {
    s << "  alloc:  " << r.allocations_after_init << " heap allocations after init complete\n";
  }
  s << format("  hash:   %016llx over %llu published snapshots\n", u64(r.snapshot_hash),
              u64(r.snapshots));
}

// What ran: input, clock, data span and the task table; returns the total deadline misses.
std::uint64_t summary_head(std::ostringstream& s, const RunReport& r, const RunOptions& o) {
  s << "terrastatd run summary\n======================\n";
  if (o.live) {
    s << "input:      live: Velodyne UDP " << o.live_input.lidar_address << ":"
      << o.live_input.lidar_data_port << "/" << o.live_input.lidar_position_port;
    if (o.live_input.ins_source == "can") {
      s << ", INS over CAN on " << o.live_input.ins_can_interface << "\n";
    } else {
      s << ", NovAtel serial " << o.live_input.ins_device << " at " << o.live_input.ins_baud
        << " bit/s\n";
    }
  } else {
    s << "input:      " << o.pcap_path << " (Velodyne), " << o.ins_path << " (NovAtel)\n";
  }
  s << "clock:      "
    << (o.virtual_clock ? "virtual (deterministic, modelled job costs)"
                        : (r.realtime ? "threaded 1x, SCHED_FIFO, memory locked"
                                      : "threaded 1x, NOT real-time (allowed)"))
    << "\n";
  s << format("data:       %.1f s replayed in %.2f s wall (%.1fx)%s\n", r.data_seconds,
              r.wall_seconds, r.wall_seconds > 0 ? r.data_seconds / r.wall_seconds : 0.0,
              r.stopped_by_signal ? ", stopped by signal" : "");
  s << "\ntasks (priority, period, jobs, misses, overruns, skipped, WCET, p99 exec)\n";
  std::uint64_t misses = 0;
  for (const TaskFigures& t : r.tasks) {
    s << format(
        "  %-10s prio %2d  %6.1f ms  %8llu jobs  %4llu misses  %4llu overruns  %4llu "
        "skipped  WCET %8.1f us  p99 %8.1f us\n",
        t.name.c_str(), t.priority, static_cast<double>(t.period_ns) * 1e-6, u64(t.jobs),
        u64(t.misses), u64(t.overruns), u64(t.skipped), static_cast<double>(t.wcet_ns) * 1e-3,
        static_cast<double>(t.p99_exec_ns) * 1e-3);
    misses += t.misses;
  }
  if (!o.virtual_clock && r.data_seconds > 0.0) {
    // What the run cost on the executive, every thread from creation to exit (jobs, the
    // executive's own work, the global worker): the figure to set against the stages'.
    TimeNs tasks_cpu = 0;
    for (const TaskFigures& t : r.tasks) {
      tasks_cpu += t.thread_cpu_ns;
    }
    const double per_s = 100.0 / (r.data_seconds * 1e9);
    s << format(
        "  cpu:       %.2f %% of one core over the data (task threads %.2f %%, global "
        "worker %.2f %%)\n",
        static_cast<double>(tasks_cpu + r.worker_cpu_ns) * per_s,
        static_cast<double>(tasks_cpu) * per_s, static_cast<double>(r.worker_cpu_ns) * per_s);
    if (r.abandoned_tasks > 0) {
      // A thread's CPU time is read as it exits: one stop() left behind has none to add.
      s << format("  cpu:       %u task threads abandoned by stop(), not counted above\n",
                  r.abandoned_tasks);
    }
  }
  return misses;
}

}  // namespace

std::string save_maps(pipeline::Pipeline& p, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return "cannot create " + dir + ": " + ec.message();
  }
  std::string err;
  const auto terrain = p.global().dense_terrain(err);
  if (!terrain) {
    return "terrain.tstat: " + err;
  }
  // The map frame's geodetic origin (the INS's first accepted fix) goes into both files.
  const MapGeodeticOrigin geodetic = p.ins().geodetic_origin();
  err = save_file(dir + "/terrain.tstat",
                  [&](ByteSink& s) { return save_terrain_map(*terrain, s, geodetic); });
  if (!err.empty()) {
    return err;
  }
  const auto trav = p.global().dense_trav(err);
  if (!trav) {
    return "traversability.tstat: " + err;
  }
  return save_file(dir + "/traversability.tstat",
                   [&](ByteSink& s) { return save_trav_map(*trav, s, geodetic); });
}

std::string write_summary(const RunReport& r, const RunOptions& o, const std::string& path) {
  std::ostringstream s;
  const std::uint64_t misses = summary_head(s, r, o);
  counts_lines(r, o, s);
  health_lines(r, misses, s);
  notify_line(r, o, s);
  const std::string text = s.str();
  std::fputs(text.c_str(), stdout);
  if (path.empty()) {
    return {};
  }
  hal::AtomicFileSink file(path);
  if (!file.write(std::as_bytes(std::span<const char>(text.data(), text.size()))) ||
      !file.commit()) {
    return "writing " + path + " failed: " + file.error();
  }
  return {};
}

}  // namespace terrastat::firmware
