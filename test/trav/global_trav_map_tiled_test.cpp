// Tiled global traversability map: the same variance-weighted fusion as the dense map, bit
// for bit, across evictions, reloads and a checkpoint; drops counted by cause.
#include <catch2/catch.hpp>
#include <cstring>
#include <limits>
#include <random>

#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"
#include "core/trav/grid/trav_grid.hpp"
#include "test/core/tile_test_support.hpp"
#include "test/trav/trav_fixture.hpp"

using namespace terrastat;

namespace {

TiledMapConfig tiny_trav_tiles(std::uint32_t pool) {
  TiledMapConfig c = default_tiled_trav_config();
  c.tile_cells = 8;  // 3.2 m tiles: a 40 m square is 169 tiles through a pool of `pool`
  c.pool_tiles = pool;
  c.max_tiles = 4096;
  c.memory_budget_mib = 8;
  return c;
}

GlobalMapConfig dense_extent() {
  GlobalMapConfig c;
  c.extent_x_m = c.extent_y_m = 44.0;
  c.resolution_m = 0.4;
  return c;
}

// Bit for bit, on purpose (equal values with other bits must differ); GlobalTravCell is two
// doubles and two uint32, no padding, so every byte compared is a member's.
bool same_bits(const GlobalTravCell& a, const GlobalTravCell& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;  // NOLINT(bugprone-suspicious-memory-comparison)
}

// Cells where the tiled map differs in any bit from the dense one, plus dense cells with
// visits that the tiled map lacks (tile by tile: each stored tile read once).
std::size_t mismatches(TiledTravMap& tiled, const GlobalTravMap& dense) {
  std::size_t bad = 0, matched = 0;
  const std::int32_t n = tiled.config().tile_cells;
  tiled.visit_tiles([&](TileKey k, std::span<const GlobalTravCell> cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const CellIndex c{k.tx * n + static_cast<std::int32_t>(i) % n,
                        k.ty * n + static_cast<std::int32_t>(i) / n};
      const GlobalTravCell* d = dense.find(c);
      const GlobalTravCell empty{};
      bad += same_bits(cells[i], d != nullptr ? *d : empty) ? 0U : 1U;
      matched += d != nullptr && d->known() ? 1U : 0U;
    }
  });
  std::size_t known = 0;
  for (const GlobalTravCell& c : dense.cells()) {
    known += c.known() ? 1U : 0U;
  }
  return bad + (known - matched);
}

}  // namespace

TEST_CASE("tiled trav map: random revisits fuse bit for bit like the dense map", "[trav][tiled]") {
  test::MemoryTileStore store;
  TiledTravMap tiled(tiny_trav_tiles(4), &store);
  REQUIRE(tiled.open_fresh().empty());
  GlobalTravMap dense(dense_extent());
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int32_t> cell(-50, 49);
  std::uniform_real_distribution<double> tau(0.0, 1.0), var(1e-8, 0.5);
  for (int i = 0; i < 20000; ++i) {
    const CellIndex c{cell(rng), cell(rng)};
    const double t = tau(rng), v = var(rng);  // v below min_variance exercises the floor
    tiled.fuse(c, t, v);
    dense.fuse(c, t, v);
  }
  CHECK(tiled.counters().evictions > 1000);  // random cells: nearly every visit evicts
  CHECK(tiled.counters().tile_reads > 1000);
  CHECK(tiled.counters().dropped_total() == 0);
  CHECK(tiled.fused() == dense.fused());
  CHECK(mismatches(tiled, dense) == 0);
  REQUIRE(tiled.checkpoint().ok);
  TiledTravMap resumed(tiny_trav_tiles(4), &store);
  REQUIRE(resumed.resume().empty());
  CHECK(mismatches(resumed, dense) == 0);
  // Negative control: one more visit to the dense map only is seen.
  dense.fuse(CellIndex{3, 3}, 0.5, 0.01);
  CHECK(mismatches(resumed, dense) == 1);
}

TEST_CASE("tiled trav map: the local grid hands over as it scrolls", "[trav][tiled]") {
  TerrainMap map = test::make_map(40);
  test::fill_blocks(
      map, [](int bx, int) { return bx == 5 ? 0.6 : 0.0; }, 0.03);
  TravGrid grid(map, TravConfig{});
  grid.update(map, nullptr);
  test::MemoryTileStore store;
  TiledTravMap g(tiny_trav_tiles(2), &store);
  map.scroll_to(4.0 + 30.0, 4.0, nullptr);  // everything leaves
  grid.update(map, &g);
  CHECK(g.fused() == 400);
  const GlobalTravCell* step = g.find(CellIndex{5, 3});
  REQUIRE(step != nullptr);
  CHECK(step->tau > 0.99);
  CHECK(g.find(CellIndex{15, 3})->tau < 1e-6);
}

TEST_CASE("tiled trav map: unknown, invalid and unkeepable visits are counted", "[trav][tiled]") {
  TiledTravMap g(tiny_trav_tiles(1), nullptr);
  g.absorb(CellIndex{0, 0}, TravCell{});  // unknown
  g.fuse(CellIndex{0, 0}, 1.5, 0.01);
  g.fuse(CellIndex{0, 0}, 0.5, std::numeric_limits<double>::quiet_NaN());
  g.fuse(CellIndex{0, 0}, 0.5, 0.01);
  g.fuse(CellIndex{100, 0}, 0.5, 0.01);  // a second tile, no store: pool exhausted
  CHECK(g.dropped_unknown() == 1);
  CHECK(g.counters().dropped_by(TileDrop::kInvalid) == 2);
  CHECK(g.counters().dropped_by(TileDrop::kPoolExhausted) == 1);
  CHECK(g.fused() == 1);
  std::string err;
  const auto dense = g.to_dense(GridSpec{CellIndex{-4, -4}, 12, 12, 0.4}, 16, err);
  REQUIRE(dense != nullptr);
  CHECK(dense->find(CellIndex{0, 0})->visits == 1);
  CHECK(dense->find(CellIndex{-4, -4})->visits == 0);
  CHECK(g.to_dense(GridSpec{CellIndex{0, 0}, 12, 12, 0.2}, 16, err) == nullptr);  // resolution
  CHECK_THROWS_AS(TiledTravMap(tiny_trav_tiles(1), nullptr, 0.0), std::invalid_argument);
}
