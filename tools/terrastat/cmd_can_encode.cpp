// terrastat can-encode: the frames the cost transmitter would send for a traversability map
// file (or a random layer) along a straight or turning drive, as a candump -L log, with the
// bus load they cause and the cells per second the budget carries.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "core/cancost/cost_encoder.hpp"
#include "core/cancost/trav_snapshot.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/cost_transmitter.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/storage/file_source.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cc = terrastat::cancost;
using terrastat::TimeNs;

// Cells of a map, in the snapshot's row-major layout.
struct SourceCells {
  std::vector<float> p;
  std::vector<cc::CellClass> cls;
  cc::CostSnapshot snap;
};

bool from_map_file(const std::string& path, double lethal_p, SourceCells& out, std::string& err) {
  terrastat::hal::FileSource src(path);
  if (!src.is_open()) {
    err = "cannot open " + path;
    return false;
  }
  const auto loaded = terrastat::load_trav_map(src);
  if (!loaded.map) {
    err = path + ": " + loaded.error;
    return false;
  }
  const auto& g = loaded.map->grid();
  const auto cells = loaded.map->cells();
  out.p.resize(cells.size());
  out.cls.resize(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    out.p[k] = static_cast<float>(cells[k].tau);
    out.cls[k] = !cells[k].known()          ? cc::CellClass::unknown
                 : cells[k].tau >= lethal_p ? cc::CellClass::lethal
                                            : cc::CellClass::cost;
  }
  out.snap.nx = g.nx;
  out.snap.ny = g.ny;
  out.snap.origin_x = g.origin.x;
  out.snap.origin_y = g.origin.y;
  out.snap.resolution_m = g.resolution_m;
  out.snap.layout = cc::SnapshotLayout::row_major;
  // The cells themselves: without these spans the encoder saw an empty snapshot and sent
  // every cell of a map file as unknown (only --random, through snapshot_from_layer, set them).
  out.snap.p_obstacle = out.p;
  out.snap.cls = out.cls;
  return true;
}

// A 100 m square at 0.4 m: flat ground with random round obstacles, some unknown patches.
void random_layer(unsigned seed, double lethal_p, SourceCells& out) {
  const std::int32_t n = 250;
  terrastat::TravLayer layer(n, n, terrastat::CellIndex{-n / 2, -n / 2}, 0.4);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  struct Blob {
    double x, y, r, p;
    bool unknown;
  };
  std::vector<Blob> blobs(120);
  for (auto& b : blobs) {
    b = Blob{u(rng) * 100 - 50, u(rng) * 100 - 50, 0.5 + 2.5 * u(rng), u(rng), u(rng) < 0.2};
  }
  const auto& w = layer.window();
  for (std::int32_t y = w.origin().y; y < w.origin().y + n; ++y) {
    for (std::int32_t x = w.origin().x; x < w.origin().x + n; ++x) {
      terrastat::TravCell& c = layer.mutable_slots()[w.slot(terrastat::CellIndex{x, y})];
      c.state = terrastat::TravState::kKnown;
      c.p_obstacle = static_cast<float>(0.05 * u(rng));
      for (const Blob& b : blobs) {
        if (std::hypot((x + 0.5) * 0.4 - b.x, (y + 0.5) * 0.4 - b.y) < b.r) {
          c.state = b.unknown ? terrastat::TravState::kUnknown : terrastat::TravState::kKnown;
          c.p_obstacle = static_cast<float>(b.p);
        }
      }
    }
  }
  out.p.resize(layer.slots().size());
  out.cls.resize(layer.slots().size());
  out.snap = cc::snapshot_from_layer(layer, lethal_p, out.p, out.cls);
}

void print_capacity(const cc::CostEncoder& enc) {
  const auto& c = enc.config();
  cc::WireFrame probe;
  probe.fd = c.fd;
  probe.extended = c.extended_ids;
  probe.len = c.fd ? cc::kFdControlLen : cc::kClassicLen;
  const std::int64_t t_ctl = cc::worst_time_ns(probe, enc.rates());
  probe.len = c.fd ? cc::kFdCellsLen : cc::kClassicLen;
  const std::int64_t t_cells = cc::worst_time_ns(probe, enc.rates());
  const auto budget = static_cast<std::int64_t>(c.budget_fraction * c.period_s * 1e9);
  const std::int64_t frames = (budget - (2 + cc::header::kPageCount) * t_ctl) / t_cells;
  const double cells_per_s = static_cast<double>(frames) * cc::cells_per_frame(c) / c.period_s;
  std::printf("region:          %d x %d cells at %.3f m (%u blocks of %u)\n", enc.geometry().nx,
              enc.geometry().ny, enc.geometry().resolution_m(), enc.block_count(),
              cc::cells_per_frame(c));
  std::printf("budget:          %.1f %% of %.0f ms = %.3f ms of bus time per cycle\n",
              100 * c.budget_fraction, c.period_s * 1e3, static_cast<double>(budget) * 1e-6);
  std::printf("frame time:      %.1f us control, %.1f us cells (worst-case stuffing)\n",
              static_cast<double>(t_ctl) * 1e-3, static_cast<double>(t_cells) * 1e-3);
  std::printf("capacity:        %" PRId64 " cell frames per cycle = %.0f cells/s\n", frames,
              cells_per_s);
  std::printf("full refresh:    %.2f cycles\n",
              static_cast<double>(enc.block_count()) / static_cast<double>(frames));
}

int usage(bool help) {
  std::puts(
      "usage: terrastat can-encode (MAP.tstat | --random SEED) --out LOG [--config FILE]\n"
      "         [--fd] [--cycles N] [--x M] [--y M] [--yaw RAD] [--speed M/S] [--turn RAD/S]\n"
      "         [--interface NAME]\n"
      "Runs the CAN cost transmitter ([can_output] of the configuration) on the map for N\n"
      "cycles of a drive and writes the frames as a candump -L log (atomically). Prints the\n"
      "region, the budget, the cells per second it carries and the bus load measured from\n"
      "the frames (worst-case and, on classic CAN, exact stuffed bits).");
  return help ? 0 : 2;
}

struct Drive {
  double x, y, yaw, speed, turn;
  int cycles;
};

int run(cc::CanOutputConfig cfg, SourceCells& src, const Drive& d, const std::string& out_path,
        const std::string& ifname) {
  terrastat::hal::AtomicFileSink sink(out_path);
  if (!sink.is_open()) {
    std::fprintf(stderr, "can-encode: %s: %s\n", out_path.c_str(), sink.error().c_str());
    return 1;
  }
  terrastat::hal::CandumpLogPort port(sink, ifname, cfg.bit_rate, cfg.data_bit_rate);
  terrastat::hal::CostTransmitter tx;
  if (const char* why = tx.init(cfg, port)) {
    std::fprintf(stderr, "can-encode: %s\n", why);
    return 2;
  }
  cc::OutputHealth health;
  health.ins = cc::InsHealth::ok;
  health.lidar_ok = health.time_synced = health.map_valid = true;
  health.inhibit = false;
  const TimeNs epoch_ns = 1'700'000'000LL * terrastat::kNsPerS;
  const auto slice_ns = static_cast<TimeNs>(cfg.period_s * 1e9) / cfg.slices_per_period;
  double max_worst = 0;
  double max_exact = 0;
  std::uint64_t truncated = 0;
  for (int c = 0; c < d.cycles; ++c) {
    const double t = c * cfg.period_s;
    const double yaw = d.yaw + d.turn * t;
    src.snap.vehicle_x_m = d.x + d.speed * t * std::cos(d.yaw + 0.5 * d.turn * t);
    src.snap.vehicle_y_m = d.y + d.speed * t * std::sin(d.yaw + 0.5 * d.turn * t);
    src.snap.vehicle_yaw_rad = yaw;
    src.snap.stamp_vehicle_ns = static_cast<TimeNs>(t * 1e9);
    for (std::uint32_t s = 0; s < cfg.slices_per_period; ++s) {
      const TimeNs now = src.snap.stamp_vehicle_ns + s * slice_ns;
      tx.job(&src.snap, health, now, epoch_ns + now);
    }
    const auto& plan = tx.last_plan();
    std::uint64_t exact = 0;
    for (const auto& f : plan.frames) {
      exact += cfg.fd ? 0 : cc::classic_exact_bits(f);
    }
    max_worst = std::max(max_worst, static_cast<double>(plan.bus_time_ns) * 1e-9 / cfg.period_s);
    max_exact = std::max(max_exact, static_cast<double>(exact) / (cfg.bit_rate * cfg.period_s));
    truncated += plan.truncated ? 1 : 0;
  }
  if (port.failed_writes() != 0 || tx.counters().tx_errors != 0 || !sink.commit()) {
    std::fprintf(stderr, "can-encode: writing %s failed: %s\n", out_path.c_str(),
                 sink.error().c_str());
    return 1;
  }
  print_capacity(tx.encoder());
  std::printf("cycles:          %d (%" PRIu64 " truncated: change set above the budget)\n",
              d.cycles, truncated);
  std::printf("frames:          %zu -> %s\n", port.lines(), out_path.c_str());
  std::printf("bus load max:    %.2f %% worst-case bits", 100 * max_worst);
  if (!cfg.fd) {
    std::printf(", %.2f %% exact stuffed bits", 100 * max_exact);
  }
  std::printf("\ncells refused:   %" PRIu64 " (non-finite P(O) sent as unknown)\n",
              tx.encoder().counters().cells_refused);
  return 0;
}

int can_encode_body(std::span<const std::string_view> argv, terrastat::cli::Report& report) {
  terrastat::cli::Args a(argv,
                         {"--out", "--config", "--random", "--cycles", "--x", "--y", "--yaw",
                          "--speed", "--turn", "--interface"},
                         {"--help", "--fd"});
  const bool random = a.value("--random").has_value();
  if (a.flag("--help") || (a.positional().size() != (random ? 0U : 1U)) || !a.value("--out")) {
    return usage(a.flag("--help"));
  }
  terrastat::config::Config conf;
  if (const auto path = a.value("--config")) {
    auto r = terrastat::config::load_file(*path);
    if (!r.error.empty()) {
      std::fprintf(stderr, "can-encode: %s\n", r.error.c_str());
      return 2;
    }
    conf = r.config;
  }
  cc::CanOutputConfig cfg = conf.can_output.protocol;
  cfg.fd = cfg.fd || a.flag("--fd");
  const Drive d{a.number_or("--x", 0),    a.number_or("--y", 0),
                a.number_or("--yaw", 0),  a.number_or("--speed", 2),
                a.number_or("--turn", 0), static_cast<int>(a.number_or("--cycles", 50))};
  const double seed = a.number_or("--random", 1);
  if (!a.ok() || d.cycles < 1 || d.cycles > 100000 || seed < 0) {
    std::fprintf(stderr, "can-encode: %s\n",
                 a.ok() ? "--cycles must be 1..100000, --random >= 0" : a.error().c_str());
    return 2;
  }
  SourceCells src;
  std::string err;
  if (random) {
    random_layer(static_cast<unsigned>(seed), cfg.lethal_p, src);
  } else if (!from_map_file(a.positional()[0], cfg.lethal_p, src, err)) {
    std::fprintf(stderr, "can-encode: %s\n", err.c_str());
    return 1;
  }
  report.field("cycles", d.cycles);
  report.field("out", *a.value("--out"));
  return run(cfg, src, d, *a.value("--out"), a.value_or("--interface", conf.can_output.interface));
}

}  // namespace

// Registered by hand: the command's name has a hyphen, which TERRASTAT_COMMAND's identifier
// pasting cannot take.
namespace {
[[maybe_unused]] const bool kRegisteredCanEncode = terrastat::cli::register_command(
    {"can-encode", "write the CAN cost frames for a map as a candump log",
     [](std::span<const std::string_view> argv) {
       return terrastat::cli::run_with_stdout_gate("can-encode", argv, &can_encode_body);
     }});
}  // namespace
