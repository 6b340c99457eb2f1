// terrastat map: a Velodyne capture -> terrain and traversability maps as PNG, with the
// vehicle held at a fixed pose (the shipped captures are seconds long, from slow or
// standing vehicles). Each revolution becomes one batch of the map pipeline.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "config/config.hpp"
#include "hal/velodyne/capture_decoder.hpp"
#include "tools/sim/replay.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/map_images.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;

constexpr double kDeg = std::numbers::pi / 180.0;

void usage() {
  std::puts(
      "usage: terrastat map FILE.pcap --out DIR [--model M] [--calibration FILE]\n"
      "       [--mount-height M] [--mount-roll DEG] [--mount-pitch DEG] [--mount-yaw DEG]\n"
      "       [--extent M] [--config terrastat.toml]\n"
      "Decodes the capture, feeds each revolution to the local/global terrain maps and the\n"
      "traversability grid with the vehicle fixed at the map origin (yaw 0 = facing east),\n"
      "and writes DIR/terrain-elevation.png, DIR/terrain-sigma.png and DIR/trav-*.png.\n"
      "--mount-height: lidar above the vehicle origin (ground under the vehicle), metres.");
}

bool read_options(terrastat::cli::Args& a, vel::CaptureOptions& o,
                  terrastat::sim::ReplayOptions& opt, terrastat::Extrinsic& mount) {
  if (const auto path = a.value("--config")) {
    const auto cfg = terrastat::config::load_file(*path);
    if (!cfg.error.empty()) {
      std::fprintf(stderr, "map: %s\n", cfg.error.c_str());
      return false;
    }
    opt.local = cfg.config.terrain;
    opt.window = cfg.config.global;
    opt.trav = cfg.config.trav;
    opt.rollover = cfg.config.rollover;
  }
  if (const auto m = a.value("--model")) {
    o.model = vel::model_from_name(*m);
    if (!o.model) {
      std::fprintf(stderr, "map: unknown model %s\n", m->c_str());
      return false;
    }
  }
  o.calibration_path = a.value_or("--calibration", "");
  mount.z = a.number_or("--mount-height", 1.8);
  mount.roll = a.number_or("--mount-roll", 0.0) * kDeg;
  mount.pitch = a.number_or("--mount-pitch", 0.0) * kDeg;
  mount.yaw = a.number_or("--mount-yaw", 0.0) * kDeg;
  const double extent = a.number_or("--extent", 120.0);
  terrastat::GlobalMapConfig& window =
      opt.window ? *opt.window : opt.window.emplace();  // the images'
  window.extent_x_m = window.extent_y_m = extent;
  window.center_x_m = window.center_y_m = 0.0;
  if (!a.ok()) {
    std::fprintf(stderr, "map: %s\n", a.error().c_str());
    return false;
  }
  if (const char* why = terrastat::check_config(window)) {
    std::fprintf(stderr, "map: %s\n", why);
    return false;
  }
  return true;
}

int run_map(std::span<const std::string_view> argv) {
  terrastat::cli::Args a(argv,
                         {"--out", "--model", "--calibration", "--mount-height", "--mount-roll",
                          "--mount-pitch", "--mount-yaw", "--extent", "--config"},
                         {"--help"});
  if (a.flag("--help") || a.positional().size() != 1) {
    usage();
    return a.flag("--help") ? 0 : 2;
  }
  vel::CaptureOptions o;
  terrastat::sim::ReplayOptions opt;
  terrastat::sim::Sequence seq;
  if (!read_options(a, o, opt, seq.mount))
    return 2;
  seq.batches.emplace_back();
  auto on_points = [&](std::span<const terrastat::LidarPoint> pts, bool boundary, std::size_t at) {
    const std::size_t cut = boundary ? at : pts.size();
    auto& cur = seq.batches.back().points;
    cur.insert(cur.end(), pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(cut));
    if (boundary) {
      seq.batches.emplace_back();
      seq.batches.back().points.assign(pts.begin() + static_cast<std::ptrdiff_t>(cut), pts.end());
    }
  };
  vel::CaptureSummary s;
  std::string error;
  if (!vel::decode_capture(a.positional()[0], o, on_points, &s, &error)) {
    std::fprintf(stderr, "map: %s\n", error.c_str());
    return 1;
  }
  for (auto& b : seq.batches) {
    const terrastat::TimeNs t = b.points.empty() ? 0 : b.points.front().t_ns;
    b.reported.t_ns = b.truth.t_ns = t;  // fixed pose at the map origin
  }
  const auto r = terrastat::sim::replay(seq, opt);
  std::printf(
      "map: %zu revolutions, %llu returns, %llu mapped, %llu out of range, %llu out of band, "
      "%llu outside map\n",
      seq.batches.size(), static_cast<unsigned long long>(r.counts.total()),
      static_cast<unsigned long long>(r.counts.accepted),
      static_cast<unsigned long long>(r.counts.out_of_range),
      static_cast<unsigned long long>(r.counts.out_of_band),
      static_cast<unsigned long long>(r.counts.outside_map));
  const std::string out = a.value_or("--out", ".");
  std::filesystem::create_directories(out);
  std::string err = terrastat::cli::write_terrain_images(*r.global, out + "/terrain", 3);
  if (err.empty())
    err = terrastat::cli::write_trav_images(r, opt.trav, out + "/trav", 4);
  if (!err.empty()) {
    std::fprintf(stderr, "map: %s\n", err.c_str());
    return 1;
  }
  std::printf("map: wrote %s/terrain-*.png and %s/trav-*.png\n", out.c_str(), out.c_str());
  return 0;
}

}  // namespace

TERRASTAT_COMMAND(map, "terrain/traversability maps (PNG) from a Velodyne capture, fixed pose",
                  run_map)
