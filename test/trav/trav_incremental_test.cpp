// Incremental and full recomputation agree bit for bit after random ingests and scrolls
// (across the ring wrap and across jumps of more than a window); neither allocates.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "core/trav/grid/trav_grid.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

struct CountingSink final : TravSink {
  std::size_t cells = 0;
  double sum_p = 0.0;
  void absorb(CellIndex, const TravCell& r) noexcept override {
    ++cells;
    sum_p += static_cast<double>(r.p_obstacle);
  }
};

bool same_cells(const TravGrid& a, const TravGrid& b) {
  if (!(a.layer().window().origin() == b.layer().window().origin())) {
    return false;
  }
  const auto sa = a.layer().slots();
  const auto sb = b.layer().slots();
  return sa.size() == sb.size() && std::memcmp(sa.data(), sb.data(), sa.size_bytes()) == 0;
}

// Returns scattered around the vehicle, with heights that make steps of every size.
void sprinkle(TerrainMap& map, std::mt19937_64& rng, double vx, double vy, int count) {
  std::uniform_real_distribution<double> off(-5.0, 5.0);
  std::uniform_real_distribution<double> z(-0.6, 0.6);
  std::uniform_real_distribution<double> w(1.0, 1e4);
  for (int i = 0; i < count; ++i) {
    map.add_sample(vx + off(rng), vy + off(rng), z(rng), w(rng));
  }
}

}  // namespace

TEST_CASE("incremental update equals full recomputation, bit for bit", "[trav][incremental]") {
  for (NeighbourRule rule : {NeighbourRule::kMaxStep, NeighbourRule::kMaxProbability}) {
    TerrainMap map = test::make_map(40);  // 8 m window: the walk wraps the ring many times
    TravConfig cfg = test::paper_config();
    cfg.rule = rule;
    cfg.min_returns = 2;
    TravGrid inc(map, cfg);
    TravGrid full(map, cfg);
    CountingSink sink_inc;
    CountingSink sink_full;
    std::mt19937_64 rng(42);
    std::normal_distribution<double> step(0.0, 0.5);
    std::uniform_int_distribution<int> dice(0, 99);
    double vx = 4.0;
    double vy = 4.0;
    std::size_t mismatches = 0;
    std::int32_t min_origin_x = 0;
    for (int it = 0; it < 600; ++it) {
      const int d = dice(rng);
      if (d < 3) {  // a jump of more than a window, also into negative coordinates
        vx += (d == 0 ? -1.0 : 1.0) * 23.0;
        vy -= 17.0;
      } else {
        vx += step(rng);
        vy += step(rng);
      }
      map.scroll_to(vx, vy, nullptr);
      min_origin_x = std::min(min_origin_x, map.block_window().origin().x);
      sprinkle(map, rng, vx, vy, 1 + dice(rng) * 3);
      if (dice(rng) < 30) {
        continue;  // several scrolls and ingests between two updates
      }
      inc.update(map, &sink_inc);
      full.recompute_all(map, &sink_full);
      mismatches += same_cells(inc, full) ? 0U : 1U;
    }
    CHECK(mismatches == 0);
    CHECK(sink_inc.cells == sink_full.cells);
    CHECK(sink_inc.sum_p == sink_full.sum_p);
    CHECK(sink_inc.cells > 0);
    CHECK(min_origin_x < -20);  // the walk really went into negative cells
  }
}

// The default 150-block rows take three 64-cell chunks in the full update (the last one
// partial) while the incremental update gathers cells one by one; scrolls rotate the ring so
// chunks straddle the storage wrap. Every update is compared, under both rules.
TEST_CASE("incremental equals full on the default map, across chunks and the ring wrap",
          "[trav][incremental]") {
  for (NeighbourRule rule : {NeighbourRule::kMaxStep, NeighbourRule::kMaxProbability}) {
    TerrainMap map(TerrainMapConfig{});
    TravConfig cfg = test::paper_config();
    cfg.rule = rule;
    TravGrid inc(map, cfg);
    TravGrid full(map, cfg);
    std::mt19937_64 rng(9);
    std::normal_distribution<double> step(0.0, 3.0);
    double vx = 0.0;
    double vy = 0.0;
    std::size_t mismatches = 0;
    for (int it = 0; it < 40; ++it) {
      vx += step(rng);
      vy += step(rng);
      map.scroll_to(vx, vy, nullptr);
      for (int k = 0; k < 6; ++k) {  // sprinkle() covers ±5 m; spread it over the window
        sprinkle(map, rng, vx + 50.0 * (k / 5.0 - 0.5), vy + 8.0 * (k - 3), 3000);
      }
      inc.update(map, nullptr);
      full.recompute_all(map, nullptr);
      mismatches += same_cells(inc, full) ? 0U : 1U;
    }
    INFO("rule " << static_cast<int>(rule));
    CHECK(mismatches == 0);
    CHECK(map.block_window().origin().x % map.block_window().nx() != 0);  // ring rotated
  }
}

TEST_CASE("an update touches only changed blocks and their neighbours", "[trav][incremental]") {
  TerrainMap map = test::make_map(40);
  test::fill_blocks(
      map, [](int, int) { return 0.0; }, 0.02);
  TravGrid grid(map, test::paper_config());
  const TravUpdateStats first = grid.update(map, nullptr);
  CHECK(first.blocks_changed == 400);
  test::put_block(map, 7, 7, 0.1, 0.02);
  const TravUpdateStats second = grid.update(map, nullptr);
  CHECK(second.blocks_changed == 1);
  CHECK(second.cells_computed == 5);
  const TravUpdateStats idle = grid.update(map, nullptr);
  CHECK(idle.cells_computed == 0);
}

TEST_CASE("scrolled-out cells are handed over once, then unknown", "[trav][incremental]") {
  TerrainMap map = test::make_map(40);
  test::fill_blocks(
      map, [](int, int) { return 0.0; }, 0.02);
  TravGrid grid(map, test::paper_config());
  grid.update(map, nullptr);
  CountingSink sink;
  map.scroll_to(4.0 + 0.9, 4.0, nullptr);  // two blocks east
  const TravUpdateStats st = grid.update(map, &sink);
  CHECK(st.cells_recycled == 40);
  CHECK(sink.cells == 40);
  const RingWindow& w = grid.layer().window();
  const TravCell* entering = grid.layer().find(CellIndex{w.origin().x + w.nx() - 1, 3});
  REQUIRE(entering != nullptr);
  CHECK_FALSE(entering->known());
  // The new western edge lost its neighbours and was recomputed: still known (3 left).
  const TravCell* edge = grid.layer().find(CellIndex{w.origin().x, 3});
  REQUIRE(edge != nullptr);
  CHECK(edge->known());
  CHECK(edge->neighbours == 3);
}

TEST_CASE("updates allocate nothing", "[trav][incremental][realtime]") {
  TerrainMap map(TerrainMapConfig{});  // the default 300 x 300 map
  TravGrid inc(map, test::paper_config());
  TravGrid full(map, test::paper_config());
  CountingSink sink;
  std::mt19937_64 rng(3);
  const test::AllocationScope scope;
  double vx = 0.0;
  for (int it = 0; it < 20; ++it) {
    vx += 0.9;
    map.scroll_to(vx, 0.0, nullptr);
    sprinkle(map, rng, vx, 0.0, 5000);
    inc.update(map, &sink);
    full.recompute_all(map, &sink);
  }
  inc.handover_all(sink);
  CHECK(scope.count() == 0);
  CHECK(sink.cells > 0);
  CHECK(same_cells(inc, full));
}

TEST_CASE("a grid refuses a map of another size, and counts it", "[trav][incremental]") {
  TerrainMap a = test::make_map(40);
  TerrainMap b = test::make_map(20);
  TravGrid grid(a, test::paper_config());
  const TravUpdateStats st = grid.update(b, nullptr);
  CHECK(st.cells_computed == 0);
  CHECK(grid.mismatched_maps() == 1);
}
