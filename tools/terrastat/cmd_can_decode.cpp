// terrastat can-decode: a candump -L log of the CAN cost-cell output, decoded as the
// vehicle controller would (core/cancost/rx): E2E checks, the region rebuilt over time,
// complete and partial snapshots, bus load; PNG per snapshot or a strip, CSV.
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "core/cancost/bus_time.hpp"
#include "core/cancost/region.hpp"
#include "core/cancost/rx/cost_receiver.hpp"
#include "core/cancost/wire/bits.hpp"
#include "core/cancost/wire/e2e.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/storage/atomic_file.hpp"
#include "tools/render/image.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/can_decode_images.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cc = terrastat::cancost;
namespace rx = terrastat::cancost::rx;
using terrastat::TimeNs;
namespace can_images = terrastat::cli::can_images;

struct Options {
  rx::ReceiverConfig rc;
  cc::BusRates rates;
  std::string prefix;  // empty: no files
  std::string input;   // the log's file name, for the images' titles
  bool png = false;
  bool strip = false;
  int px = 4;
  int max_png = 200;
};

struct Summary {
  std::uint64_t lines = 0;
  std::uint64_t malformed = 0;
  std::uint64_t committed = 0;
  std::uint64_t incomplete = 0;
  std::uint64_t stale = 0;
  TimeNs first_ns = 0;
  TimeNs last_ns = 0;
  std::uint64_t bits_total = 0;
  std::map<TimeNs, std::uint64_t> bits_per_window;  // 100 ms windows of log time
};

std::uint64_t frame_bits(const terrastat::hal::CanFrame& f, const cc::BusRates& rates) {
  cc::WireFrame w;
  w.id = f.id;
  w.extended = f.extended;
  w.fd = f.fd;
  w.len = f.len;
  std::memcpy(w.data, f.data.data(), sizeof w.data);
  if (!f.fd) {
    return cc::classic_exact_bits(w);
  }
  // FD: the data-phase bits in nominal-bit equivalents, from the worst case.
  const cc::WireBits b = cc::worst_bits(w);
  return b.nominal + (static_cast<std::uint64_t>(b.data) * rates.nominal_bps + rates.data_bps - 1) /
                         rates.data_bps;
}

// The receiver's clock in the vehicle time base: the first valid header page 0 ties the
// log's clock to the header's timestamp (a controller whose clock follows the vehicle's).
class VehicleClock {
 public:
  explicit VehicleClock(const rx::ReceiverConfig& rc) : rc_(rc) {}
  std::uint32_t now_ms(const terrastat::hal::CanFrame& f, TimeNs log_ns) {
    const std::int64_t log_ms = log_ns / terrastat::kNsPerMs;
    const std::uint32_t header_id = rc_.base_id + (rc_.fd ? cc::kFdIdOffset : 0U) + 1U;
    if (!synced_ && f.id == header_id && f.extended == rc_.extended_ids) {
      const auto* d = f.data.data();
      const bool ok = rc_.fd ? cc::p05_check(d, f.len, cc::data_id(cc::MessageKind::header))
                             : cc::p01_check(d, f.len, cc::data_id(cc::MessageKind::header));
      const unsigned shift = rc_.fd ? cc::kFdShift : 0U;
      if (ok && cc::get_bits(d, cc::header::kPage.start + shift, cc::header::kPage.len) == 0) {
        offset_ms_ = static_cast<std::int64_t>(cc::get_bits(
                         d, cc::header::kTimestampMs.start + shift, cc::header::kTimestampMs.len)) -
                     log_ms;
        synced_ = true;
      }
    }
    return static_cast<std::uint32_t>(log_ms + offset_ms_);
  }

 private:
  rx::ReceiverConfig rc_;
  bool synced_ = false;
  std::int64_t offset_ms_ = 0;
};

const char* result_name(rx::FrameResult r) {
  switch (r) {
    case rx::FrameResult::committed:
      return "complete";
    case rx::FrameResult::incomplete:
      return "partial";
    default:
      return "stale";
  }
}

struct Outputs {
  std::string snapshots_csv = "index,log_time_s,seq,timestamp_ms,result,pending_blocks,truncated\n";
  std::vector<terrastat::render::Image> strip;
  rx::RegionHeader strip_header;  // of the strip's last snapshot
  std::string cells_csv;
  int pngs = 0;
  bool ok = true;
};

void on_commit(const Options& o, const rx::CostReceiver& r, rx::FrameResult res, TimeNs log_ns,
               std::uint32_t now_ms, Summary& s, Outputs& out) {
  const auto& h = r.header();
  const std::uint64_t index = s.committed + s.incomplete + s.stale;
  char row[160];
  std::snprintf(row, sizeof row, "%" PRIu64 ",%.6f,%u,%u,%s,%u,%d\n", index,
                terrastat::to_seconds(log_ns), h.seq, h.timestamp_ms, result_name(res),
                h.pending_blocks, h.truncated ? 1 : 0);
  out.snapshots_csv += row;
  s.committed += res == rx::FrameResult::committed ? 1 : 0;
  s.incomplete += res == rx::FrameResult::incomplete ? 1 : 0;
  s.stale += res == rx::FrameResult::stale ? 1 : 0;
  if (res != rx::FrameResult::committed || o.prefix.empty()) {
    return;
  }
  if (o.png && out.pngs < o.max_png) {
    char name[64];
    std::snprintf(name, sizeof name, "-snap%05" PRIu64 ".png", s.committed);
    char what[96];
    std::snprintf(what, sizeof what, "CAN cost snapshot %" PRIu64 " (seq %u, t %.3f s)",
                  s.committed, h.seq, h.timestamp_ms * 1e-3);
    out.ok = out.ok && can_images::write_png_atomic(
                           can_images::region_figure(can_images::render_region(r, o.px), h, o.px,
                                                     what, o.input),
                           o.prefix + name);
    ++out.pngs;
  }
  if (o.strip && s.committed % 5 == 1 && out.strip.size() < 24) {
    out.strip.push_back(can_images::render_region(r, 2));
    out.strip_header = h;
  }
  // The last complete snapshot's cells, map frame.
  out.cells_csv = "i,j,x_m,y_m,code,cost,age_ms\n";
  cc::RegionPlacement p;
  p.origin_x_cm = h.origin_x_cm;
  p.origin_y_cm = h.origin_y_cm;
  p.heading_raw = h.heading_raw;
  for (std::uint32_t j = 0; j < h.ny; ++j) {
    for (std::uint32_t i = 0; i < h.nx; ++i) {
      double x = 0;
      double y = 0;
      cc::cell_centre_map(p, h.resolution_mm * 1e-3, static_cast<std::int32_t>(i),
                          static_cast<std::int32_t>(j), x, y);
      std::snprintf(row, sizeof row, "%u,%u,%.3f,%.3f,%u,%.4f,%u\n", i, j, x, y, r.code(i, j),
                    r.cost(i, j), r.age_ms(i, j, now_ms));
      out.cells_csv += row;
    }
  }
}

bool write_text(const std::string& path, const std::string& text) {
  terrastat::hal::AtomicFileSink sink(path);
  if (!sink.is_open() || !sink.write(std::as_bytes(std::span(text.data(), text.size()))) ||
      !sink.commit()) {
    std::fprintf(stderr, "can-decode: %s: %s\n", path.c_str(), sink.error().c_str());
    return false;
  }
  return true;
}

void print_summary(const std::string& path, const Summary& s, const rx::RxCounters& c,
                   const Options& o) {
  const double span_s = terrastat::to_seconds(s.last_ns - s.first_ns);
  std::uint64_t peak = 0;
  for (const auto& [w, bits] : s.bits_per_window) {
    peak = std::max(peak, bits);
  }
  std::printf("log:              %s (%" PRIu64 " lines, %" PRIu64 " malformed)\n", path.c_str(),
              s.lines, s.malformed);
  std::printf("frames:           %u ours, %u other identifiers\n", c.frames - c.not_ours,
              c.not_ours);
  std::printf(
      "E2E failures:     %u CRC, %u repeated, %u out of order, %u lost (counter gaps), "
      "%u wrong length\n",
      c.crc_errors, c.repeated, c.out_of_order, c.lost_frames, c.bad_length);
  std::printf("other refusals:   %u wrong snapshot, %u bad values\n", c.wrong_snapshot,
              c.bad_values);
  std::printf("snapshots:        %" PRIu64 " complete, %" PRIu64 " partial, %" PRIu64
              " stale (%u region CRC mismatches)\n",
              s.committed, s.incomplete, s.stale, c.crc_mismatches);
  std::printf(
      "bus load:         %.2f %% mean over %.3f s, %.2f %% peak 100 ms window (%s)\n",
      span_s > 0 ? 100.0 * static_cast<double>(s.bits_total) / (span_s * o.rates.nominal_bps) : 0.0,
      span_s, 100.0 * static_cast<double>(peak) / (0.1 * o.rates.nominal_bps),
      o.rc.fd ? "FD: worst-case bits" : "exact stuffed bits");
}

int usage(bool help) {
  std::puts(
      "usage: terrastat can-decode LOG [--config FILE] [--fd] [--base-id N] [--extended]\n"
      "         [--bit-rate N] [--data-bit-rate N] [--max-age-ms N]\n"
      "         [--out PREFIX [--png] [--strip] [--px N]]\n"
      "Decodes a candump -L log of the cost-cell output as the vehicle controller would:\n"
      "E2E CRC and alive counters, the region rebuilt over time, only complete snapshots\n"
      "shown. Prints a summary (snapshots complete/partial/stale, E2E failures, bus load).\n"
      "With --out: PREFIX-snapshots.csv (one row per commit), PREFIX-cells.csv (the last\n"
      "complete snapshot), --png PREFIX-snapNNNNN.png per snapshot, --strip PREFIX-strip.png.\n"
      "Exit 0 when every line was a frame (whatever the frames held), 1 on an unreadable\n"
      "file, a line that is no candump -L frame (counted; nothing written) or a failed\n"
      "write, 2 on bad options.");
  return help ? 0 : 2;
}

bool parse_options(terrastat::cli::Args& a, Options& o) {
  cc::CanOutputConfig cfg;
  if (const auto path = a.value("--config")) {
    auto r = terrastat::config::load_file(*path);
    if (!r.error.empty()) {
      std::fprintf(stderr, "can-decode: %s\n", r.error.c_str());
      return false;
    }
    cfg = r.config.can_output.protocol;
  }
  o.rc.fd = cfg.fd || a.flag("--fd");
  o.rc.extended_ids = cfg.extended_ids || a.flag("--extended");
  o.rc.base_id = static_cast<std::uint32_t>(a.number_or("--base-id", cfg.base_id));
  o.rc.max_age_ms = static_cast<std::uint32_t>(a.number_or("--max-age-ms", 500));
  o.rates.nominal_bps = static_cast<std::uint32_t>(a.number_or("--bit-rate", cfg.bit_rate));
  o.rates.data_bps = static_cast<std::uint32_t>(a.number_or("--data-bit-rate", cfg.data_bit_rate));
  o.px = static_cast<int>(a.number_or("--px", 4));
  o.prefix = a.value_or("--out", "");
  o.png = a.flag("--png");
  o.strip = a.flag("--strip");
  if (!a.ok() || o.px < 1 || o.px > 32 || o.rates.nominal_bps < 1000 || o.rates.data_bps < 1000 ||
      ((o.png || o.strip) && o.prefix.empty())) {
    std::fprintf(stderr, "can-decode: %s\n",
                 a.ok() ? "bad --px, bit rate, or --png/--strip without --out" : a.error().c_str());
    return false;
  }
  return true;
}

// One line of the log: its bits on the wire counted, its frame given to the receiver, a
// snapshot the receiver completed (or refused) recorded.
void decode_line(const std::string& line, const Options& o, rx::CostReceiver& receiver,
                 VehicleClock& clock, Summary& s, Outputs& out) {
  ++s.lines;
  terrastat::hal::CandumpRecord rec;
  if (line.empty() || !terrastat::hal::parse_candump_line(line, rec) || rec.frame.rtr) {
    s.malformed += line.empty() ? 0U : 1U;
    return;
  }
  s.first_ns = s.lines == 1 || s.first_ns == 0 ? rec.realtime_ns : s.first_ns;
  s.last_ns = rec.realtime_ns;
  const std::uint64_t bits = frame_bits(rec.frame, o.rates);
  s.bits_total += bits;
  s.bits_per_window[rec.realtime_ns / (100 * terrastat::kNsPerMs)] += bits;
  const std::uint32_t now = clock.now_ms(rec.frame, rec.realtime_ns);
  const auto res = receiver.on_frame(rec.frame.id, rec.frame.extended, rec.frame.fd,
                                     rec.frame.data.data(), rec.frame.len, now);
  if (res == rx::FrameResult::committed || res == rx::FrameResult::incomplete ||
      res == rx::FrameResult::stale) {
    on_commit(o, receiver, res, rec.realtime_ns, now, s, out);
  }
}

int can_decode_body(std::span<const std::string_view> argv, terrastat::cli::Report& report) {
  terrastat::cli::Args a(
      argv,
      {"--config", "--base-id", "--max-age-ms", "--bit-rate", "--data-bit-rate", "--out", "--px"},
      {"--help", "--fd", "--extended", "--png", "--strip"});
  if (a.flag("--help") || a.positional().size() != 1) {
    return usage(a.flag("--help"));
  }
  Options o;
  if (!parse_options(a, o)) {
    return 2;
  }
  const std::string& path = a.positional()[0];
  o.input =
      path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "can-decode: cannot open %s\n", path.c_str());
    return 1;
  }
  auto receiver = std::make_unique<rx::CostReceiver>();  // ~26 KB: not on the stack
  receiver->init(o.rc);
  VehicleClock clock(o.rc);
  Summary s;
  Outputs out;
  std::string line;
  while (std::getline(in, line)) {
    decode_line(line, o, *receiver, clock, s, out);
  }
  if (in.bad()) {
    std::fprintf(stderr, "can-decode: reading %s failed\n", path.c_str());
    return 1;
  }
  print_summary(path, s, receiver->counters(), o);
  report.field("lines", s.lines);
  report.field("malformed", s.malformed);
  report.field("snapshots_complete", s.committed);
  report.field("snapshots_partial", s.incomplete);
  report.field("snapshots_stale", s.stale);
  if (s.malformed > 0) {
    std::fprintf(stderr,
                 "can-decode: %s: %" PRIu64 " lines are no candump -L frame; nothing written\n",
                 path.c_str(), s.malformed);
    return 1;
  }
  if (!o.prefix.empty()) {
    out.ok = out.ok && write_text(o.prefix + "-snapshots.csv", out.snapshots_csv);
    out.ok =
        out.ok && (out.cells_csv.empty() || write_text(o.prefix + "-cells.csv", out.cells_csv));
    out.ok = out.ok && (!o.strip || can_images::write_strip(out.strip, out.strip_header, o.input,
                                                            o.prefix + "-strip.png"));
  }
  return out.ok ? 0 : 1;
}

}  // namespace

// Registered by hand: the command's name has a hyphen, which TERRASTAT_COMMAND's identifier
// pasting cannot take.
namespace {
[[maybe_unused]] const bool kRegisteredCanDecode = terrastat::cli::register_command(
    {"can-decode", "decode a candump log of the CAN cost output as the controller would",
     [](std::span<const std::string_view> argv) {
       return terrastat::cli::run_with_stdout_gate("can-decode", argv, &can_decode_body);
     }});
}  // namespace
