// terrastat map: a Velodyne capture -> terrain and traversability maps as PNG, with the
// vehicle held at a fixed pose (the shipped captures are seconds long, from slow or
// standing vehicles). Each revolution becomes one batch of the map pipeline.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hal/velodyne/capture_decoder.hpp"
#include "tools/sim/replay.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/config_option.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/map_images.hpp"
#include "tools/terrastat/memory_check.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;
namespace cli = terrastat::cli;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kMaxCaptureBytes = std::uint64_t{16} * 1024 * cli::kMiB;

constexpr const char* kHelp =
    "usage: terrastat map FILE.pcap --out DIR [--model M] [--calibration FILE]\n"
    "       [--mount-height M] [--mount-roll DEG] [--mount-pitch DEG] [--mount-yaw DEG]\n"
    "       [--extent M] [--config terrastat.toml] [--accept-model-mismatch] [--allow-empty]\n"
    "       [--json] [--quiet]\n"
    "Decodes the capture, feeds each revolution to the local/global terrain maps and the\n"
    "traversability grid with the vehicle fixed at the map origin (yaw 0 = facing east),\n"
    "and writes DIR/terrain-elevation.png, DIR/terrain-sigma.png and DIR/trav-*.png.\n"
    "--mount-height: lidar above the vehicle origin (ground under the vehicle), metres.\n"
    "A capture from which nothing is mapped fails (no blank images) unless --allow-empty.\n"
    "Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

// Usage-level options into `o`, `opt`, `mount`. kOk or the reported exit status.
int read_options(cli::Args& a, cli::Report& r, vel::CaptureOptions& o,
                 terrastat::sim::ReplayOptions& opt, terrastat::Extrinsic& mount) {
  if (const auto m = a.value("--model")) {
    o.model = vel::model_from_name(*m);
    if (!o.model) {
      a.error("option --model: unknown model '" + *m +
              "' (VLP-16, VLP-16-HiRes, VLP-32C, HDL-32E, HDL-64E)");
    }
  }
  o.calibration_path = a.value_or("--calibration", "");
  o.accept_model_mismatch = a.flag("--accept-model-mismatch");
  mount.z = a.number_in("--mount-height", 1.8, -10.0, 10.0);
  mount.roll = a.number_in("--mount-roll", 0.0, -180.0, 180.0) * kDeg;
  mount.pitch = a.number_in("--mount-pitch", 0.0, -180.0, 180.0) * kDeg;
  mount.yaw = a.number_in("--mount-yaw", 0.0, -360.0, 360.0) * kDeg;
  const double extent = a.number_in("--extent", 120.0, 1.0, 10000.0);
  if (!a.value("--out")) {
    a.error("option --out DIR is required");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  if (a.positional().size() != 1) {
    return r.usage("needs exactly one capture FILE, got %zu arguments", a.positional().size());
  }
  if (const int rc = cli::apply_config_option(a, r, opt); rc != cli::kOk) {
    return rc;
  }
  terrastat::GlobalMapConfig& window =
      opt.window ? *opt.window : opt.window.emplace();  // the images'
  window.extent_x_m = window.extent_y_m = extent;
  window.center_x_m = window.center_y_m = 0.0;
  if (const char* why = terrastat::check_config(window)) {
    return r.usage("option --extent: %s", why);
  }
  return cli::kOk;
}

// Decodes the capture into one batch per revolution. kOk or the reported exit status.
int decode(const cli::Args& a, cli::Report& r, const vel::CaptureOptions& o,
           terrastat::sim::Sequence& seq, vel::CaptureSummary& s) {
  const std::string& path = a.positional()[0];
  if (auto err = cli::check_input(path, kMaxCaptureBytes, false); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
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
  std::string error;
  if (!vel::decode_capture(path, o, on_points, &s, &error)) {
    return r.fail(cli::kFailed, "%s: %s", path.c_str(), error.c_str());
  }
  if (s.points == 0 && !a.flag("--allow-empty")) {
    return r.fail(cli::kFailed,
                  "%s: no Velodyne points decoded (%" PRIu64 " data packets, %" PRIu64
                  " other datagrams): nothing to map (--allow-empty writes empty maps)",
                  path.c_str(), s.data_packets, s.other_datagrams);
  }
  for (auto& b : seq.batches) {
    const terrastat::TimeNs t = b.points.empty() ? 0 : b.points.front().t_ns;
    b.reported.t_ns = b.truth.t_ns = t;  // fixed pose at the map origin
  }
  return cli::kOk;
}

int run(cli::Args& a, cli::Report& r) {
  vel::CaptureOptions o;
  terrastat::sim::ReplayOptions opt;
  terrastat::sim::Sequence seq;
  if (const int rc = read_options(a, r, o, opt, seq.mount); rc != cli::kOk) {
    return rc;
  }
  // The output folder is made and proven writable before any work.
  const std::string out = *a.value("--out");
  if (auto err = cli::prepare_output_dir(out); !err.empty()) {
    return r.fail(cli::kFailed, "--out: %s", err.c_str());
  }
  if (auto err = cli::check_memory(opt, 0); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  vel::CaptureSummary s;
  if (const int rc = decode(a, r, o, seq, s); rc != cli::kOk) {
    return rc;
  }
  terrastat::sim::ReplayResult res;
  {
    const cli::Activity busy(r, "map: building the maps");
    res = terrastat::sim::replay(seq, opt);
  }
  const auto& c = res.counts;
  r.say(
      "map: %zu revolutions, %llu returns, %llu mapped, %llu out of range, %llu out of band, "
      "%llu outside map\n",
      seq.batches.size(), static_cast<unsigned long long>(c.total()),
      static_cast<unsigned long long>(c.accepted), static_cast<unsigned long long>(c.out_of_range),
      static_cast<unsigned long long>(c.out_of_band),
      static_cast<unsigned long long>(c.outside_map));
  r.field("revolutions", static_cast<std::uint64_t>(seq.batches.size()));
  r.field("returns", c.total());
  r.field("mapped", c.accepted);
  r.field("out_of_range", c.out_of_range);
  r.field("out_of_band", c.out_of_band);
  r.field("outside_map", c.outside_map);
  if (c.accepted == 0 && !a.flag("--allow-empty")) {
    return r.fail(cli::kFailed,
                  "no return was mapped (all outside the range gate, height band or map): check "
                  "--mount-height and the configuration (--allow-empty writes empty maps)");
  }
  cli::ImageOptions images;
  images.caption =
      cli::make_caption(a.positional()[0], a.value("--config"),
                        std::to_string(seq.batches.size()) + " revolutions, fixed pose");
  std::string err = cli::write_terrain_images(*res.global, out + "/terrain", images, &r);
  if (err.empty()) {
    err = cli::write_trav_images(res, opt.trav, out + "/trav", 4, images.caption, &r);
  }
  if (!err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  r.field("out", out);
  return cli::kOk;
}

int run_map(std::span<const std::string_view> argv) {
  cli::Args a(argv,
              {"--out", "--model", "--calibration", "--mount-height", "--mount-roll",
               "--mount-pitch", "--mount-yaw", "--extent", "--config"},
              {"--accept-model-mismatch", "--allow-empty"});
  cli::Report r("map", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(map, "terrain/traversability maps (PNG) from a Velodyne capture, fixed pose",
                  run_map)
