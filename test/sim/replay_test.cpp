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

terrastat::GlobalMapConfig global_config() {
  terrastat::GlobalMapConfig g;
  g.extent_x_m = 100.0;
  g.extent_y_m = 100.0;
  return g;
}

}  // namespace

TEST_CASE("replayed terrain matches the ground truth of the open ground", "[replay]") {
  const auto r =
      terrastat::sim::replay(demo_sequence(), terrastat::TerrainMapConfig{}, global_config());
  CHECK(r.counts.invalid == 0);
  std::size_t cells = 0;
  const double rms = rms_error(*r.global, Scene::demo(), cells);
  INFO("rms " << rms << " over " << cells << " cells");
  CHECK(cells > 1000);
  CHECK(rms < 0.05);  // 0.5° INS attitude noise at <= 16 m, averaged over many returns
}

TEST_CASE("the crate stands 0.6 m above the ground in the map", "[replay]") {
  const auto r =
      terrastat::sim::replay(demo_sequence(), terrastat::TerrainMapConfig{}, global_config());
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
  terrastat::TerrainMapConfig weighted, simple;
  simple.weight.mode = terrastat::WeightMode::kUniform;
  const auto rw = terrastat::sim::replay(demo_sequence(), weighted, global_config());
  const auto rs = terrastat::sim::replay(demo_sequence(), simple, global_config());
  std::size_t nw = 0, ns = 0;
  const double ew = rms_error(*rw.global, Scene::demo(), nw);
  const double es = rms_error(*rs.global, Scene::demo(), ns);
  INFO("weighted " << ew << " simple " << es);
  CHECK(nw == ns);
  CHECK(ew < es);
}
