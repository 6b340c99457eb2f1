// terrastat ingest against the .tsq path: a simulated drive (terrastat simulate) is written
// as a .tsq and, with the same points and poses, as each cloud format (one file per batch)
// and each pose format; the maps `replay` and `ingest` build must agree cell by cell
// (test/io/ingest_drive.hpp). A pose moved by 1 m must change the map (negative control).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "test/cli/cli_driver.hpp"
#include "test/io/ingest_drive.hpp"

namespace fs = std::filesystem;
using namespace terrastat;
using namespace terrastat::test;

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
