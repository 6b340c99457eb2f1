#include "firmware/outputs.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "firmware/sd_notify.hpp"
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
  char line[512];
  std::snprintf(line, sizeof line,
                "  %-7s %llu cells kept in %zu tiles (%zu resident), %llu evictions, %llu tile "
                "writes, %llu reads; dropped: %llu pool exhausted, %llu store write failed, "
                "%llu store read failed, %llu directory full, %llu invalid\n",
                name, static_cast<unsigned long long>(kept), known, resident,
                static_cast<unsigned long long>(c.evictions),
                static_cast<unsigned long long>(c.tile_writes),
                static_cast<unsigned long long>(c.tile_reads),
                static_cast<unsigned long long>(c.dropped_by(TileDrop::kPoolExhausted)),
                static_cast<unsigned long long>(c.dropped_by(TileDrop::kStoreWriteFailed)),
                static_cast<unsigned long long>(c.dropped_by(TileDrop::kStoreReadFailed)),
                static_cast<unsigned long long>(c.dropped_by(TileDrop::kDirectoryFull)),
                static_cast<unsigned long long>(c.dropped_by(TileDrop::kInvalid)));
  s << line;
}

void global_lines(const pipeline::GlobalStage& g, std::ostringstream& s) {
  tile_line("global:", g.terrain().absorbed(), g.terrain().counters(), g.terrain().known_tiles(),
            g.terrain().resident_tiles(), s);
  tile_line("trav:", g.trav().fused(), g.trav().counters(), g.trav().known_tiles(),
            g.trav().resident_tiles(), s);
  const auto& c = g.counters();
  char line[256];
  std::snprintf(line, sizeof line,
                "  checkpoints: %llu committed, %llu failed%s (terrain #%llu, trav #%llu)\n",
                static_cast<unsigned long long>(c.checkpoints),
                static_cast<unsigned long long>(c.checkpoint_failures),
                g.has_store() ? "" : ", no map folder (RAM only)",
                static_cast<unsigned long long>(g.terrain().checkpoint_sequence()),
                static_cast<unsigned long long>(g.trav().checkpoint_sequence()));
  s << line;
}

// systemd's notifications (sd_notify.hpp) and the watchdog gate, by cause.
void notify_line(const ReplayRunReport& r, const ReplayRunOptions& o, std::ostringstream& s) {
  if (o.notify == nullptr || !o.notify->enabled()) {
    s << "  systemd: off (no NOTIFY_SOCKET)\n";
    return;
  }
  const NotifyCounts n = o.notify->counts();
  char line[320];
  std::snprintf(line, sizeof line,
                "  systemd: %llu notifications sent, %llu queue full, %llu no listener, %llu "
                "other errors; watchdog interval %.3f s: %llu pings, %llu withheld\n",
                static_cast<unsigned long long>(n.sent),
                static_cast<unsigned long long>(n.queue_full),
                static_cast<unsigned long long>(n.no_listener),
                static_cast<unsigned long long>(n.other_errors),
                static_cast<double>(o.notify->watchdog_interval_ns()) * 1e-9,
                static_cast<unsigned long long>(r.watchdog_pings),
                static_cast<unsigned long long>(r.watchdog_withheld));
  s << line;
}

// The "rates and counts" part of the summary: every stage's counters by cause.
void map_lines(const ReplayRunReport& r, const ReplayRunOptions& o, std::ostringstream& s);

void counts_lines(const ReplayRunReport& r, const ReplayRunOptions& o, std::ostringstream& s) {
  const pipeline::Pipeline& p = *r.pipeline;
  const auto& lc = p.lidar().counters();
  const auto& dc = p.lidar().decoder();
  const auto& gate = p.ins().gate();
  char line[256];
  s << "\nrates and counts\n" << r.live_counts;
  std::snprintf(line, sizeof line,
                "  lidar:  %llu data packets (%.0f /s), %llu position packets, %llu bad stamps, "
                "%llu decoded packets\n",
                static_cast<unsigned long long>(lc.data_packets),
                r.data_seconds > 0 ? static_cast<double>(lc.data_packets) / r.data_seconds : 0.0,
                static_cast<unsigned long long>(lc.position_packets),
                static_cast<unsigned long long>(lc.bad_stamp),
                static_cast<unsigned long long>(dc.packets));
  s << line;
  const auto& po = p.lidar().packet_order();
  std::snprintf(line, sizeof line,
                "  lidar order: dropped %llu duplicates, %llu overtaken, %llu held at a clock "
                "jump; ~%llu lost; %llu silences, %llu clock jumps back\n",
                static_cast<unsigned long long>(po.duplicates),
                static_cast<unsigned long long>(po.out_of_order),
                static_cast<unsigned long long>(po.held_at_jump),
                static_cast<unsigned long long>(po.lost_packets),
                static_cast<unsigned long long>(po.silences),
                static_cast<unsigned long long>(po.clock_jumps_back));
  s << line;
  std::snprintf(line, sizeof line,
                "  ins:    %llu messages, %llu poses accepted, rejected: %llu status, %llu range, "
                "%llu no sigma, %llu time, %llu ring full\n",
                static_cast<unsigned long long>(p.ins().counters().messages),
                static_cast<unsigned long long>(gate.accepted),
                static_cast<unsigned long long>(gate.rejected_status),
                static_cast<unsigned long long>(gate.rejected_out_of_range),
                static_cast<unsigned long long>(gate.rejected_no_sigma),
                static_cast<unsigned long long>(gate.rejected_time_backwards),
                static_cast<unsigned long long>(gate.rejected_history));
  s << line;
  const auto& fr = p.ins().framer();
  std::snprintf(line, sizeof line,
                "  ins framing: %llu binary + %llu ASCII frames, dropped: %llu CRC errors, "
                "%llu length errors, %llu ASCII format errors, %llu garbage bytes\n",
                static_cast<unsigned long long>(fr.frames_binary),
                static_cast<unsigned long long>(fr.frames_ascii),
                static_cast<unsigned long long>(fr.crc_errors),
                static_cast<unsigned long long>(fr.length_errors),
                static_cast<unsigned long long>(fr.ascii_format_errors),
                static_cast<unsigned long long>(fr.garbage_bytes));
  s << line;
  map_lines(r, o, s);
}

// The map, rings, global maps, output and CAN counters of the summary.
void map_lines(const ReplayRunReport& r, const ReplayRunOptions& o, std::ostringstream& s) {
  const pipeline::Pipeline& p = *r.pipeline;
  const auto& mc = p.map().counters();
  char line[256];
  std::snprintf(line, sizeof line,
                "  map:    %llu scans ingested, %llu dropped without pose, %llu returns mapped "
                "(%llu out of range, %llu out of band, %llu outside), %llu snapshots\n",
                static_cast<unsigned long long>(mc.scans_ingested),
                static_cast<unsigned long long>(mc.scans_no_pose),
                static_cast<unsigned long long>(mc.ingest.accepted),
                static_cast<unsigned long long>(mc.ingest.out_of_range),
                static_cast<unsigned long long>(mc.ingest.out_of_band),
                static_cast<unsigned long long>(mc.ingest.outside_map),
                static_cast<unsigned long long>(mc.publications));
  s << line;
  std::snprintf(line, sizeof line,
                "  rings:  refused scans %llu, poses %llu, terrain hand-overs %llu, trav "
                "hand-overs %llu\n",
                static_cast<unsigned long long>(p.scan_ring().refused()),
                static_cast<unsigned long long>(p.pose_ring().refused()),
                static_cast<unsigned long long>(p.cell_ring().refused()),
                static_cast<unsigned long long>(p.trav_ring().refused()));
  s << line;
  global_lines(p.global(), s);
  std::snprintf(line, sizeof line,
                "  output: %llu snapshots to the publisher: %llu valid, %llu invalid, %llu "
                "stale; latency scan -> snapshot p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
                static_cast<unsigned long long>(r.published.published),
                static_cast<unsigned long long>(r.published.valid),
                static_cast<unsigned long long>(r.published.invalid),
                static_cast<unsigned long long>(r.published.stale),
                static_cast<double>(r.latency_p50_ns) * 1e-6,
                static_cast<double>(r.latency_p99_ns) * 1e-6,
                static_cast<double>(r.latency_max_ns) * 1e-6);
  s << line;
  if (!o.can_log_path.empty()) {
    std::snprintf(line, sizeof line, "  can:    %llu cost-cell frames -> %s (%llu lines lost)\n",
                  static_cast<unsigned long long>(r.can_frames), o.can_log_path.c_str(),
                  static_cast<unsigned long long>(r.can_lines_lost));
    s << line;
  } else if (o.can_socket) {
    std::snprintf(line, sizeof line, "  can:    %llu cost-cell frames -> SocketCAN %s\n",
                  static_cast<unsigned long long>(r.can_frames), o.can_section.interface.c_str());
    s << line;
  }
  s << r.can_counts << r.gpio_counts;
}

// "health at the end": sensors, map, output, tasks, memory, allocations, the hash.
void health_lines(const ReplayRunReport& r, std::uint64_t misses, std::ostringstream& s) {
  const pipeline::Pipeline& p = *r.pipeline;
  char line[256];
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
  std::snprintf(line, sizeof line, "  tasks:  %llu deadline misses, %llu stuck-task reports\n",
                static_cast<unsigned long long>(misses),
                static_cast<unsigned long long>(r.stuck_reports));
  s << line;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::snprintf(line, sizeof line, "  memory: %.1f MiB peak resident\n",
                static_cast<double>(u.ru_maxrss) / 1024.0);
  s << line;
  if (r.allocations_counted) {
    s << "  alloc:  " << r.allocations_after_init << " heap allocations after init complete\n";
  }
  std::snprintf(line, sizeof line, "  hash:   %016llx over %llu published snapshots\n",
                static_cast<unsigned long long>(r.snapshot_hash),
                static_cast<unsigned long long>(r.snapshots));
  s << line;
}

// What ran: input, clock, data span and the task table; returns the total deadline misses.
std::uint64_t summary_head(std::ostringstream& s, const ReplayRunReport& r,
                           const ReplayRunOptions& o) {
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
  char line[256];
  std::snprintf(line, sizeof line, "data:       %.1f s replayed in %.2f s wall (%.1fx)%s\n",
                r.data_seconds, r.wall_seconds,
                r.wall_seconds > 0 ? r.data_seconds / r.wall_seconds : 0.0,
                r.stopped_by_signal ? ", stopped by signal" : "");
  s << line;
  s << "\ntasks (priority, period, jobs, misses, overruns, skipped, WCET, p99 exec)\n";
  std::uint64_t misses = 0;
  for (const TaskFigures& t : r.tasks) {
    std::snprintf(
        line, sizeof line,
        "  %-10s prio %2d  %6.1f ms  %8llu jobs  %4llu misses  %4llu overruns  %4llu "
        "skipped  WCET %8.1f us  p99 %8.1f us\n",
        t.name.c_str(), t.priority, static_cast<double>(t.period_ns) * 1e-6,
        static_cast<unsigned long long>(t.jobs), static_cast<unsigned long long>(t.misses),
        static_cast<unsigned long long>(t.overruns), static_cast<unsigned long long>(t.skipped),
        static_cast<double>(t.wcet_ns) * 1e-3, static_cast<double>(t.p99_exec_ns) * 1e-3);
    s << line;
    misses += t.misses;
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

std::string write_summary(const ReplayRunReport& r, const ReplayRunOptions& o,
                          const std::string& path) {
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
