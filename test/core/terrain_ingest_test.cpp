// Ingest: sensor frame -> map frame checked against an independent Eigen composition, the
// drop counters by cause, and no allocation after construction.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using terrastat::LidarPoint;

Eigen::Matrix3d rot(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

LidarPoint pt(double x, double y, double z) {
  LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  return p;
}

}  // namespace

TEST_CASE("a return lands where the composed pose and extrinsic put it", "[ingest]") {
  terrastat::TerrainMapConfig cfg;
  cfg.max_height_m = 50.0;
  cfg.min_height_m = -50.0;
  terrastat::Pose pose;
  pose.x = 10.3;
  pose.y = -4.1;
  pose.z = 250.0;
  pose.roll = 0.05;
  pose.pitch = -0.03;
  pose.yaw = 1.2;
  terrastat::Extrinsic ext{0.8, 0.1, 1.7, 0.01, 0.2, -0.05};
  terrastat::TerrainMap map(cfg);
  map.scroll_to(pose.x, pose.y, nullptr);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  for (int i = 0; i < 200; ++i) {
    const LidarPoint p = pt(u(rng), u(rng), -1.5 + 0.05 * u(rng));
    const Eigen::Vector3d s(p.x, p.y, p.z);
    const Eigen::Vector3d m =
        rot(pose.roll, pose.pitch, pose.yaw) *
            (rot(ext.roll, ext.pitch, ext.yaw) * s + Eigen::Vector3d(ext.x, ext.y, ext.z)) +
        Eigen::Vector3d(pose.x, pose.y, pose.z);
    terrastat::TerrainMap one(cfg);
    one.scroll_to(pose.x, pose.y, nullptr);
    const auto c = one.ingest(std::span(&p, 1), pose, ext);
    REQUIRE(c.accepted == 1);
    // The locating pass rotates in float (locate_simd.hpp): for |p| <= 22 m the error is a
    // few float ulps of 22 m, well under 2e-5 m. Returns that close to a cell border may
    // legitimately land on either side, so those are not checked for their cell.
    const double fx = m.x() / cfg.resolution_m, fy = m.y() / cfg.resolution_m;
    if (std::fabs(fx - std::round(fx)) * cfg.resolution_m < 1e-4 ||
        std::fabs(fy - std::round(fy)) * cfg.resolution_m < 1e-4) {
      continue;
    }
    const auto* cell = one.find(one.cell_of(m.x(), m.y()));
    REQUIRE(cell != nullptr);
    CHECK(cell->n == 1);
    CHECK(cell->mean() == Approx(m.z()).epsilon(0).margin(2e-5));
  }
}

TEST_CASE("returns are dropped and counted by cause", "[ingest]") {
  terrastat::TerrainMapConfig cfg;  // 60 m map, band [-3, 3] m, range [0.5, 120] m
  terrastat::TerrainMap map(cfg);
  terrastat::Pose pose;
  const terrastat::Extrinsic ext{};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<LidarPoint> pts = {
      pt(5, 0, -1),      // accepted
      pt(0.1, 0, -0.1),  // out of range: inside the vehicle
      pt(200, 0, 0),     // out of range: too far
      pt(5, 0, -4),      // out of band
      pt(5, 0, 3.5),     // out of band
      pt(45, 0, 0),      // outside the 60 m window
      pt(nan, 0, 0),     // invalid
      pt(0, inf, 0),     // invalid
  };
  const auto c = map.ingest(pts, pose, ext);
  CHECK(c.accepted == 1);
  CHECK(c.out_of_range == 2);
  CHECK(c.out_of_band == 2);
  CHECK(c.outside_map == 1);
  CHECK(c.invalid == 2);
  CHECK(c.total() == pts.size());
  pose.roll = std::nan("");
  const auto bad = map.ingest(pts, pose, ext);
  CHECK(bad.invalid == pts.size());
  CHECK(map.totals().total() == 2 * pts.size());
  std::size_t filled = 0;
  for (const auto& cell : map.slots()) {
    filled += cell.empty() ? 0U : 1U;
    CHECK(std::isfinite(cell.sw));
  }
  CHECK(filled == 1);
}

TEST_CASE("per-return poses place each return with its own pose", "[ingest]") {
  terrastat::TerrainMapConfig cfg;
  terrastat::TerrainMap map(cfg);
  std::vector<terrastat::Pose> poses(3);
  poses[1].x = 2.0;
  poses[2].x = 4.0;
  poses[2].yaw = M_PI / 2;
  const std::vector<LidarPoint> pts = {pt(1, 0, -1), pt(1, 0, -1), pt(1, 0, -1), pt(1, 0, -1)};
  const auto c = map.ingest(pts, poses, terrastat::Extrinsic{});
  CHECK(c.accepted == 3);
  CHECK(c.invalid == 1);  // the fourth return has no pose
  CHECK(map.find(map.cell_of(1.0, 0.0))->n == 1);
  CHECK(map.find(map.cell_of(3.0, 0.0))->n == 1);
  CHECK(map.find(map.cell_of(4.0, 1.0))->n == 1);
}

TEST_CASE("ingest and scroll allocate nothing after construction", "[ingest][alloc]") {
  terrastat::TerrainMapConfig cfg;
  terrastat::TerrainMap map(cfg);
  std::vector<LidarPoint> pts(20000);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-25.0, 25.0);
  for (auto& p : pts) {
    p = pt(u(rng), u(rng), -1.0);
  }
  std::vector<terrastat::Pose> poses(pts.size());
  struct NullSink final : terrastat::CellSink {
    std::size_t n = 0;
    void absorb(terrastat::CellIndex, const terrastat::CellStats&) noexcept override { ++n; }
  } sink;
  const terrastat::test::AllocationScope scope;
  terrastat::Pose pose;
  std::size_t changed = 0;
  for (int i = 0; i < 50; ++i) {
    pose.x = 0.37 * i;
    pose.y = -0.21 * i;
    map.scroll_to(pose.x, pose.y, &sink);
    map.ingest(pts, pose, terrastat::Extrinsic{});
    map.ingest(std::span(pts).first(100), std::span(poses).first(100), terrastat::Extrinsic{});
    map.drain_changed_blocks([&](terrastat::CellIndex) { ++changed; });
  }
  map.handover_all(sink);
  CHECK(scope.count() == 0);
  CHECK(sink.n > 0);
  CHECK(changed > 0);
}

TEST_CASE("changed blocks report exactly the blocks touched", "[ingest][changes]") {
  terrastat::TerrainMapConfig cfg;
  cfg.cells_x = 20;
  cfg.cells_y = 20;
  cfg.block_cells = 4;
  cfg.resolution_m = 1.0;
  terrastat::TerrainMap map(cfg);
  map.scroll_to(0.0, 0.0, nullptr);
  map.drain_changed_blocks([](terrastat::CellIndex) {});
  map.add_sample(0.5, 0.5, 0.0, 1.0);    // cell (0,0) -> block (0,0)
  map.add_sample(-0.5, 3.5, 0.0, 1.0);   // cell (-1,3) -> block (-1,0)
  map.add_sample(-4.5, -8.5, 0.0, 1.0);  // cell (-5,-9) -> block (-2,-3)
  std::vector<std::pair<int, int>> got;
  map.drain_changed_blocks([&](terrastat::CellIndex b) { got.emplace_back(b.x, b.y); });
  std::sort(got.begin(), got.end());
  CHECK(got == std::vector<std::pair<int, int>>{{-2, -3}, {-1, 0}, {0, 0}});
  got.clear();
  map.drain_changed_blocks([&](terrastat::CellIndex b) { got.emplace_back(b.x, b.y); });
  CHECK(got.empty());
}

TEST_CASE("the accepted-return hook sees exactly the returns the map took", "[ingest][hook]") {
  struct Recorder final : terrastat::ReturnSink {
    std::vector<std::array<double, 4>> got;
    void absorb(double x, double y, double z, terrastat::TimeNs t) noexcept override {
      got.push_back({x, y, z, static_cast<double>(t)});
    }
  } rec;
  terrastat::TerrainMapConfig cfg;
  terrastat::TerrainMap map(cfg);
  terrastat::Pose pose;
  pose.yaw = 0.4;
  std::vector<LidarPoint> pts;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int i = 0; i < 301; ++i) {  // not a multiple of 4: the tail path too
    pts.push_back(pt(u(rng), u(rng), -1.0 + 0.01 * (i % 7)));
    pts.back().t_ns = 1000 + i;
  }
  const auto c = map.ingest(pts, pose, terrastat::Extrinsic{}, &rec);
  REQUIRE(rec.got.size() == c.accepted);
  CHECK(c.accepted > 100);
  CHECK(c.outside_map > 0);
  std::size_t matched = 0;
  for (const auto& r : rec.got) {
    const auto* cell = map.find(map.cell_of(r[0], r[1]));
    REQUIRE(cell != nullptr);  // the hook's position lies in a mapped cell
    matched += cell->n > 0 ? 1U : 0U;
    const auto i = static_cast<std::size_t>(r[3]) - 1000;  // which return it was
    CHECK(r[2] == Approx(-1.0 + 0.01 * static_cast<double>(i % 7)).epsilon(0).margin(1e-5));
  }
  CHECK(matched == rec.got.size());
}

TEST_CASE("ingest weights equal point_weight in every mode", "[ingest][weight]") {
  // The locating pass computes weights itself, in float: it must agree with weight.hpp.
  for (const auto mode : {terrastat::WeightMode::kInverseVariance, terrastat::WeightMode::kPaperEq5,
                          terrastat::WeightMode::kUniform}) {
    terrastat::TerrainMapConfig cfg;
    cfg.weight.mode = mode;
    cfg.weight.mount_sigma_rad = 0.002;
    terrastat::Pose pose;
    pose.sigma.roll = 0.004;
    pose.sigma.pitch = 0.007;
    const auto terms = terrastat::weight_terms(cfg.weight, pose.sigma.pitch, pose.sigma.roll);
    for (const double r : {0.7, 3.0, 11.0, 29.0}) {
      terrastat::TerrainMap map(cfg);
      // Off the cell borders: there float and double may round to either neighbour.
      const LidarPoint p = pt(r * 0.8 + 0.05, r * 0.6 + 0.05, -1.0);
      REQUIRE(map.ingest(std::span(&p, 1), pose, terrastat::Extrinsic{}).accepted == 1);
      const double r2 = double{p.x} * p.x + double{p.y} * p.y + double{p.z} * p.z;
      const auto* cell = map.find(map.cell_of(p.x, p.y));
      REQUIRE(cell != nullptr);
      INFO("mode " << static_cast<int>(mode) << " range " << r);
      CHECK(cell->sw == Approx(terrastat::point_weight(terms, r2)).epsilon(1e-6));
    }
  }
}
