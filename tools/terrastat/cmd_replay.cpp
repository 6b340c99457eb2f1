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
#include "tools/terrastat/config_option.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/map_images.hpp"
#include "tools/terrastat/memory_check.hpp"
#include "tools/terrastat/method_layers.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cli = terrastat::cli;

constexpr const char* kHelp =
    "usage: terrastat replay SEQUENCE.tsq --out DIR [--config terrastat.toml]\n"
    "       [--weights inverse_variance|paper_eq5|uniform] [--extent M] [--json] [--quiet]\n"
    "       terrastat replay --pcap CAPTURE.pcap --ins INS.bin --out DIR [--config FILE]\n"
    "Builds the terrain and traversability maps from a sequence; writes DIR/terrain.tstat\n"
    "and DIR/traversability.tstat (global map files), DIR/terrain-{elevation,sigma}.png,\n"
    "DIR/trav-{trinary,cost,hybrid}.png (the local grid at the end, with the rollover\n"
    "hazard along the last part of the path), DIR/trav-global.png and DIR/trav-compare.png\n"
    "(the detectors side by side on the final terrain).\n"
    "Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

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

void print_counts(cli::Report& rep, const terrastat::sim::ReplayResult& r) {
  const auto& c = r.counts;
  rep.say(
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
  rep.say(
      "replay: global map %zu tiles, window %d x %d cells, %zu known, %llu hand-overs "
      "not kept (RAM-only tile pools: [global_tiles])\n",
      r.global_tiles, r.global->nx(), r.global->ny(), known,
      static_cast<unsigned long long>(r.global_dropped));
  rep.field("batches", static_cast<std::uint64_t>(r.batches));
  rep.field("returns", c.total());
  rep.field("mapped", c.accepted);
  rep.field("out_of_range", c.out_of_range);
  rep.field("out_of_band", c.out_of_band);
  rep.field("outside_map", c.outside_map);
  rep.field("invalid", c.invalid);
  rep.field("global_tiles", static_cast<std::uint64_t>(r.global_tiles));
  rep.field("global_known_cells", static_cast<std::uint64_t>(known));
  rep.field("global_dropped", r.global_dropped);
  if (r.snapshots > 0) {
    rep.say("replay: %llu cost snapshots, hash %016llx\n",
            static_cast<unsigned long long>(r.snapshots),
            static_cast<unsigned long long>(r.snapshot_hash));
    rep.field("snapshots", r.snapshots);
    char hash[20];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.snapshot_hash));
    rep.field("snapshot_hash", hash);
  }
}

// Config file, then command-line overrides. kOk, or the reported exit status.
int read_options(cli::Args& a, cli::Report& r, terrastat::sim::ReplayOptions& opt) {
  if (const int rc = cli::apply_config_option(a, r, opt); rc != cli::kOk) {
    return rc;
  }
  if (a.value("--extent")) {
    // The outputs' dense window (centred on the first pose below); default: the known tiles.
    terrastat::GlobalMapConfig& w = opt.window.emplace();
    w.resolution_m = opt.local.resolution_m;
    w.extent_x_m = w.extent_y_m = a.number_or("--extent", w.extent_x_m);
  }
  if (a.ok() && a.value("--weights") &&
      !parse_weights(*a.value("--weights"), opt.local.weight.mode)) {
    a.error("option --weights expects inverse_variance, paper_eq5 or uniform, got '" +
            *a.value("--weights") + "'");
  }
  return a.ok() ? cli::kOk : r.usage("%s", a.error().c_str());
}

// One map file, written atomically by `save(sink)`. Empty, or the reason.
template <class Save>
std::string save_file(cli::Report& r, const std::string& path, Save save) {
  terrastat::hal::AtomicFileSink sink(path);
  if (!save(sink) || !sink.commit()) {
    return "saving " + path + " failed: " + sink.error();
  }
  r.say("replay: wrote %s\n", path.c_str());
  return {};
}

int write_outputs(cli::Report& rep, const terrastat::sim::ReplayResult& r,
                  const terrastat::sim::ReplayOptions& opt, const std::string& out,
                  const cli::Caption& caption) {
  std::filesystem::create_directories(out);
  std::string err = save_file(rep, out + "/terrain.tstat", [&](auto& sink) {
    return terrastat::save_terrain_map(*r.global, sink, r.geodetic);
  });
  if (err.empty()) {
    err = save_file(rep, out + "/traversability.tstat", [&](auto& sink) {
      return terrastat::save_trav_map(*r.global_trav, sink, r.geodetic);
    });
  }
  cli::ImageOptions images;
  images.caption = caption;
  if (err.empty()) {
    err = cli::write_terrain_images(*r.global, out + "/terrain", images, &rep);
  }
  if (err.empty()) {
    err = cli::write_trav_images(r, opt.trav, out + "/trav", 4, caption, &rep);
  }
  if (err.empty()) {
    err = cli::write_method_maps(r, opt.trav, out, &rep);
  }
  if (!err.empty()) {
    return rep.fail(cli::kFailed, "%s", err.c_str());
  }
  rep.field("out", out);
  return cli::kOk;
}

// --pcap/--ins: the whole pipeline from the sensors' wire formats.
int run_wire(cli::Args& a, cli::Report& rep, const std::string& pcap, const std::string& ins) {
  terrastat::config::Config cfg;
  if (const auto path = a.value("--config")) {
    if (auto err = cli::check_input(*path, cli::kMiB, false); !err.empty()) {
      return rep.fail(cli::kFailed, "--config: %s", err.c_str());
    }
    auto loaded = terrastat::config::load_file(*path);
    if (!loaded.error.empty()) {
      return rep.fail(cli::kFailed, "%s", loaded.error.c_str());
    }
    cfg = std::move(loaded.config);
  }
  if (a.value("--weights") || a.value("--extent")) {
    return rep.usage("--weights and --extent apply to sequences; set them in --config");
  }
  terrastat::sim::WireReplayOptions o;
  o.pipeline = cfg.firmware.pipeline;
  o.lidar_calibration = cfg.firmware.lidar_calibration_table;  // [lidar] calibration
  o.rollover = cfg.rollover;
  o.tick_ns = static_cast<terrastat::TimeNs>(cfg.firmware.tasks[3].period_s * 1e9);
  o.watermark_lag_ns = static_cast<terrastat::TimeNs>(cfg.firmware.executive.watermark_lag_s * 1e9);
  o.max_bytes = static_cast<std::size_t>(cfg.firmware.replay_max_bytes);
  std::string err;
  terrastat::sim::ReplayResult r;
  {
    const cli::Activity busy(rep, "replay: running the pipeline");
    r = terrastat::sim::replay_wire(pcap, ins, o, &err);
  }
  if (!err.empty()) {
    return rep.fail(cli::kFailed, "%s", err.c_str());
  }
  print_counts(rep, r);
  terrastat::sim::ReplayOptions ro;
  ro.local = o.pipeline.map.terrain;
  ro.global = o.pipeline.global;  // RAM only, as replay_wire ran it
  ro.trav = o.pipeline.map.trav;
  ro.rollover = o.rollover;
  return write_outputs(
      rep, r, ro, a.value_or("--out", "."),
      cli::make_caption(pcap, a.value("--config"), std::to_string(r.batches) + " scans"));
}

int run(cli::Args& a, cli::Report& rep) {
  if (!a.ok()) {
    return rep.usage("%s", a.error().c_str());
  }
  const auto pcap = a.value("--pcap");
  const auto ins = a.value("--ins");
  if (pcap || ins) {
    if (!pcap || !ins || !a.positional().empty()) {
      return rep.usage("--pcap and --ins go together, without a sequence");
    }
    return run_wire(a, rep, *pcap, *ins);
  }
  if (a.positional().size() != 1) {
    return rep.usage("needs exactly one SEQUENCE file, got %zu arguments", a.positional().size());
  }
  terrastat::sim::ReplayOptions opt;
  if (const int rc = read_options(a, rep, opt); rc != cli::kOk) {
    return rc;
  }
  // The output folder and the memory are checked before any work, so an uncreatable --out
  // or an unallocatable configuration fails at once, clearly.
  const std::string out = a.value_or("--out", ".");
  if (const auto err = cli::prepare_output_dir(out); !err.empty()) {
    return rep.fail(cli::kFailed, "--out: %s", err.c_str());
  }
  if (const auto err = cli::check_memory(opt, 0); !err.empty()) {
    return rep.fail(cli::kFailed, "%s", err.c_str());
  }
  terrastat::sim::Sequence seq;
  if (const auto err = terrastat::sim::read_sequence(a.positional()[0], seq); !err.empty()) {
    return rep.fail(cli::kFailed, "%s", err.c_str());
  }
  if (opt.window) {
    opt.window->center_x_m = seq.batches.empty() ? 0.0 : seq.batches.front().reported.x;
    opt.window->center_y_m = seq.batches.empty() ? 0.0 : seq.batches.front().reported.y;
    if (const char* why = terrastat::check_config(*opt.window)) {
      return rep.usage("--extent: %s", why);
    }
  }
  // The tile pools were checked with the configuration (config/global_map_config.hpp).
  std::string err;
  terrastat::sim::ReplayResult r;
  {
    const cli::Activity busy(rep, "replay: building the maps");
    r = terrastat::sim::replay(seq, opt, &err);
  }
  if (!err.empty()) {
    return rep.fail(cli::kFailed, "%s", err.c_str());
  }
  print_counts(rep, r);
  return write_outputs(rep, r, opt, out,
                       cli::make_caption(a.positional()[0], a.value("--config"),
                                         std::to_string(r.batches) + " scans"));
}

int run_replay(std::span<const std::string_view> argv) {
  cli::Args a(argv, {"--out", "--weights", "--extent", "--config", "--pcap", "--ins"}, {});
  cli::Report rep("replay", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return rep.finish(run(a, rep));
}

}  // namespace

TERRASTAT_COMMAND(replay, "terrain and traversability maps from a point/pose sequence", run_replay)
