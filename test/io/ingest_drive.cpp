#include "test/io/ingest_drive.hpp"

#include <unistd.h>

#include <numbers>

#include "test/cli/cli_driver.hpp"

namespace terrastat::test {

namespace fs = std::filesystem;

Drive::Drive() {
  dir = fs::temp_directory_path() / ("terrastat_io_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto sim =
      run_terrastat({"simulate", "--out", (dir / "sim.tsq").string(), "--length", "4", "--quiet"});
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
  const auto rep = run_terrastat(
      {"replay", (dir / "ref.tsq").string(), "--out", (dir / "ref").string(), "--extent", kExtent});
  REQUIRE(rep.exit_code == 0);
  ref_map = (dir / "ref" / "terrain.tstat").string();
}

Drive::~Drive() { fs::remove_all(dir); }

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

namespace {

// Returns that may cross a cell edge (io_fixture.hpp): a pose a few double ulps off moves a
// return by ~1e-14 m, so only a return that close to an edge can change cells — about
// 1e-13 of them, none in practice (the test measures 0 on every format). 1e-4 of the
// returns (~6 here) is lenient for that and still far below the negative control, where
// one batch's pose moved by 1 m moves ~5e-3 of the returns.
constexpr double kMaxMovedShare = 1e-4;

}  // namespace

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

}  // namespace terrastat::test
