// terrastat replay: a point/pose sequence -> local map -> global terrain map, saved
// atomically and rendered.
#include <cstdio>
#include <filesystem>

#include "core/terrain/map_file.hpp"
#include "hal/storage/atomic_file.hpp"
#include "tools/sim/replay.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/config_options.hpp"
#include "tools/terrastat/map_images.hpp"

namespace {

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
  std::printf("replay: global map %d x %d cells, %zu known, %llu hand-overs\n", r.global->nx(),
              r.global->ny(), known, static_cast<unsigned long long>(r.global->absorbed()));
}

// Config file, then command-line overrides. False (after saying why) on a bad option.
bool read_options(terrastat::cli::Args& a, terrastat::sim::ReplayOptions& opt) {
  if (!terrastat::cli::apply_config_option(a, "replay", opt)) {
    return false;
  }
  if (a.value("--extent")) {
    opt.global.extent_x_m = opt.global.extent_y_m = a.number_or("--extent", opt.global.extent_x_m);
  }
  if (!a.ok()) {
    std::fprintf(stderr, "replay: %s\n", a.error().c_str());
    return false;
  }
  return terrastat::cli::apply_weights_option(a, "replay", opt.local.weight.mode);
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

int run_replay(std::span<const std::string_view> argv) {
  terrastat::cli::Args a(argv, {"--out", "--weights", "--extent", "--config"}, {"--help"});
  if (a.flag("--help") || a.positional().size() != 1) {
    std::puts(
        "usage: terrastat replay SEQUENCE.tsq --out DIR [--config terrastat.toml]\n"
        "       [--weights inverse_variance|paper_eq5|uniform] [--extent M]\n"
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
  terrastat::sim::Sequence seq;
  if (const auto err = terrastat::sim::read_sequence(a.positional()[0], seq); !err.empty()) {
    std::fprintf(stderr, "replay: %s\n", err.c_str());
    return 1;
  }
  opt.global.center_x_m = seq.batches.empty() ? 0.0 : seq.batches.front().reported.x;
  opt.global.center_y_m = seq.batches.empty() ? 0.0 : seq.batches.front().reported.y;
  if (const char* why = terrastat::check_config(opt.global)) {
    std::fprintf(stderr, "replay: %s\n", why);
    return 2;
  }
  const auto r = terrastat::sim::replay(seq, opt);
  print_counts(r);
  return write_outputs(r, opt, a.value_or("--out", "."));
}

}  // namespace

TERRASTAT_COMMAND(replay, "terrain and traversability maps from a point/pose sequence", run_replay)
