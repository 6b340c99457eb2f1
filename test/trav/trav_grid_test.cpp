// The step hazard on whole maps: closed forms, unknown handling, the σ² floor.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/trav/grid/trav_grid.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;
using terrastat::test::fill_blocks;
using terrastat::test::put_block;
using terrastat::test::small_map_config;

namespace {

long double upper_tail_ld(long double x) { return 0.5L * std::erfc(x / std::sqrt(2.0L)); }

// P(|N(dz, s2)| > m), long double, from the tails.
double p_obstacle_ref(double dz, double s2, double m) {
  const long double s = std::sqrt(static_cast<long double>(s2));
  return static_cast<double>(upper_tail_ld((m - dz) / s) + upper_tail_ld((m + dz) / s));
}

const TravCell& at(const TravGrid& g, std::int32_t bx, std::int32_t by) {
  const TravCell* c = g.layer().find(CellIndex{bx, by});
  REQUIRE(c != nullptr);
  return *c;
}

}  // namespace

TEST_CASE("flat cells with known sigma", "[trav][grid]") {
  TerrainMap map = terrastat::test::make_map();
  const double s = 0.1;
  fill_blocks(
      map, [](int, int) { return 5.0; }, s);
  TravGrid grid(map, test::paper_config());
  grid.update(map, nullptr);
  const double want = 1.0 - std::erf(0.35 / (std::sqrt(2.0 * s * s) * std::sqrt(2.0)));
  for (std::int32_t by = 0; by < 20; ++by) {
    for (std::int32_t bx = 0; bx < 20; ++bx) {
      const TravCell& c = at(grid, bx, by);
      REQUIRE(c.known());
      CHECK(c.dz_m == 0.0F);
      CHECK(c.sigma2_m2 == Approx(2.0 * s * s).epsilon(1e-6));
      CHECK(c.p_obstacle == Approx(want).epsilon(1e-6));
      CHECK(c.mean_z_m == Approx(5.0));
      CHECK(c.obstacle_height_m == 0.0F);
    }
  }
}

TEST_CASE("a known step, and a ditch of the same depth", "[trav][grid]") {
  const double h = 0.4;
  const double s = 0.1;
  for (double sign : {1.0, -1.0}) {
    TerrainMap map = terrastat::test::make_map();
    fill_blocks(
        map, [&](int bx, int) { return bx >= 10 ? sign * h : 0.0; }, s);
    TravGrid grid(map, test::paper_config());
    grid.update(map, nullptr);
    const double want = p_obstacle_ref(h, 2.0 * s * s, 0.35);
    INFO("sign " << sign);
    CHECK(at(grid, 9, 5).p_obstacle == Approx(want).epsilon(1e-6));
    CHECK(at(grid, 10, 5).p_obstacle == Approx(want).epsilon(1e-6));
    CHECK(at(grid, 9, 5).dz_m == Approx(h));
    // Away from the edge the ground is flat again.
    CHECK(at(grid, 5, 5).p_obstacle == Approx(p_obstacle_ref(0.0, 2 * s * s, 0.35)).epsilon(1e-6));
    // §3.4.1: only the higher side of the step carries an obstacle height, twice its step.
    const std::int32_t high = sign > 0 ? 10 : 9;
    CHECK(at(grid, high, 5).obstacle_height_m == Approx(2.0 * h));
    CHECK(at(grid, 19 - high, 5).obstacle_height_m == 0.0F);
  }
}

TEST_CASE("a raised and a sunken block give the same hazard", "[trav][grid]") {
  auto run = [](double dz) {
    TerrainMap map = terrastat::test::make_map();
    fill_blocks(
        map, [&](int bx, int by) { return bx == 7 && by == 7 ? dz : 0.0; }, 0.05);
    TravGrid grid(map, test::paper_config());
    grid.update(map, nullptr);
    return grid;
  };
  const TravGrid up = run(0.5);
  const TravGrid down = run(-0.5);
  for (auto [x, y] : {std::pair{7, 7}, {6, 7}, {8, 7}, {7, 6}, {7, 8}}) {
    CHECK(at(up, x, y).p_obstacle == at(down, x, y).p_obstacle);
    CHECK(at(up, x, y).p_flat == at(down, x, y).p_flat);
    CHECK(trinary(at(down, x, y), 0.95) == Trinary::kObstacle);
  }
  CHECK(trinary(at(down, 5, 5), 0.95) == Trinary::kFree);
}

TEST_CASE("unknown is distinct from free in every interpretation", "[trav][grid]") {
  TerrainMap map = terrastat::test::make_map();
  put_block(map, 3, 3, 0.0, 0.01);    // isolated: no neighbour has data
  put_block(map, 10, 10, 0.0, 0.01);  // a pair: each has one neighbour
  put_block(map, 11, 10, 0.0, 0.01);
  TravGrid grid(map, test::paper_config());
  grid.update(map, nullptr);
  for (auto [x, y] : {std::pair{3, 3}, {0, 0}, {12, 10}}) {
    const TravCell& c = at(grid, x, y);
    CHECK_FALSE(c.known());
    CHECK(trinary(c, 0.95) == Trinary::kUnknown);
    CHECK_FALSE(traversal_cost(c).known);
    CHECK(hybrid_cost(c, 0.8).kind == HybridClass::kUnknown);
  }
  const TravCell& pair = at(grid, 10, 10);
  REQUIRE(pair.known());
  CHECK(pair.neighbours == 1);
  CHECK(trinary(pair, 0.95) == Trinary::kFree);
  CHECK(traversal_cost(pair).known);
  CHECK(hybrid_cost(pair, 0.8).kind == HybridClass::kCost);
}

TEST_CASE("single-return cells are floored by 1/S_w, not zero", "[trav][grid]") {
  TerrainMap map = terrastat::test::make_map();
  const double w = 400.0;  // 5 cm per return
  for (std::int32_t y = 0; y < 40; ++y) {
    for (std::int32_t x = 0; x < 40; ++x) {
      map.add_sample((x + 0.5) * 0.2, (y + 0.5) * 0.2, 0.0, w);
    }
  }
  TravGrid grid(map, test::paper_config());
  grid.update(map, nullptr);
  const TravCell& c = at(grid, 5, 5);
  REQUIRE(c.known());
  // Four returns pooled, zero spread: each side's floor is 1/(4w).
  CHECK(c.sigma2_m2 == Approx(2.0 / (4.0 * w)));
  CHECK(c.p_obstacle == Approx(p_obstacle_ref(0.0, 2.0 / (4.0 * w), 0.35)).epsilon(1e-5));
  CHECK(std::isfinite(c.p_obstacle));
}

TEST_CASE("min_returns turns sparse cells unknown", "[trav][grid]") {
  TerrainMap map = terrastat::test::make_map();
  fill_blocks(
      map, [](int, int) { return 0.0; }, 0.02);  // 8 returns per coarse cell
  TravConfig cfg = test::paper_config();
  cfg.min_returns = 9;
  TravGrid grid(map, cfg);
  grid.update(map, nullptr);
  CHECK_FALSE(at(grid, 4, 4).known());
  cfg.min_returns = 8;
  TravGrid grid8(map, cfg);
  grid8.recompute_all(map, nullptr);
  CHECK(at(grid8, 4, 4).known());
}

TEST_CASE("stricter neighbour rule takes the most probable obstacle", "[trav][grid]") {
  // Centre at 0; east neighbour a small, badly measured step; west a larger, crisp one
  // below the threshold. Max-step picks west; max-P(O) picks east.
  TerrainMap map = terrastat::test::make_map();
  put_block(map, 5, 5, 0.0, 0.01);
  put_block(map, 6, 5, 0.2, 0.3);
  put_block(map, 4, 5, 0.25, 0.01);
  TravConfig cfg = test::paper_config();
  TravGrid paper(map, cfg);
  paper.recompute_all(map, nullptr);
  cfg.rule = NeighbourRule::kMaxProbability;
  TravGrid strict(map, cfg);
  strict.recompute_all(map, nullptr);
  const TravCell& a = at(paper, 5, 5);
  const TravCell& b = at(strict, 5, 5);
  CHECK(a.dz_m == Approx(0.25));
  CHECK(b.dz_m == Approx(0.2));
  CHECK(b.p_obstacle > a.p_obstacle);
  CHECK(b.p_obstacle == Approx(p_obstacle_ref(0.2, 0.01 * 0.01 + 0.3 * 0.3, 0.35)).epsilon(1e-5));
}

TEST_CASE("hybrid cost is lethal at and above p_max", "[trav][grid]") {
  TravCell c;
  c.state = TravState::kKnown;
  c.p_obstacle = 0.5F;
  c.p_flat = 0.5F;
  CHECK(hybrid_cost(c, 0.8).kind == HybridClass::kCost);
  CHECK(hybrid_cost(c, 0.8).cost == 0.5);
  CHECK(hybrid_cost(c, 0.5).kind == HybridClass::kLethal);
  CHECK(trinary(c, 0.5) == Trinary::kObstacle);
  // Neither P(O) nor P(T) reaches 51 %: uncertain, so unknown (it was "free" before the
  // trinary semantics were fixed: free must mean P(T) >= c).
  CHECK(trinary(c, 0.51) == Trinary::kUnknown);
}

TEST_CASE("trinary is three-way: obstacle at P(O) >= c, free at P(T) >= c", "[trav][grid]") {
  TravCell c;
  c.state = TravState::kKnown;
  c.p_obstacle = 0.8F;  // the case: free at 95 % under the old rule
  c.p_flat = 0.2F;
  CHECK(trinary(c, 0.95) == Trinary::kUnknown);
  CHECK(trinary(c, 0.8) == Trinary::kObstacle);
  c.p_obstacle = 0.03F;
  c.p_flat = 0.97F;
  CHECK(trinary(c, 0.95) == Trinary::kFree);
  CHECK(trinary(c, 0.99) == Trinary::kUnknown);
  // A wall resolved in P(T): P(O) rounds to 1 in float, P(T) holds the tail.
  c.p_obstacle = 1.0F;
  c.p_flat = 1e-7F;
  CHECK(trinary(c, 0.9999) == Trinary::kObstacle);
  // Below one half both can hold; obstacle is the safe call.
  c.p_obstacle = 0.45F;
  c.p_flat = 0.55F;
  CHECK(trinary(c, 0.4) == Trinary::kObstacle);
  c.state = TravState::kUnknown;
  CHECK(trinary(c, 0.4) == Trinary::kUnknown);
}

TEST_CASE("bad configurations are refused at construction", "[trav][grid]") {
  TerrainMap map = terrastat::test::make_map();
  TravConfig c = test::paper_config();
  c.dz_max_m = 0.0;
  CHECK_THROWS(TravGrid(map, c));
  c = test::paper_config();
  c.confidence = 1.0;
  CHECK_THROWS(TravGrid(map, c));
  c = test::paper_config();
  c.min_sigma2_m2 = 0.0;
  CHECK_THROWS(TravGrid(map, c));
}
