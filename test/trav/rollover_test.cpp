// Rollover hazard: exact planes, noisy planes against Monte Carlo, degenerate cases.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "core/trav/rollover/rollover.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Fills every fine cell with one return on the plane z = z0 + gx·x + gy·y (map frame),
// plus optional N(0, noise²).
void plane(TerrainMap& map, double z0, double gx, double gy, double noise, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, noise > 0.0 ? noise : 1.0);
  const RingWindow& w = map.window();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const double x = (w.origin().x + lx + 0.5) * map.resolution();
      const double y = (w.origin().y + ly + 0.5) * map.resolution();
      const double e = noise > 0.0 ? n(*rng) : 0.0;
      map.add_sample(x, y, z0 + gx * x + gy * y + e, 100.0);
    }
  }
}

}  // namespace

TEST_CASE("exact planes: known roll and pitch, zero residual", "[trav][rollover]") {
  RolloverConfig cfg;
  for (double yaw : {0.0, 0.3, 1.2, -2.5}) {
    for (double roll_deg : {0.0, 5.0, -12.0, 25.0}) {
      // A plane whose slope across the heading is tan(roll) and along it tan(8°).
      const double tr = std::tan(roll_deg * kPi / 180.0);
      const double tp = std::tan(8.0 * kPi / 180.0);
      const double gx = tp * std::cos(yaw) - tr * std::sin(yaw);
      const double gy = tp * std::sin(yaw) + tr * std::cos(yaw);
      TerrainMap map = test::make_map(60);
      plane(map, 300.0, gx, gy, 0.0, nullptr);
      RolloverAnalysis ra(cfg, map.resolution());
      const RollResult r = ra.evaluate(map, PathPose{6.0, 6.0, yaw});
      INFO("yaw " << yaw << " roll " << roll_deg);
      REQUIRE(r.ok());
      CHECK(r.roll_rad == Approx(roll_deg * kPi / 180.0).margin(1e-9));
      CHECK(r.pitch_rad == Approx(8.0 * kPi / 180.0).margin(1e-9));
      CHECK(r.residual_var_m2 < 1e-18);
      CHECK(r.cells > 4 * cfg.min_cells_per_patch);
      // σ -> 0: the answer is deterministic against roll_max (20°).
      CHECK(r.p_roll == (std::fabs(roll_deg) > 20.0 ? 1.0 : 0.0));
    }
  }
}

TEST_CASE("noisy planes: sigma of roll matches Monte Carlo within 10 %", "[trav][rollover]") {
  RolloverConfig cfg;
  const double noise = 0.05;
  const double roll = 10.0 * kPi / 180.0;
  std::mt19937_64 rng(11);
  std::vector<double> rolls;
  double sigma_sum = 0.0;
  const int runs = 1500;
  RolloverAnalysis ra(cfg, 0.2);
  for (int k = 0; k < runs; ++k) {
    TerrainMap map = test::make_map(40);
    plane(map, 0.0, 0.0, std::tan(roll), noise, &rng);
    const RollResult r = ra.evaluate(map, PathPose{4.0, 4.0, 0.0});
    REQUIRE(r.ok());
    rolls.push_back(r.roll_rad);
    sigma_sum += r.sigma_roll_rad;
  }
  double mean = 0.0;
  for (double v : rolls) {
    mean += v / runs;
  }
  double var = 0.0;
  for (double v : rolls) {
    var += (v - mean) * (v - mean) / (runs - 1);
  }
  const double mc_sigma = std::sqrt(var);
  const double fit_sigma = sigma_sum / runs;
  INFO("Monte Carlo " << mc_sigma << " fit " << fit_sigma);
  CHECK(std::fabs(fit_sigma - mc_sigma) < 0.10 * mc_sigma);
  CHECK(mean == Approx(roll).margin(3.0 * mc_sigma / std::sqrt(runs) + 1e-4));
}

TEST_CASE("too few cells, unknown patches and patches off the map", "[trav][rollover]") {
  RolloverConfig cfg;
  SECTION("an empty map is unknown, not safe") {
    TerrainMap map = test::make_map(40);
    RolloverAnalysis ra(cfg, 0.2);
    const RollResult r = ra.evaluate(map, PathPose{4.0, 4.0, 0.0});
    CHECK(r.status == RollStatus::kUnknown);
    CHECK_FALSE(r.ok());
  }
  SECTION("tiny patches under one cell each: four points, no residual freedom") {
    RolloverConfig tiny = cfg;
    tiny.vehicle.patch_length_m = 0.05;
    tiny.vehicle.patch_width_m = 0.05;
    tiny.min_cells_per_patch = 1;
    TerrainMap map = test::make_map(40);
    plane(map, 0.0, 0.0, 0.1, 0.0, nullptr);
    RolloverAnalysis ra(tiny, 0.2);
    // Patch centres in the middle of cells: exactly one cell each, Q = 4 > 3 is allowed.
    const RollResult four = ra.evaluate(map, PathPose{4.0, 4.1, 0.0});
    CHECK(four.cells == 4);
    CHECK(four.ok());
    tiny.min_cells_per_patch = 2;
    RolloverAnalysis strict(tiny, 0.2);
    CHECK(strict.evaluate(map, PathPose{4.0, 4.1, 0.0}).status == RollStatus::kUnknown);
  }
  SECTION("a wheel patch off the map") {
    TerrainMap map = test::make_map(40);
    plane(map, 0.0, 0.0, 0.1, 0.0, nullptr);
    RolloverAnalysis ra(cfg, 0.2);
    CHECK(ra.evaluate(map, PathPose{0.5, 4.0, 0.0}).status == RollStatus::kOffMap);
    CHECK(ra.evaluate(map, PathPose{4.0, 7.5, 0.0}).status == RollStatus::kOffMap);
  }
  SECTION("collinear points are rank deficient") {
    RolloverConfig line = cfg;
    line.vehicle.track_width_m = 1e-3;  // left and right wheels on the same cells
    line.vehicle.patch_width_m = 0.05;
    line.vehicle.patch_length_m = 1.0;
    line.min_cells_per_patch = 1;
    TerrainMap map = test::make_map(40);
    plane(map, 0.0, 0.0, 0.1, 0.0, nullptr);
    RolloverAnalysis ra(line, 0.2);
    CHECK(ra.evaluate(map, PathPose{4.1, 4.1, 0.0}).status == RollStatus::kRankDeficient);
  }
}

TEST_CASE("a path reports unknown if any pose is unknown; no allocation", "[trav][rollover]") {
  RolloverConfig cfg;
  TerrainMap map = test::make_map(100);  // 20 m
  plane(map, 0.0, 0.0, std::tan(0.3), 0.0, nullptr);
  RolloverAnalysis ra(cfg, 0.2);
  std::vector<PathPose> path(30);
  std::vector<RollResult> out(30);
  arc_path(PathPose{5.0, 10.0, 0.0}, 0.05, 0.3, path);
  const test::AllocationScope scope;
  const PathRollResult pr = ra.evaluate_path(map, path, out);
  CHECK(scope.count() == 0);
  CHECK(pr.known);
  CHECK(pr.poses == 30);
  // Turning left on a slope rising to the north: the roll shrinks as the heading turns.
  CHECK(out[0].roll_rad == Approx(0.3).margin(1e-9));
  CHECK(pr.worst == 0);
  CHECK(out[29].roll_rad < out[0].roll_rad);
  // Drive the same arc off the map's end: unknown.
  arc_path(PathPose{15.0, 10.0, 0.0}, 0.0, 0.3, path);
  const PathRollResult off = ra.evaluate_path(map, path, out);
  CHECK_FALSE(off.known);
  CHECK(off.poses_unknown > 0);
}

TEST_CASE("arc_path lies on the circle of its curvature", "[trav][rollover]") {
  std::vector<PathPose> path(50);
  const double k = 0.2;
  arc_path(PathPose{1.0, 2.0, 0.7}, k, 0.25, path);
  // Centre of curvature: left of the start heading at 1/k.
  const double cx = 1.0 - std::sin(0.7) / k;
  const double cy = 2.0 + std::cos(0.7) / k;
  for (std::size_t i = 0; i < path.size(); ++i) {
    CHECK(std::hypot(path[i].x - cx, path[i].y - cy) == Approx(1.0 / k));
    CHECK(path[i].yaw == Approx(0.7 + k * 0.25 * static_cast<double>(i)));
  }
}
