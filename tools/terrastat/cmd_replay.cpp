// terrastat replay: a point/pose sequence, or a Velodyne capture with a NovAtel stream,
// through the pipeline's step functions (the ones terrastatd runs) -> global terrain and
// traversability maps, saved atomically and rendered.
#include <cstdio>
#include <filesystem>

#include "config/config.hpp"
#include "core/terrain/map_file.hpp"
#include "hal/storage/atomic_file.hpp"
#include "tools/sim/replay.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/map_images.hpp"
#include "tools/terrastat/memory_check.hpp"

namespace {

bool parse_weights(const std::string& s, terrastat::WeightMode& m) {
  if (s == "inverse_variance") {
    m = terrastat::WeightMode::kInverseVariance;
  } else if (s == "paper_eq5") {
    m = terrastat::WeightMode::kPaperEq5;
  } else if (s == "uniform") {
    m = terrastat::WeightMode::kUniform;
  } else {
    return false;
  }
  return true;
}

void print_counts(const terrastat::sim::ReplayResult& r) {
  const auto& c = r.counts;
  std::printf(
      "replay: %zu batches, %llu returns: %llu mapped, %llu out of range, %llu out of "
      "band, %llu outside map, %llu invalid\n",
      r.batches, static_cast<unsigned long long>(c.total()),
      static_cast<unsigned long long>(c.accepted), static_cast<unsigned long long>(c.out_of_range),
      static_cast<unsigned long long>(c.out_of_band),
      static_cast<unsigned long long>(c.outside_map), static_cast<unsigned long long>(c.invalid));
  std::size_t known = 0;
  for (const auto& cell : r.global->cells()) {
    known += cell.empty() ? 0U : 1U;
  }
  std::printf(
      "replay: global map %zu tiles, window %d x %d cells, %zu known, %llu hand-overs "
      "not kept (RAM-only tile pools: [global_tiles])\n",
      r.global_tiles, r.global->nx(), r.global->ny(), known,
      static_cast<unsigned long long>(r.global_dropped));
  if (r.snapshots > 0) {
    std::printf("replay: %llu cost snapshots, hash %016llx\n",
                static_cast<unsigned long long>(r.snapshots),
                static_cast<unsigned long long>(r.snapshot_hash));
  }
}

// Config file, then command-line overrides. False (after saying why) on a bad option.
bool read_options(terrastat::cli::Args& a, terrastat::sim::ReplayOptions& opt) {
  if (const auto path = a.value("--config")) {
    const auto cfg = terrastat::config::load_file(*path);
    if (!cfg.error.empty()) {
      std::fprintf(stderr, "replay: %s\n", cfg.error.c_str());
      return false;
    }
    opt.local = cfg.config.terrain;
    opt.global.terrain = cfg.config.global_tiles.terrain;
    opt.global.trav = cfg.config.global_tiles.trav;
    opt.trav = cfg.config.trav;
    opt.rollover = cfg.config.rollover;
  }
  if (a.value("--extent")) {
    // The outputs' dense window (centred on the first pose below); default: the known tiles.
    terrastat::GlobalMapConfig& w = opt.window.emplace();
    w.resolution_m = opt.local.resolution_m;
    w.extent_x_m = w.extent_y_m = a.number_or("--extent", w.extent_x_m);
  }
  if (!a.ok() ||
      (a.value("--weights") && !parse_weights(*a.value("--weights"), opt.local.weight.mode))) {
    std::fprintf(stderr, "replay: %s\n", a.ok() ? "unknown --weights" : a.error().c_str());
    return false;
  }
  return true;
}

// One map file, written atomically by `save(sink)`.
template <class Save>
bool save_file(const std::string& path, Save save) {
  terrastat::hal::AtomicFileSink sink(path);
  if (!save(sink) || !sink.commit()) {
    std::fprintf(stderr, "replay: saving %s failed: %s\n", path.c_str(), sink.error().c_str());
    return false;
  }
  std::printf("replay: wrote %s\n", path.c_str());
  return true;
}

int write_outputs(const terrastat::sim::ReplayResult& r, const terrastat::sim::ReplayOptions& opt,
                  const std::string& out) {
  std::filesystem::create_directories(out);
  if (!save_file(out + "/terrain.tstat",
                 [&](auto& sink) { return terrastat::save_terrain_map(*r.global, sink); }) ||
      !save_file(out + "/traversability.tstat",
                 [&](auto& sink) { return terrastat::save_trav_map(*r.global_trav, sink); })) {
    return 1;
  }
  std::string err = terrastat::cli::write_terrain_images(*r.global, out + "/terrain", 3);
  if (err.empty()) {
    err = terrastat::cli::write_trav_images(r, opt.trav, out + "/trav", 4);
  }
  if (!err.empty()) {
    std::fprintf(stderr, "replay: %s\n", err.c_str());
    return 1;
  }
  return 0;
}

// --pcap/--ins: the whole pipeline from the sensors' wire formats.
int run_wire(terrastat::cli::Args& a, const std::string& pcap, const std::string& ins) {
  terrastat::config::Config cfg;
  if (const auto path = a.value("--config")) {
    auto loaded = terrastat::config::load_file(*path);
    if (!loaded.error.empty()) {
      std::fprintf(stderr, "replay: %s\n", loaded.error.c_str());
      return 2;
    }
    cfg = std::move(loaded.config);
  }
  if (a.value("--weights") || a.value("--extent")) {
    std::fprintf(stderr,
                 "replay: --weights and --extent apply to sequences; set them in --config\n");
    return 2;
  }
  terrastat::sim::WireReplayOptions o;
  o.pipeline = cfg.firmware.pipeline;
  o.rollover = cfg.rollover;
  o.tick_ns = static_cast<terrastat::TimeNs>(cfg.firmware.tasks[3].period_s * 1e9);
  o.watermark_lag_ns = static_cast<terrastat::TimeNs>(cfg.firmware.executive.watermark_lag_s * 1e9);
  o.max_bytes = static_cast<std::size_t>(cfg.firmware.replay_max_bytes);
  std::string err;
  const auto r = terrastat::sim::replay_wire(pcap, ins, o, &err);
  if (!err.empty()) {
    std::fprintf(stderr, "replay: %s\n", err.c_str());
    return 1;
  }
  print_counts(r);
  terrastat::sim::ReplayOptions ro;
  ro.local = o.pipeline.map.terrain;
  ro.global = o.pipeline.global;  // RAM only, as replay_wire ran it
  ro.trav = o.pipeline.map.trav;
  ro.rollover = o.rollover;
  return write_outputs(r, ro, a.value_or("--out", "."));
}

int run_replay(std::span<const std::string_view> argv) {
  terrastat::cli::Args a(argv, {"--out", "--weights", "--extent", "--config", "--pcap", "--ins"},
                         {"--help"});
  const auto pcap = a.value("--pcap");
  const auto ins = a.value("--ins");
  if (a.ok() && !a.flag("--help") && (pcap || ins)) {
    if (!pcap || !ins || !a.positional().empty()) {
      std::fprintf(stderr, "replay: --pcap and --ins go together, without a sequence\n");
      return 2;
    }
    return run_wire(a, *pcap, *ins);
  }
  if (a.flag("--help") || a.positional().size() != 1) {
    std::puts(
        "usage: terrastat replay SEQUENCE.tsq --out DIR [--config terrastat.toml]\n"
        "       [--weights inverse_variance|paper_eq5|uniform] [--extent M]\n"
        "       terrastat replay --pcap CAPTURE.pcap --ins INS.bin --out DIR [--config FILE]\n"
        "Builds the terrain and traversability maps from a sequence; writes DIR/terrain.tstat\n"
        "and DIR/traversability.tstat (global map files), DIR/terrain-{elevation,sigma}.png,\n"
        "DIR/trav-{trinary,cost,hybrid}.png (the local grid at the end, with the rollover\n"
        "hazard along the last part of the path) and DIR/trav-global.png.");
    return a.flag("--help") ? 0 : 2;
  }
  terrastat::sim::ReplayOptions opt;
  if (!read_options(a, opt)) {
    return 2;
  }
  // Hook (helper robust, issue 17): the output folder and the memory are checked before any
  // work, so an uncreatable --out or an unallocatable configuration fails at once, clearly.
  if (const auto err = terrastat::cli::prepare_output_dir(a.value_or("--out", ".")); !err.empty()) {
    std::fprintf(stderr, "replay: --out: %s\n", err.c_str());
    return 1;
  }
  if (const auto err = terrastat::cli::check_memory(opt, 0); !err.empty()) {
    std::fprintf(stderr, "replay: %s\n", err.c_str());
    return 1;
  }
  terrastat::sim::Sequence seq;
  if (const auto err = terrastat::sim::read_sequence(a.positional()[0], seq); !err.empty()) {
    std::fprintf(stderr, "replay: %s\n", err.c_str());
    return 1;
  }
  if (opt.window) {
    opt.window->center_x_m = seq.batches.empty() ? 0.0 : seq.batches.front().reported.x;
    opt.window->center_y_m = seq.batches.empty() ? 0.0 : seq.batches.front().reported.y;
    if (const char* why = terrastat::check_config(*opt.window)) {
      std::fprintf(stderr, "replay: %s\n", why);
      return 2;
    }
  }
  // The tile pools were checked with the configuration (config/global_map_config.hpp).
  std::string err;
  const auto r = terrastat::sim::replay(seq, opt, &err);
  if (!err.empty()) {
    std::fprintf(stderr, "replay: %s\n", err.c_str());
    return 1;
  }
  print_counts(r);
  return write_outputs(r, opt, a.value_or("--out", "."));
}

}  // namespace

TERRASTAT_COMMAND(replay, "terrain and traversability maps from a point/pose sequence", run_replay)
