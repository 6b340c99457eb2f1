// terrastat ingest on bad scans and poses: each refused with exit 1 (2 for usage) and a
// message naming the file, nothing written; the intact inputs map (negative control).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "test/cli/cli_driver.hpp"
#include "test/io/ingest_drive.hpp"

namespace fs = std::filesystem;
using namespace terrastat;
using namespace terrastat::test;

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
