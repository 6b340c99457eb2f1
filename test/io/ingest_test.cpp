// terrastat ingest against the .tsq path: a simulated drive (terrastat simulate) is written
// as a .tsq and, with the same points and poses, as each cloud format (one file per batch)
// and each pose format; the maps `replay` and `ingest` build must agree cell by cell.
// Bad inputs are refused with exit 1 and a message naming the file; a pose moved by 1 m
// must change the map (negative control). And `replay --pcap` reads a gzip-compressed
// capture to the same maps as the plain capture.
#include <zlib.h>
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "test/cli/cli_driver.hpp"
#include "test/io/io_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using namespace terrastat;
using namespace terrastat::test;

// Tolerance on a cell's mean elevation and σ. The poses reach ingest as text (%.17g, exact)
// but through a rotation matrix or quaternion and back to Z-Y-X angles, a few ulps
// (~1e-16 rad) from the .tsq's; at 100 m that moves a return ~1e-14 m. 1e-6 m is far above
// that and far below anything a map user sees (the map's σ floor is ~1 cm); a cell that
// gained or lost a return (n differs) is always a difference.
constexpr double kTolM = 1e-6;
constexpr double kPosSigma = 0.02;
constexpr double kAttSigmaDeg = 0.5;
// The maps' window (both paths): 30 m around the first pose holds the 4 m drive's near
// returns and keeps each run short (the images are of the window), also under ASan.
constexpr const char* kExtent = "30";

struct Drive {
  fs::path dir;
  sim::Sequence seq;
  std::string ref_map;  // replay of the .tsq
  Drive() {
    dir = fs::temp_directory_path() / ("terrastat_io_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto sim = run_terrastat(
        {"simulate", "--out", (dir / "sim.tsq").string(), "--length", "4", "--quiet"});
    REQUIRE(sim.exit_code == 0);
    REQUIRE(sim::read_sequence((dir / "sim.tsq").string(), seq).empty());
    // The σ ingest gives every pose (--position-sigma, --attitude-sigma), computed as the
    // command computes it, so the weights are the same on both paths.
    const double att = kAttSigmaDeg * (std::numbers::pi / 180.0);
    // The simulated scene's walls and kerbs lie on round coordinates, i.e. on cell edges,
    // where the last bit of a pose decides a return's cell; moved off the grid by a few
    // centimetres the comparison measures the readers, not that coincidence.
    for (auto& b : seq.batches) {
      b.reported.sigma = PoseSigma{kPosSigma, kPosSigma, kPosSigma, att, att, att};
      b.reported.x += 0.0371;
      b.reported.y += 0.0413;
    }
    REQUIRE(sim::write_sequence(seq, (dir / "ref.tsq").string()).empty());
    const auto rep = run_terrastat({"replay", (dir / "ref.tsq").string(), "--out",
                                    (dir / "ref").string(), "--extent", kExtent});
    REQUIRE(rep.exit_code == 0);
    ref_map = (dir / "ref" / "terrain.tstat").string();
  }
  ~Drive() { fs::remove_all(dir); }
  Drive(const Drive&) = delete;
  Drive& operator=(const Drive&) = delete;
  Drive(Drive&&) = delete;
  Drive& operator=(Drive&&) = delete;
};

Drive& drive() {
  static Drive d;
  return d;
}

std::vector<std::string> ingest_args(const Drive& d, const std::string& scans,
                                     const std::string& poses, const std::string& out) {
  return {"ingest",
          scans,
          "--poses",
          poses,
          "--out",
          out,
          "--mount",
          mount_arg(d.seq.mount),
          "--position-sigma",
          "0.02",
          "--attitude-sigma",
          "0.5",
          "--extent",
          kExtent,
          "--quiet"};
}

// Returns that may cross a cell edge (io_fixture.hpp): a pose a few double ulps off moves a
// return by ~1e-14 m, so only a return that close to an edge can change cells — about
// 1e-13 of them, none in practice (the test measures 0 on every format). 1e-4 of the
// returns (~6 here) is lenient for that and still far below the negative control, where
// one batch's pose moved by 1 m moves ~5e-3 of the returns.
constexpr double kMaxMovedShare = 1e-4;

bool same_map(const MapDiff& d) {
  return d.error.empty() && d.differing == 0 &&
         static_cast<double>(d.moved_returns) <= kMaxMovedShare * static_cast<double>(d.returns_a);
}

void check_same_map(const std::string& ref, const std::string& out) {
  const MapDiff diff = compare_terrain_files(ref, out + "/terrain.tstat", kTolM);
  INFO(diff.error << " known " << diff.known_a << " returns " << diff.returns_a << " moved "
                  << diff.moved_returns << " in " << diff.count_cells << " cells, differing "
                  << diff.differing << ", max mean diff " << diff.max_mean_diff_m);
  REQUIRE(diff.error.empty());
  CHECK(diff.known_a > 100);  // the drive maps many cells: not an empty comparison
  CHECK(same_map(diff));
}

void check_same_map(const std::string& out) { check_same_map(drive().ref_map, out); }

}  // namespace

TEST_CASE("each cloud format maps as the .tsq path does", "[io]") {
  Drive& d = drive();
  const std::pair<CloudKind, const char*> kinds[] = {
      {CloudKind::kKittiBin, "bin"},         {CloudKind::kPcdAscii, "pcd-ascii"},
      {CloudKind::kPcdBinary, "pcd-binary"}, {CloudKind::kPlyAscii, "ply-ascii"},
      {CloudKind::kPlyBinary, "ply-binary"}, {CloudKind::kCsv, "csv"}};
  write_poses(d.seq, PoseKind::kTum, d.dir / "poses.tum", {});
  for (const auto& [kind, name] : kinds) {
    SECTION(name) {
      const fs::path scans = d.dir / name;
      write_clouds(d.seq, kind, scans);
      const std::string out = (d.dir / ("out-" + std::string(name))).string();
      const auto r =
          run_terrastat(ingest_args(d, scans.string(), (d.dir / "poses.tum").string(), out));
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      check_same_map(out);
      for (const char* f : {"traversability.tstat", "terrain-elevation.png", "trav-cost.png"}) {
        CHECK(fs::exists(fs::path(out) / f));
      }
    }
  }
}

TEST_CASE("per-point times place chunks with interpolated poses", "[io]") {
  Drive& d = drive();
  const std::string poses = (d.dir / "poses-time.tum").string();
  write_poses(d.seq, PoseKind::kTum, poses, {});
  // Times 0: every chunk's pose is its scan's, through the chunked, look-ahead path.
  write_clouds(d.seq, CloudKind::kPcdTimed, d.dir / "pcd-time0", 0.0F);
  auto r = run_terrastat(
      ingest_args(d, (d.dir / "pcd-time0").string(), poses, (d.dir / "out-time0").string()));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  check_same_map((d.dir / "out-time0").string());
  // Every point 20 ms after its scan: placed with poses interpolated towards the next
  // scan's, so the map moves with the vehicle's motion (≥ 1 m/s · 20 ms = 2 cm, 1/5 of
  // a cell) — the times are used, not only read.
  write_clouds(d.seq, CloudKind::kPcdTimed, d.dir / "pcd-time20", 0.02F);
  r = run_terrastat(
      ingest_args(d, (d.dir / "pcd-time20").string(), poses, (d.dir / "out-time20").string()));
  REQUIRE(r.exit_code == 0);
  const MapDiff diff =
      compare_terrain_files(d.ref_map, (d.dir / "out-time20").string() + "/terrain.tstat", kTolM);
  REQUIRE(diff.error.empty());
  CHECK_FALSE(same_map(diff));
}

TEST_CASE("each pose format gives the same map", "[io]") {
  Drive& d = drive();
  const fs::path scans = d.dir / "bin-poses";
  write_clouds(d.seq, CloudKind::kKittiBin, scans);
  const std::pair<PoseKind, const char*> kinds[] = {{PoseKind::kKitti, "kitti"},
                                                    {PoseKind::kKittiCalib, "kitti-calib"},
                                                    {PoseKind::kTum, "tum"},
                                                    {PoseKind::kCsvQuat, "csv-quaternion"},
                                                    {PoseKind::kCsvRpy, "csv-rpy"}};
  for (const auto& [kind, name] : kinds) {
    SECTION(name) {
      const bool csv = kind == PoseKind::kCsvQuat || kind == PoseKind::kCsvRpy;
      const fs::path poses = d.dir / (std::string(name) + (csv ? ".csv" : ".txt"));
      const fs::path calib = d.dir / "calib.txt";
      write_poses(d.seq, kind, poses, calib);
      const std::string out = (d.dir / ("out-pose-" + std::string(name))).string();
      auto args = ingest_args(d, scans.string(), poses.string(), out);
      if (kind == PoseKind::kTum) {
        args.insert(args.end(), {"--pose-format", "tum"});
      }
      if (kind == PoseKind::kKittiCalib) {
        args.insert(args.end(), {"--calib", calib.string()});
      }
      const auto r = run_terrastat(args);
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      check_same_map(out);
    }
  }
}

TEST_CASE("a fixed pose maps as a sequence standing at that pose", "[io]") {
  Drive& d = drive();
  sim::Sequence still = d.seq;
  still.batches.resize(40);
  for (auto& b : still.batches) {
    const TimeNs t = b.reported.t_ns;
    b.reported = d.seq.batches.front().reported;
    b.reported.t_ns = t;
  }
  REQUIRE(sim::write_sequence(still, (d.dir / "still.tsq").string()).empty());
  REQUIRE(run_terrastat({"replay", (d.dir / "still.tsq").string(), "--out",
                         (d.dir / "still-ref").string(), "--extent", kExtent, "--quiet"})
              .exit_code == 0);
  const auto scans = write_clouds(still, CloudKind::kCsv, d.dir / "still-csv");
  const Eigen::Isometry3d l = lidar_in_map(still.batches.front().reported, still.mount);
  const Eigen::Matrix3d& m = l.linear();
  constexpr double kToDeg = 180.0 / std::numbers::pi;
  char pose[256];
  std::snprintf(pose, sizeof pose, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", l.translation().x(),
                l.translation().y(), l.translation().z(), std::atan2(m(2, 1), m(2, 2)) * kToDeg,
                -std::asin(m(2, 0)) * kToDeg, std::atan2(m(1, 0), m(0, 0)) * kToDeg);
  std::vector<std::string> args = {"ingest",
                                   "--pose",
                                   pose,
                                   "--out",
                                   (d.dir / "still-out").string(),
                                   "--mount",
                                   mount_arg(still.mount),
                                   "--position-sigma",
                                   "0.02",
                                   "--attitude-sigma",
                                   "0.5",
                                   "--extent",
                                   kExtent,
                                   "--quiet"};
  args.insert(args.end(), scans.begin(), scans.end());
  const auto r = run_terrastat(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  check_same_map((d.dir / "still-ref/terrain.tstat").string(), (d.dir / "still-out").string());
}

TEST_CASE("negative control: one pose moved by 1 m changes the map", "[io]") {
  Drive& d = drive();
  const fs::path scans = d.dir / "bin-shift";
  write_clouds(d.seq, CloudKind::kKittiBin, scans);
  const fs::path poses = d.dir / "shifted.txt";
  // The batch with the most points, so the shift moves many returns; not the first, whose
  // pose centres the maps' window (moving it would move the whole grid).
  std::size_t most = 1;
  for (std::size_t i = 1; i < d.seq.batches.size(); ++i) {
    if (d.seq.batches[i].points.size() > d.seq.batches[most].points.size()) {
      most = i;
    }
  }
  write_poses(d.seq, PoseKind::kKitti, poses, {}, 1.0, most);
  const std::string out = (d.dir / "out-shift").string();
  const auto r = run_terrastat(ingest_args(d, scans.string(), poses.string(), out));
  REQUIRE(r.exit_code == 0);
  const MapDiff diff = compare_terrain_files(d.ref_map, out + "/terrain.tstat", kTolM);
  REQUIRE(diff.error.empty());
  INFO("moved " << diff.moved_returns << " of " << diff.returns_a << ", differing "
                << diff.differing);
  CHECK_FALSE(same_map(diff));
}

TEST_CASE("bad scans and poses are refused, naming the file, writing nothing", "[io]") {
  Drive& d = drive();
  const fs::path base = d.dir / "bad";
  fs::create_directories(base);
  sim::Sequence small = d.seq;
  small.batches.resize(3);
  const auto bins = write_clouds(small, CloudKind::kKittiBin, base / "bin");
  const auto pcds = write_clouds(small, CloudKind::kPcdAscii, base / "pcd");
  const auto plys = write_clouds(small, CloudKind::kPlyBinary, base / "ply");
  write_poses(small, PoseKind::kKitti, base / "poses.txt", {});
  write_poses(small, PoseKind::kTum, base / "poses.tum", {});
  // A negative control for the table: the intact inputs map.
  REQUIRE(run_terrastat({"ingest", (base / "bin").string(), "--poses",
                         (base / "poses.txt").string(), "--out", (base / "ok").string(), "--quiet"})
              .exit_code == 0);

  const auto truncate = [](const std::string& p, std::uintmax_t by) {
    fs::resize_file(p, fs::file_size(p) - by);
  };
  const auto replace_text = [](const std::string& p, const std::string& from,
                               const std::string& to) {
    std::ifstream in(p, std::ios::binary);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    s.replace(at, from.size(), to);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
  };
  struct Bad {
    const char* what;
    std::string scans;
    std::string poses;
    std::vector<std::string> extra;
    std::string named;   // the file the message must name
    const char* reason;  // and a piece of the reason
  };
  // Damage copies of the intact files, one cause each.
  fs::copy(base / "bin", base / "bin-trunc", fs::copy_options::recursive);
  truncate((base / "bin-trunc" / "scan_000001.bin").string(), 5);
  fs::copy(base / "pcd", base / "pcd-header", fs::copy_options::recursive);
  replace_text((base / "pcd-header" / "scan_000002.pcd").string(), "FIELDS x y z", "FIELDS a b c");
  fs::copy(base / "pcd", base / "pcd-trunc", fs::copy_options::recursive);
  truncate((base / "pcd-trunc" / "scan_000000.pcd").string(), 40);
  fs::copy(base / "ply", base / "ply-trunc", fs::copy_options::recursive);
  truncate((base / "ply-trunc" / "scan_000001.ply").string(), 3);
  fs::copy(base / "ply", base / "ply-big", fs::copy_options::recursive);
  replace_text((base / "ply-big" / "scan_000000.ply").string(), "binary_little_endian",
               "binary_big_endian");
  fs::copy_file(base / "poses.tum", base / "nan.tum");
  {
    std::ifstream in(base / "nan.tum");
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto line2 = s.find('\n', s.find('\n') + 1) + 1;  // after the comment and pose 0
    const auto sp = s.find(' ', line2);
    s.replace(sp + 1, s.find(' ', sp + 1) - sp - 1, "nan");  // pose 1's x
    std::ofstream(base / "nan.tum", std::ios::trunc) << s;
  }
  fs::copy_file(base / "poses.txt", base / "short.txt");
  truncate((base / "short.txt").string(), 1);  // keeps 3 lines: cut the last line's end only
  {
    std::ofstream two(base / "two.txt");
    std::ifstream in(base / "poses.txt");
    std::string line;
    for (int i = 0; i < 2 && std::getline(in, line); ++i) {
      two << line << '\n';
    }
  }
  fs::copy_file(base / "poses.txt", base / "garbage.txt");
  replace_text((base / "garbage.txt").string(), " ", " x");

  const std::string kitti = (base / "poses.txt").string();
  const std::string tum = (base / "poses.tum").string();
  const std::vector<Bad> cases = {
      {"truncated KITTI scan",
       (base / "bin-trunc").string(),
       kitti,
       {},
       (base / "bin-trunc" / "scan_000001.bin").string(),
       "not a whole number"},
      {"PCD without x y z",
       (base / "pcd-header").string(),
       kitti,
       {},
       (base / "pcd-header" / "scan_000002.pcd").string(),
       "no x, y, z"},
      {"truncated PCD",
       (base / "pcd-trunc").string(),
       kitti,
       {},
       (base / "pcd-trunc" / "scan_000000.pcd").string(),
       "truncated"},
      {"truncated PLY",
       (base / "ply-trunc").string(),
       kitti,
       {},
       (base / "ply-trunc" / "scan_000001.ply").string(),
       "truncated"},
      {"big-endian PLY",
       (base / "ply-big").string(),
       kitti,
       {},
       (base / "ply-big" / "scan_000000.ply").string(),
       "not supported"},
      {"NaN in a TUM pose",
       (base / "bin").string(),
       (base / "nan.tum").string(),
       {"--pose-format", "tum"},
       (base / "nan.tum").string(),
       "not finite"},
      {"two poses for three scans",
       (base / "bin").string(),
       (base / "two.txt").string(),
       {},
       "3 scans but 2 poses",
       "each scan needs its pose"},
      {"garbage in a KITTI pose",
       (base / "bin").string(),
       (base / "garbage.txt").string(),
       {},
       (base / "garbage.txt").string(),
       "expected 12 numbers"},
      {"a TUM file read as KITTI",
       (base / "bin").string(),
       tum,
       {"--pose-format", "kitti"},
       tum,
       "expected 12 numbers"},
      {"missing pose file",
       (base / "bin").string(),
       (base / "none.txt").string(),
       {},
       (base / "none.txt").string(),
       "cannot open"},
      {"a folder as the pose file",
       (base / "bin").string(),
       (base / "bin").string(),
       {},
       (base / "bin").string(),
       "is a directory"},
  };
  for (const Bad& c : cases) {
    INFO(c.what);
    const std::string out = (base / "out-bad").string();
    std::vector<std::string> args = {"ingest", c.scans, "--poses", c.poses, "--out", out};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = run_terrastat(args);
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(c.named) != std::string::npos);
    CHECK(r.err.find(c.reason) != std::string::npos);
    CHECK_FALSE(fs::exists(fs::path(out) / "terrain.tstat"));
  }
  // The short-by-a-newline pose file is still three poses: a last line without "\n" counts.
  CHECK(run_terrastat({"ingest", (base / "bin").string(), "--poses", (base / "short.txt").string(),
                       "--out", (base / "ok-short").string(), "--quiet"})
            .exit_code == 0);
  // The command rule (docs/cli.md) as test/cli checks it for the other commands.
  const auto unknown = run_terrastat({"ingest", "--bogus", "x"});
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err.find("--bogus") != std::string::npos);
  CHECK(unknown.out.empty());
  CHECK(run_terrastat({"ingest", "--json=1", "x"}).exit_code == 2);
  RunOptions full;
  full.stdout_path = "/dev/full";
  const auto help = run_terrastat({"ingest", "--help"}, full);
  CHECK(help.exit_code == 1);
  CHECK(help.err.find("writing standard output failed") != std::string::npos);
  // Usage errors: exit 2.
  CHECK(run_terrastat({"ingest", (base / "bin").string(), "--out", (base / "u").string()})
            .exit_code == 2);
  CHECK(run_terrastat({"ingest", (base / "bin").string(), "--poses", kitti, "--pose", "0,0,0,0,0,0",
                       "--out", (base / "u").string()})
            .exit_code == 2);
  CHECK(run_terrastat({"ingest", (base / "bin").string(), "--pose", "0,0,nan,0,0,0", "--out",
                       (base / "u").string()})
            .exit_code == 2);
}

namespace {

void gzip_file(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gzFile f = gzopen(to.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size())) ==
          static_cast<int>(bytes.size()));
  REQUIRE(gzclose(f) == Z_OK);
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("replay --pcap of a .pcap.gz builds the plain capture's maps", "[io][pcap]") {
  Drive& d = drive();
  const fs::path pcap = d.dir / "wire.pcap";
  const fs::path ins = d.dir / "wire-ins.bin";
  REQUIRE(run_terrastat({"simulate", "--pcap", pcap.string(), "--ins", ins.string(), "--length",
                         "2", "--quiet"})
              .exit_code == 0);
  gzip_file(pcap, d.dir / "wire.pcap.gz");
  CHECK(fs::file_size(d.dir / "wire.pcap.gz") < fs::file_size(pcap));  // really compressed
  const auto plain = run_terrastat({"replay", "--pcap", pcap.string(), "--ins", ins.string(),
                                    "--out", (d.dir / "wire-plain").string()});
  const auto gz = run_terrastat({"replay", "--pcap", (d.dir / "wire.pcap.gz").string(), "--ins",
                                 ins.string(), "--out", (d.dir / "wire-gz").string()});
  REQUIRE(plain.exit_code == 0);
  REQUIRE(gz.exit_code == 0);
  for (const char* f : {"terrain.tstat", "traversability.tstat"}) {
    const std::string a = file_bytes(d.dir / "wire-plain" / f);
    CHECK(a.size() > 1000);
    CHECK(a == file_bytes(d.dir / "wire-gz" / f));
  }
  // decode reports the same points from both.
  const auto da = run_terrastat({"decode", pcap.string(), "--json"});
  const auto db = run_terrastat({"decode", (d.dir / "wire.pcap.gz").string(), "--json"});
  REQUIRE(da.exit_code == 0);
  const auto without_file = [](std::string s) {  // the summaries differ only in "file"
    const auto at = s.find("\"file\":");
    return at == std::string::npos ? s : s.erase(at, s.find(',', at) - at);
  };
  CHECK(without_file(da.out).find("\"points\":") != std::string::npos);
  CHECK(without_file(da.out) == without_file(db.out));
  // A cut .gz is an error naming gzip, not a shorter capture.
  const std::string z = file_bytes(d.dir / "wire.pcap.gz");
  std::ofstream(d.dir / "cut.pcap.gz", std::ios::binary) << z.substr(0, z.size() / 2);
  const auto cut = run_terrastat({"decode", (d.dir / "cut.pcap.gz").string()});
  CHECK(cut.exit_code == 1);
  CHECK(cut.err.find("gzip") != std::string::npos);
}
