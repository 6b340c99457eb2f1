// terrastat ingest: point clouds from other tools (KITTI .bin, PCD, PLY, CSV) with a
// trajectory (KITTI, TUM or CSV poses, or one fixed pose) -> the same map files and images
// as `terrastat replay`. The clouds become the batches of a point/pose sequence
// (tools/io/scan_feed.hpp) and go through the same replay (tools/sim replay_batches), one
// scan at a time, so a sequence too large to hold in memory still maps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "core/terrain/map_file.hpp"
#include "hal/storage/atomic_file.hpp"
#include "tools/io/cloud.hpp"
#include "tools/io/pose_file.hpp"
#include "tools/io/read_bounded.hpp"
#include "tools/io/scan_feed.hpp"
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
namespace io = terrastat::io;

constexpr double kDeg = std::numbers::pi / 180.0;

constexpr const char* kHelp =
    "usage: terrastat ingest SCAN... | SCAN_DIR --out DIR\n"
    "       (--poses FILE [--pose-format kitti|tum|csv] [--calib FILE] | --pose X,Y,Z,R,P,Y)\n"
    "       [--format kitti|pcd|ply|csv] [--mount X,Y,Z,R,P,Y] [--scan-period S]\n"
    "       [--position-sigma M] [--attitude-sigma DEG] [--extent M] [--config FILE]\n"
    "       [--allow-empty] [--json] [--quiet]\n"
    "Maps a sequence of point clouds with a trajectory through the replay pipeline and\n"
    "writes what `terrastat replay` writes: DIR/terrain.tstat, DIR/traversability.tstat,\n"
    "DIR/terrain-{elevation,sigma}.png, DIR/trav-{trinary,cost,hybrid,global}.png.\n"
    "Scans: files in order, or one folder (its files of the format, sorted by name).\n"
    "  kitti: KITTI velodyne .bin (float32 x y z reflectance); pcd: PCD ascii/binary;\n"
    "  ply: PLY ascii/binary_little_endian; csv: x,y,z[,t]. Default: from the extension.\n"
    "Poses: one per scan, in order, of the lidar (the points' frame) in a z-up map frame;\n"
    "  kitti: poses.txt (3x4, camera 0; --calib calib.txt gives Tr, velodyne to camera);\n"
    "  tum: t x y z qx qy qz qw; csv: header t,x,y,z,qx,qy,qz,qw or t,x,y,z,roll,pitch,yaw.\n"
    "  Default format: csv for .csv, tum for .tum, else kitti. --pose: one fixed lidar pose\n"
    "  (metres, degrees) for every scan. KITTI and fixed poses: scan i at i x --scan-period\n"
    "  (default 0.1 s). Per-point times (PCD time/t, PLY time, CSV t) place each chunk of a\n"
    "  scan with the pose interpolated at its time.\n"
    "--mount: the lidar on the vehicle (lidar to vehicle; metres, degrees; default 0): sets\n"
    "  where the vehicle is (height band, rollover path), not where the points land.\n"
    "--position-sigma/--attitude-sigma: the poses' 1-sigma (default 0.02 m, 0.1 deg).\n"
    "Fails (exit 1) on any unreadable or malformed scan or pose file (naming it), scan and\n"
    "pose counts that differ, or nothing mapped (unless --allow-empty); exit 2 usage.\n"
    "docs/point-clouds.md describes the formats and frames.\n";

// "X,Y,Z,ROLL,PITCH,YAW" (metres, degrees) → six values; false when malformed or non-finite.
bool parse_six(const std::string& s, double (&v)[6]) {
  const auto f = io::split_fields(s, true);
  if (f.size() != 6) {
    return false;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    if (!io::parse_double(f[i], v[i]) || !std::isfinite(v[i]) ||
        std::abs(v[i]) > (i < 3 ? 1e7 : 360.0)) {
      return false;
    }
  }
  return true;
}

bool parse_cloud_format(const std::string& s, io::CloudFormat& f) {
  if (s == "kitti") {
    f = io::CloudFormat::kKittiBin;
  } else if (s == "pcd") {
    f = io::CloudFormat::kPcd;
  } else if (s == "ply") {
    f = io::CloudFormat::kPly;
  } else if (s == "csv") {
    f = io::CloudFormat::kCsv;
  } else {
    return false;
  }
  return true;
}

bool parse_pose_format(const std::string& s, io::PoseFormat& f) {
  if (s == "kitti") {
    f = io::PoseFormat::kKitti;
  } else if (s == "tum") {
    f = io::PoseFormat::kTum;
  } else if (s == "csv") {
    f = io::PoseFormat::kCsv;
  } else {
    return false;
  }
  return true;
}

io::PoseFormat pose_format_of(const std::string& path) {
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".csv") {
    return io::PoseFormat::kCsv;
  }
  return ext == ".tum" ? io::PoseFormat::kTum : io::PoseFormat::kKitti;
}

// Usage-level options. kOk or the reported exit status.
int read_options(cli::Args& a, cli::Report& r, io::FeedConfig& feed,
                 terrastat::sim::ReplayOptions& opt, std::optional<io::CloudFormat>& format) {
  double v[6] = {};
  if (const auto m = a.value("--mount")) {
    if (!parse_six(*m, v)) {
      a.error("option --mount must be X,Y,Z,ROLL,PITCH,YAW (metres, degrees), got '" + *m + "'");
    }
    feed.mount = {v[0], v[1], v[2], v[3] * kDeg, v[4] * kDeg, v[5] * kDeg};
  }
  if (const auto p = a.value("--pose")) {
    if (!parse_six(*p, v)) {
      a.error("option --pose must be X,Y,Z,ROLL,PITCH,YAW (metres, degrees), got '" + *p + "'");
    }
    terrastat::Pose& fixed = feed.fixed_pose.emplace();
    fixed.x = v[0];
    fixed.y = v[1];
    fixed.z = v[2];
    fixed.roll = v[3] * kDeg;
    fixed.pitch = v[4] * kDeg;
    fixed.yaw = v[5] * kDeg;
  }
  if (const auto f = a.value("--format"); f && !parse_cloud_format(*f, format.emplace())) {
    a.error("option --format must be kitti, pcd, ply or csv, got '" + *f + "'");
  }
  feed.pose_format = pose_format_of(a.value_or("--poses", ""));
  if (const auto f = a.value("--pose-format"); f && !parse_pose_format(*f, feed.pose_format)) {
    a.error("option --pose-format must be kitti, tum or csv, got '" + *f + "'");
  }
  feed.scan_period_s = a.number_in("--scan-period", 0.1, 1e-3, 10.0);
  const double pos = a.number_in("--position-sigma", 0.02, 0.0, 100.0);
  const double att = a.number_in("--attitude-sigma", 0.1, 0.0, 90.0) * kDeg;
  feed.sigma = {pos, pos, pos, att, att, att};
  const double extent = a.number_in("--extent", 0.0, 1.0, 100000.0);
  if (!a.value("--out")) {
    a.error("option --out DIR is required");
  }
  if (a.value("--poses").has_value() == a.value("--pose").has_value()) {
    a.error("give either --poses FILE or --pose X,Y,Z,ROLL,PITCH,YAW");
  }
  if (a.value("--calib") && feed.pose_format != io::PoseFormat::kKitti) {
    a.error("option --calib applies to KITTI poses only");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  if (a.positional().empty()) {
    return r.usage("needs the scans: files, or one folder");
  }
  if (const int rc = cli::apply_config_option(a, r, opt); rc != cli::kOk) {
    return rc;
  }
  if (a.value("--extent")) {
    terrastat::GlobalMapConfig& w = opt.window.emplace();
    w.resolution_m = opt.local.resolution_m;
    w.extent_x_m = w.extent_y_m = extent;
  }
  return cli::kOk;
}

// The scan files: the arguments, or one folder's files of the format sorted by name.
int list_scans(const cli::Args& a, cli::Report& r, std::optional<io::CloudFormat> format,
               io::FeedConfig& feed) {
  const auto& pos = a.positional();
  std::error_code ec;
  if (pos.size() == 1 && std::filesystem::is_directory(pos[0], ec)) {
    bool mixed = false;
    for (const auto& e : std::filesystem::directory_iterator(pos[0], ec)) {
      io::CloudFormat f{};
      if (!e.is_regular_file(ec) || !io::cloud_format_of(e.path().string(), f) ||
          (format && f != *format)) {
        continue;
      }
      if (!feed.scans.empty() && f != feed.format) {
        mixed = true;
      }
      feed.format = f;
      feed.scans.push_back(e.path().string());
      if (feed.scans.size() > io::kMaxScans) {
        return r.fail(cli::kFailed, "%s: more than %zu scans", pos[0].c_str(), io::kMaxScans);
      }
    }
    if (mixed) {
      return r.usage("%s holds scans of several formats: choose one with --format", pos[0].c_str());
    }
    if (ec) {
      return r.fail(cli::kFailed, "%s: %s", pos[0].c_str(), ec.message().c_str());
    }
    std::sort(feed.scans.begin(), feed.scans.end());
    if (feed.scans.empty()) {
      return r.fail(cli::kFailed, "%s: no .bin, .pcd, .ply or .csv scans", pos[0].c_str());
    }
  } else {
    feed.scans = pos;
  }
  if (!format && !io::cloud_format_of(feed.scans[0], format.emplace())) {
    return r.usage("%s: unknown scan format (give --format)", feed.scans[0].c_str());
  }
  feed.format = *format;
  return cli::kOk;
}

// One map file, written atomically by `save(sink)`.
template <class Save>
std::string save_file(const std::string& path, Save save) {
  terrastat::hal::AtomicFileSink sink(path);
  if (!save(sink) || !sink.commit()) {
    return "saving " + path + " failed: " + sink.error();
  }
  return {};
}

int write_outputs(cli::Report& r, const terrastat::sim::ReplayResult& res,
                  const terrastat::sim::ReplayOptions& opt, const std::string& out,
                  const cli::Caption& caption) {
  std::string err = save_file(out + "/terrain.tstat", [&](auto& sink) {
    return terrastat::save_terrain_map(*res.global, sink);
  });
  if (err.empty()) {
    err = save_file(out + "/traversability.tstat",
                    [&](auto& sink) { return terrastat::save_trav_map(*res.global_trav, sink); });
  }
  if (err.empty()) {
    r.say("ingest: wrote %s/terrain.tstat, %s/traversability.tstat\n", out.c_str(), out.c_str());
    cli::ImageOptions images;
    images.caption = caption;
    err = cli::write_terrain_images(*res.global, out + "/terrain", images, &r);
  }
  if (err.empty()) {
    err = cli::write_trav_images(res, opt.trav, out + "/trav", 4, caption, &r);
  }
  if (err.empty()) {
    err = cli::write_method_maps(res, opt.trav, out, &r);
  }
  return err.empty() ? cli::kOk : r.fail(cli::kFailed, "%s", err.c_str());
}

// The pose and calibration files, then the first scan. kOk or the reported exit status.
int open_feed(const cli::Args& a, cli::Report& r, io::FeedConfig& feed, io::ScanFeed& scans) {
  if (const auto p = a.value("--poses")) {
    if (auto err = io::read_poses(*p, feed.pose_format, feed.poses); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
  }
  if (const auto c = a.value("--calib")) {
    if (auto err = io::read_kitti_calibration(*c, feed.velo_to_cam.emplace()); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
  }
  if (auto err = scans.open(feed); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  return cli::kOk;
}

// The counts on stdout (text) and in the JSON summary.
void summarise(cli::Report& r, const io::FeedCounters& fc, const terrastat::IngestCounts& c,
               std::uint64_t global_dropped) {
  // Points the map stage never ingested: their chunk (or scan) had no pose to place it
  // with (times past the last pose, or a gap over the pose history's 200 ms).
  const std::uint64_t no_pose = fc.points > c.total() ? fc.points - c.total() : 0;
  r.say(
      "ingest: %llu scans (%llu with point times), %llu points read, %llu non-finite dropped, "
      "%llu without a pose; %llu returns: %llu mapped, %llu out of range, %llu out of band, "
      "%llu outside map, %llu invalid\n",
      static_cast<unsigned long long>(fc.scans), static_cast<unsigned long long>(fc.timed_scans),
      static_cast<unsigned long long>(fc.points), static_cast<unsigned long long>(fc.non_finite),
      static_cast<unsigned long long>(no_pose), static_cast<unsigned long long>(c.total()),
      static_cast<unsigned long long>(c.accepted), static_cast<unsigned long long>(c.out_of_range),
      static_cast<unsigned long long>(c.out_of_band),
      static_cast<unsigned long long>(c.outside_map), static_cast<unsigned long long>(c.invalid));
  r.field("scans", fc.scans);
  r.field("timed_scans", fc.timed_scans);
  r.field("points", fc.points);
  r.field("non_finite", fc.non_finite);
  r.field("no_pose", no_pose);
  r.field("returns", c.total());
  r.field("mapped", c.accepted);
  r.field("out_of_range", c.out_of_range);
  r.field("out_of_band", c.out_of_band);
  r.field("outside_map", c.outside_map);
  r.field("global_dropped", global_dropped);
}

// The scans through the replay, with a progress bar over them.
terrastat::sim::ReplayResult map_scans(const cli::Report& r, const terrastat::Extrinsic& mount,
                                       io::ScanFeed& scans, terrastat::sim::ReplayOptions& opt,
                                       std::string& error) {
  cli::Progress progress(r, "ingest: scans", scans.size());
  std::uint64_t done = 0;
  bool have_first = false;
  return terrastat::sim::replay_batches(
      mount,
      [&](terrastat::sim::Batch& b) {
        progress.update(done++);
        const bool ok = scans.next(b);
        // The outputs' window is only read when the replay ends (take_global), so it can be
        // centred on the first pose here, as `replay` centres it.
        if (ok && !have_first) {
          have_first = true;
          if (opt.window) {
            opt.window->center_x_m = b.reported.x;
            opt.window->center_y_m = b.reported.y;
          }
        }
        return ok;
      },
      opt, &error);
}

int run(cli::Args& a, cli::Report& r) {
  io::FeedConfig feed;
  terrastat::sim::ReplayOptions opt;
  std::optional<io::CloudFormat> format;
  if (const int rc = read_options(a, r, feed, opt, format); rc != cli::kOk) {
    return rc;
  }
  const std::string out = *a.value("--out");
  if (auto err = cli::prepare_output_dir(out); !err.empty()) {
    return r.fail(cli::kFailed, "--out: %s", err.c_str());
  }
  // One scan (and the next, with per-point times) is held at a time: at most two batches
  // of the readers' point bound beside the maps.
  if (auto err = cli::check_memory(opt, 2 * io::kMaxCloudPoints * sizeof(terrastat::LidarPoint));
      !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  if (const int rc = list_scans(a, r, format, feed); rc != cli::kOk) {
    return rc;
  }
  io::ScanFeed scans;
  if (const int rc = open_feed(a, r, feed, scans); rc != cli::kOk) {
    return rc;
  }
  opt.point_times = scans.point_times();
  std::string error;
  const terrastat::sim::ReplayResult res = map_scans(r, feed.mount, scans, opt, error);
  if (!scans.error().empty()) {
    return r.fail(cli::kFailed, "%s", scans.error().c_str());
  }
  if (!res.global || !res.global_trav) {
    return r.fail(cli::kFailed, "the maps' window could not be made: %s", error.c_str());
  }
  const auto& c = res.counts;
  summarise(r, scans.counters(), c, res.global_dropped);
  if (c.accepted == 0 && !a.flag("--allow-empty")) {
    return r.fail(cli::kFailed,
                  "no return was mapped (all outside the range gate, height band or map, or "
                  "without a pose): check the poses' frame and --mount (--allow-empty writes "
                  "empty maps)");
  }
  r.field("out", out);
  return write_outputs(
      r, res, opt, out,
      cli::make_caption(a.positional().empty() ? "" : a.positional()[0], a.value("--config"),
                        std::to_string(res.batches) + " scans"));
}

int run_ingest(std::span<const std::string_view> argv) {
  cli::Args a(argv,
              {"--out", "--poses", "--pose-format", "--calib", "--pose", "--format", "--mount",
               "--scan-period", "--position-sigma", "--attitude-sigma", "--extent", "--config"},
              {"--allow-empty"});
  cli::Report r("ingest", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(ingest, "maps from point clouds (KITTI, PCD, PLY, CSV) with a trajectory",
                  run_ingest)
