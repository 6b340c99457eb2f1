// The two comparison methods on constructed cases with known answers.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/trav/baselines/gestalt.hpp"
#include "core/trav/baselines/stanley.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

const TravCell& at(const TravLayer& l, std::int32_t bx, std::int32_t by) {
  const TravCell* c = l.find(CellIndex{bx, by});
  REQUIRE(c != nullptr);
  return *c;
}

long double upper_tail_ld(long double x) { return 0.5L * std::erfc(x / std::sqrt(2.0L)); }

constexpr TimeNs kSecond = 1'000'000'000;

}  // namespace

TEST_CASE("GESTALT: a box above the threshold, a step below it", "[trav][baseline]") {
  TerrainMap map = test::make_map(40);
  // Block (5, 5) is a 0.4 m box; blocks x >= 14 are a 0.3 m step.
  test::fill_blocks(
      map, [](int bx, int by) { return bx == 5 && by == 5 ? 0.4 : (bx >= 14 ? 0.3 : 0.0); }, 0.01);
  GestaltAnalysis g(map, GestaltConfig{});
  g.run(map);
  const TravLayer& l = g.layer();
  CHECK(trinary(at(l, 5, 5), 0.5) == Trinary::kObstacle);
  CHECK(at(l, 5, 5).dz_m == Approx(0.4));
  // The one-fine-cell margin reaches into the box from the four neighbours...
  CHECK(trinary(at(l, 4, 5), 0.5) == Trinary::kObstacle);
  CHECK(trinary(at(l, 5, 6), 0.5) == Trinary::kObstacle);
  // ...and from the diagonal one, whose margin corner touches the box.
  CHECK(trinary(at(l, 4, 4), 0.5) == Trinary::kObstacle);
  CHECK(trinary(at(l, 3, 5), 0.5) == Trinary::kFree);
  CHECK(trinary(at(l, 13, 5), 0.5) == Trinary::kFree);
  CHECK(at(l, 13, 5).dz_m == Approx(0.3));
  CHECK(at(l, 10, 10).p_obstacle == 0.0F);
}

TEST_CASE("GESTALT ignores data quality: one noisy cell is an obstacle", "[trav][baseline]") {
  TerrainMap map = test::make_map(40);
  test::fill_blocks(
      map, [](int, int) { return 0.0; }, 0.01);
  // One fine cell's mean is pulled 0.57 m up by a single low-weight outlier.
  map.add_sample(2.1, 2.1, 12.0, 1e5);
  GestaltAnalysis g(map, GestaltConfig{});
  g.run(map);
  CHECK(trinary(at(g.layer(), 5, 5), 0.5) == Trinary::kObstacle);
  // The probabilistic grid (the paper's method) sees the outlier as spread, not as a step:
  // not an obstacle at 95 % confidence — and, that uncertain, not free either.
  TravGrid p(map, test::paper_config());
  p.update(map, nullptr);
  REQUIRE(at(p.layer(), 5, 5).known());
  CHECK(trinary(at(p.layer(), 5, 5), 0.95) == Trinary::kUnknown);
  CHECK(at(p.layer(), 5, 5).sigma2_m2 > 1.0F);
}

TEST_CASE("GESTALT: unknown where the block has no data", "[trav][baseline]") {
  TerrainMap map = test::make_map(40);
  test::put_block(map, 5, 5, 0.0, 0.01);
  GestaltAnalysis g(map, GestaltConfig{});
  g.run(map);
  CHECK(at(g.layer(), 5, 5).known());  // its own four fine cells are enough
  CHECK_FALSE(at(g.layer(), 6, 5).known());
  CHECK(trinary(at(g.layer(), 6, 5), 0.5) == Trinary::kUnknown);
}

TEST_CASE("Stanley: pair probability has the closed form", "[trav][baseline]") {
  StanleyConfig cfg;
  ReturnStore store(20, 20, CellIndex{0, 0}, 0.4, cfg);
  // Two returns 0.2 m apart in cell (3, 3), 2 s apart.
  store.add(1.3, 1.3, 0.0, 10 * kSecond);
  store.add(1.35, 1.25, 0.2, 12 * kSecond);
  StanleyAnalysis a(store, cfg);
  a.run(store, 12 * kSecond);
  const TravCell& c = at(a.layer(), 3, 3);
  REQUIRE(c.known());
  const long double s = std::sqrt(2.0L * 0.02L * 0.02L + 0.002L * 2.0L);
  const long double want = upper_tail_ld((0.15L - 0.2L) / s) + upper_tail_ld((0.15L + 0.2L) / s);
  CHECK(c.p_obstacle == Approx(static_cast<double>(want)).epsilon(1e-6));
  CHECK(c.sigma2_m2 == Approx(static_cast<double>(s * s)).epsilon(1e-6));
}

TEST_CASE("Stanley: the same pair far apart in time is no longer conclusive", "[trav][baseline]") {
  StanleyConfig cfg;
  cfg.max_age_s = 100.0;
  auto run = [&](TimeNs dt) {
    ReturnStore store(20, 20, CellIndex{0, 0}, 0.4, cfg);
    store.add(1.3, 1.3, 0.0, 0);
    store.add(1.3, 1.3, 0.25, dt);
    StanleyAnalysis a(store, cfg);
    a.run(store, dt);
    return at(a.layer(), 3, 3);
  };
  const TravCell now = run(kSecond / 10);
  const TravCell later = run(60 * kSecond);
  CHECK(trinary(now, 0.95) == Trinary::kObstacle);
  // 60 s apart the pair's variance (0.12 m²) leaves P(T) near 0.2: uncertain, so unknown
  // (under the old two-way rule it was drawn free).
  CHECK(trinary(later, 0.95) == Trinary::kUnknown);
  CHECK(later.p_obstacle < now.p_obstacle);
}

TEST_CASE("Stanley: old returns age out, full cells keep the newest", "[trav][baseline]") {
  StanleyConfig cfg;
  cfg.capacity = 4;
  ReturnStore store(20, 20, CellIndex{0, 0}, 0.4, cfg);
  store.add(1.3, 1.3, 0.5, 0);  // an old outlier
  for (int k = 0; k < 6; ++k) {
    store.add(1.3, 1.3, 0.0, (10 + k) * kSecond);
  }
  CHECK(store.overwritten() == 3);
  StanleyAnalysis a(store, cfg);
  a.run(store, 16 * kSecond);
  const TravCell& c = at(a.layer(), 3, 3);
  REQUIRE(c.known());
  CHECK(c.returns == 4);
  CHECK(c.dz_m == 0.0F);
  // Equal heights, but up to 5 s apart (σ² = 2σ_0² + 5q = 0.0108 m²): P(T) = 1 − 2Q(1.44)
  // = 0.85, free at 80 % and not sure enough at 95 %.
  CHECK(trinary(c, 0.8) == Trinary::kFree);
  CHECK(trinary(c, 0.95) == Trinary::kUnknown);
  a.run(store, 30 * kSecond);  // all too old
  CHECK_FALSE(at(a.layer(), 3, 3).known());
  CHECK_FALSE(store.add(100.0, 0.0, 0.0, 0));
  CHECK(store.dropped_outside() == 1);
  store.follow(CellIndex{10, 0});  // cell (3, 3) leaves
  CHECK(store.returns_at(store.window().slot(CellIndex{23, 3})).empty());
}
