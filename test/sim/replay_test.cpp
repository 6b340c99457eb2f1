// The Quick start's pipeline (simulated drive -> sequence -> local -> global map) checked
// against the simulator's ground truth, not against its own output.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tools/sim/drive.hpp"
#include "tools/sim/replay.hpp"

namespace {

using terrastat::sim::Scene;

const terrastat::sim::Sequence& demo_sequence() {
  static const auto seq = [] {
    terrastat::sim::DriveConfig cfg;
    cfg.length_m = 16.0;
    return terrastat::sim::simulate_drive(Scene::demo(), terrastat::sim::LidarModel::vlp16(), cfg);
  }();
  return seq;
}

bool near_box_edge(const Scene& s, double x, double y, double margin) {
  for (const auto& b : s.boxes()) {
    if (x > b.x0 - margin && x < b.x1 + margin && y > b.y0 - margin && y < b.y1 + margin) {
      return true;
    }
  }
  return false;
}

// RMS of (cell mean - true height) over well-observed open-ground cells near the path.
double rms_error(const terrastat::GlobalTerrainMap& m, const Scene& scene, std::size_t& cells) {
  double sum = 0;
  cells = 0;
  for (std::int32_t gy = -40; gy < 40; ++gy) {
    for (std::int32_t gx = 0; gx < 80; ++gx) {
      const auto* c = m.find({gx, gy});
      const double x = (gx + 0.5) * m.resolution(), y = (gy + 0.5) * m.resolution();
      if (c == nullptr || c->n < 5 || near_box_edge(scene, x, y, 0.5)) {
        continue;
      }
      const double e = c->mean() - scene.height(x, y);
      sum += e * e;
      ++cells;
    }
  }
  return std::sqrt(sum / static_cast<double>(cells));
}

terrastat::sim::ReplayOptions options(
    terrastat::WeightMode mode = terrastat::WeightMode::kInverseVariance) {
  terrastat::sim::ReplayOptions o;
  terrastat::GlobalMapConfig w;  // the dense window the checks read (the tiles hold more)
  w.extent_x_m = 100.0;
  w.extent_y_m = 100.0;
  o.window = w;
  o.local.weight.mode = mode;
  return o;
}

}  // namespace

TEST_CASE("replayed terrain matches the ground truth of the open ground", "[replay]") {
  const auto r = terrastat::sim::replay(demo_sequence(), options());
  CHECK(r.counts.invalid == 0);
  std::size_t cells = 0;
  const double rms = rms_error(*r.global, Scene::demo(), cells);
  INFO("rms " << rms << " over " << cells << " cells");
  CHECK(cells > 1000);
  CHECK(rms < 0.05);  // 0.5° INS attitude noise at <= 16 m, averaged over many returns
}

TEST_CASE("the crate stands 0.6 m above the ground in the map", "[replay]") {
  const auto r = terrastat::sim::replay(demo_sequence(), options());
  const Scene s = Scene::demo();
  // Centre of the crate at x 8..9, y 3..4.5.
  const auto* c =
      r.global->find({static_cast<std::int32_t>(8.5 / 0.2), static_cast<std::int32_t>(3.7 / 0.2)});
  REQUIRE(c != nullptr);
  REQUIRE(c->n > 0);
  CHECK(c->mean() - s.ground(8.5, 3.7) == Approx(0.6).margin(0.05));
}

TEST_CASE("inverse-variance weights beat simple averaging against ground truth", "[replay]") {
  // The paper's §4.2.1 claim (weighted vs simple statistics), on this scene.
  const auto rw = terrastat::sim::replay(demo_sequence(), options());
  const auto rs = terrastat::sim::replay(demo_sequence(), options(terrastat::WeightMode::kUniform));
  std::size_t nw = 0, ns = 0;
  const double ew = rms_error(*rw.global, Scene::demo(), nw);
  const double es = rms_error(*rs.global, Scene::demo(), ns);
  INFO("weighted " << ew << " simple " << es);
  CHECK(nw == ns);
  CHECK(ew < es);
}

namespace {

// Largest fused P(O) over the traversability cells overlapping a box grown by `grow`.
double max_p_obstacle(const terrastat::GlobalTravMap& m, double x0, double y0, double x1, double y1,
                      double grow) {
  const double res = m.grid().resolution_m;
  double worst = -1.0;
  for (auto gy = static_cast<std::int32_t>(std::floor((y0 - grow) / res));
       gy <= static_cast<std::int32_t>(std::floor((y1 + grow) / res)); ++gy) {
    for (auto gx = static_cast<std::int32_t>(std::floor((x0 - grow) / res));
         gx <= static_cast<std::int32_t>(std::floor((x1 + grow) / res)); ++gx) {
      const auto* c = m.find({gx, gy});
      if (c != nullptr && c->known()) {
        worst = std::max(worst, c->tau);
      }
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("traversability flags the true obstacles and not the open path", "[replay][trav]") {
  auto opt = options();
  // Rollover over the last 8 m of the 16 m drive: ground the lidar saw ahead of the vehicle.
  // Nearer the start, the rear wheels stand in the blind circle (the -15° beam first meets
  // the ground 6.7 m out) with only a cell or two of data: genuinely (nearly) unknown.
  opt.rollover_path_m = 8.0;
  // The figures below are the paper's closed form (eq. 13-18), so this checks that method;
  // the default fine-step detector is scored in test/sim/detector_experiment_test.cpp.
  opt.trav.method = terrastat::TravMethod::kPaper;
  const auto r = terrastat::sim::replay(demo_sequence(), opt);
  const auto& g = *r.global_trav;
  const Scene s = Scene::demo();
  // The 0.6 m crate and the 1.0 m block stand above the 0.35 m step limit. Their edge cells
  // mix returns from the vertical faces, whose spread (h/sqrt(12): 0.17 m for the crate)
  // enters σ_Δz (paper §3.4.1): for Δz = 0.6 m, σ_Δz ≈ 0.2 m the closed form gives
  // P(O) ≈ 0.89, so the crate is an obstacle at the paper's 85 % level, the block at 95 %.
  CHECK(max_p_obstacle(g, 8.0, 3.0, 9.0, 4.5, 0.2) >= 0.85);
  CHECK(max_p_obstacle(g, 14.0, -4.5, 15.5, -3.0, 0.2) >= 0.95);
  // The 0.2 m kerb is below it: at most a minority of phantom doubt.
  CHECK(max_p_obstacle(g, 20.0, 2.0, 22.0, 2.6, 0.0) < 0.5);
  // Open ground along the driven path, away from every box: (almost) nothing flagged.
  std::size_t cells = 0, flagged = 0;
  for (double x = 1.0; x < 15.0; x += 0.4) {
    for (double y = -2.0; y < 2.0; y += 0.4) {
      const auto* c = g.find({static_cast<std::int32_t>(std::floor(x / 0.4)),
                              static_cast<std::int32_t>(std::floor(y / 0.4))});
      if (c != nullptr && c->known() && !near_box_edge(s, x, y, 0.8)) {
        ++cells;
        flagged += c->tau >= 0.95 ? 1U : 0U;
      }
    }
  }
  INFO(flagged << " of " << cells << " open cells flagged");
  CHECK(cells > 200);
  CHECK(flagged * 100 <= cells);
  // Rollover along the driven path on gently sloped ground: known, and far from the limit.
  CHECK(r.path_roll.known);
  CHECK(r.path_roll.max_p_roll < 0.05);
}
