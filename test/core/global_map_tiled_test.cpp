// Tiled global terrain map: exact pooling and exactly-once hand-over across evictions,
// reloads, checkpoints and resumes, against an unbounded reference map; every cell that
// cannot be kept is counted by cause.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/terrain_map.hpp"
#include "test/core/tile_test_support.hpp"

using terrastat::CellIndex;
using terrastat::CellStats;
using terrastat::TiledMapConfig;
using terrastat::TileDrop;
using terrastat::TiledTerrainMap;
using terrastat::test::MemoryTileStore;
using terrastat::test::ReferenceTerrain;

namespace {

terrastat::TerrainMapConfig small_local() {
  terrastat::TerrainMapConfig c;
  c.cells_x = 40;
  c.cells_y = 30;
  c.resolution_m = 0.25;
  return c;
}

// 8-cell tiles of 0.25 m (2 m), twelve in RAM (the local window spans twenty): a drive of
// tens of metres evicts constantly.
TiledMapConfig small_tiles(std::uint32_t pool = 12) {
  TiledMapConfig c;
  c.resolution_m = 0.25;
  c.tile_cells = 8;
  c.pool_tiles = pool;
  c.max_tiles = 65536;
  c.memory_budget_mib = 16;
  return c;
}

struct Drive {
  long double ingested = 0;
};

// A random walk that wanders tens of metres off and comes back (revisits), handing the
// local map's cells to `sink`; the local map keeps what has not scrolled out.
Drive drive(terrastat::TerrainMap& local, terrastat::CellSink& sink, int steps, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 1.5);
  std::uniform_real_distribution<double> around(-6.0, 6.0), w(0.01, 50.0);
  std::normal_distribution<double> z(3.0, 0.2);
  Drive d;
  double vx = 0.0, vy = 0.0, x = 0.0, y = 0.0;
  for (int i = 0; i < steps; ++i) {
    vx = 0.9 * vx + step(rng);
    vy = 0.9 * vy + step(rng);
    x = 0.995 * x + vx;  // pulled gently back to the start: revisits
    y = 0.995 * y + vy;
    local.scroll_to(x, y, &sink);
    for (int k = 0; k < 40; ++k) {
      const double ww = w(rng);
      if (local.add_sample(x + around(rng), y + around(rng), z(rng), ww)) {
        d.ingested += ww;
      }
    }
  }
  return d;
}

// Cells of `m` that differ in any bit from the reference, non-empty cells the reference
// does not have, and reference cells `m` does not have. Tile by tile, so each stored tile
// is read back once.
std::size_t mismatches(TiledTerrainMap& m, const ReferenceTerrain& ref) {
  std::size_t bad = 0, matched = 0;
  const std::int32_t n = m.config().tile_cells;
  m.visit_tiles([&](terrastat::TileKey k, std::span<const CellStats> cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::int32_t x = k.tx * n + static_cast<std::int32_t>(i) % n;
      const std::int32_t y = k.ty * n + static_cast<std::int32_t>(i) / n;
      const auto it = ref.cells.find({x, y});
      if (it == ref.cells.end()) {
        bad += cells[i].empty() ? 0U : 1U;
      } else {
        ++matched;
        bad += terrastat::test::same_bits(cells[i], it->second) ? 0U : 1U;
      }
    }
  });
  return bad + (ref.cells.size() - matched);
}

long double total_weight(TiledTerrainMap& m) {
  long double s = 0;
  m.visit_tiles([&](terrastat::TileKey, std::span<const CellStats> cells) {
    for (const CellStats& c : cells) {
      s += c.sw;
    }
  });
  return s;
}

}  // namespace

TEST_CASE("tiled map: a long drive with evictions keeps every cell bit for bit", "[tiled]") {
  MemoryTileStore store;
  TiledTerrainMap tiled(small_tiles(), &store);
  REQUIRE(tiled.open_fresh().empty());
  ReferenceTerrain ref;
  ref.next = &tiled;
  terrastat::TerrainMap local(small_local());
  const Drive d = drive(local, ref, 1500, 77);
  // The drive must really exercise eviction and reload, or the test proves nothing.
  INFO("evictions " << tiled.counters().evictions << ", reads " << tiled.counters().tile_reads);
  CHECK(tiled.counters().evictions > 200);
  CHECK(tiled.counters().tile_reads > 100);
  CHECK(tiled.known_tiles() > 30);
  CHECK(tiled.resident_tiles() <= 12);
  for (std::size_t i = 0; i < terrastat::kTileDropCauses; ++i) {
    INFO(terrastat::to_string(static_cast<TileDrop>(i)));
    CHECK(tiled.counters().dropped[i] == 0);
  }

  // Exactly once: Σ S_w over global + local = Σ w ingested. The relative tolerance is the
  // rounding of summing ~10^5 doubles in different orders (each cell pooled in double).
  long double local_w = 0;
  for (const auto& c : local.slots()) {
    local_w += c.sw;
  }
  const long double held = total_weight(tiled) + local_w;
  CHECK(std::fabs(static_cast<double>((held - d.ingested) / d.ingested)) <= 1e-9);

  local.handover_all(ref);
  CHECK(mismatches(tiled, ref) == 0);
  const long double after = total_weight(tiled);
  CHECK(std::fabs(static_cast<double>((after - d.ingested) / d.ingested)) <= 1e-9);
}

TEST_CASE("tiled map: a checkpoint resumes bit for bit, and a resumed map keeps pooling",
          "[tiled]") {
  MemoryTileStore store;
  ReferenceTerrain ref;
  terrastat::TerrainMap local(small_local());
  {
    TiledTerrainMap tiled(small_tiles(), &store);
    REQUIRE(tiled.open_fresh().empty());
    ref.next = &tiled;
    drive(local, ref, 600, 5);
    const auto cp = tiled.checkpoint();
    REQUIRE(cp.ok);
    CHECK(cp.sequence == 1);
    CHECK(cp.tiles == tiled.known_tiles());
  }
  // Only the files the manifest names are left (superseded generations were removed).
  TiledTerrainMap resumed(small_tiles(), &store);
  REQUIRE(resumed.resume().empty());
  CHECK(store.tiles.size() == resumed.known_tiles());
  CHECK(mismatches(resumed, ref) == 0);
  ref.next = &resumed;
  drive(local, ref, 300, 6);  // the same local map drives on: revisits of resumed tiles
  local.handover_all(ref);
  CHECK(resumed.counters().tile_reads > 0);
  CHECK(mismatches(resumed, ref) == 0);
  REQUIRE(resumed.checkpoint().ok);
  CHECK(resumed.checkpoint_sequence() == 2);
}

TEST_CASE("tiled map: negative control — a store that loses writes is caught", "[tiled]") {
  MemoryTileStore store;
  store.lose_writes = true;
  TiledTerrainMap tiled(small_tiles(), &store);
  ReferenceTerrain ref;
  ref.next = &tiled;
  terrastat::TerrainMap local(small_local());
  drive(local, ref, 600, 77);
  local.handover_all(ref);
  // Reloads find nothing: counted as unreadable tiles, and the comparison sees the loss.
  CHECK(tiled.counters().dropped_by(TileDrop::kStoreReadFailed) > 0);
  CHECK(tiled.dropped_weight() > 0.0);
  CHECK(mismatches(tiled, ref) > 0);
}

TEST_CASE("tiled map: a full pool without a store drops new tiles, counted", "[tiled]") {
  TiledTerrainMap tiled(small_tiles(2), nullptr);
  CellStats s;
  s.add(1.0, 2.5);
  tiled.absorb(CellIndex{0, 0}, s);   // tile (0, 0)
  tiled.absorb(CellIndex{9, 0}, s);   // tile (1, 0)
  tiled.absorb(CellIndex{-1, 0}, s);  // tile (-1, 0): no room
  tiled.absorb(CellIndex{-8, 3}, s);  // same tile
  tiled.absorb(CellIndex{7, 7}, s);   // tile (0, 0) again: kept
  CHECK(tiled.absorbed() == 3);
  CHECK(tiled.counters().dropped_by(TileDrop::kPoolExhausted) == 2);
  CHECK(tiled.dropped_weight() == 5.0);
  CHECK(tiled.find(CellIndex{-1, 0}) == nullptr);
  REQUIRE(tiled.find(CellIndex{7, 7}) != nullptr);
  CHECK(tiled.find(CellIndex{7, 7})->sw == 2.5);
  CHECK_FALSE(tiled.checkpoint().ok);  // nowhere to write: a failure, not a success
}

TEST_CASE("tiled map: a failing store is reported, clean tiles still make room", "[tiled]") {
  MemoryTileStore store;
  TiledTerrainMap tiled(small_tiles(2), &store);
  CellStats s;
  s.add(1.0, 1.0);
  tiled.absorb(CellIndex{0, 0}, s);
  REQUIRE(tiled.checkpoint().ok);  // tile (0, 0) is now stored and clean
  tiled.absorb(CellIndex{8, 0}, s);
  store.fail_writes = true;
  tiled.absorb(CellIndex{16, 0}, s);  // evicts the clean tile (0, 0): no write needed
  CHECK(tiled.counters().dropped_total() == 0);
  tiled.absorb(CellIndex{24, 0}, s);  // both resident tiles changed, the store refuses
  CHECK(tiled.counters().dropped_by(TileDrop::kStoreWriteFailed) == 1);
  CHECK(tiled.counters().write_failures >= 1);
  CHECK(tiled.dropped_weight() == 1.0);
  const auto cp = tiled.checkpoint();
  CHECK_FALSE(cp.ok);
  CHECK(std::string(cp.failed_step) == "writing a tile");
  // The previous checkpoint is untouched: it still resumes, holding tile (0, 0).
  store.fail_writes = false;
  TiledTerrainMap resumed(small_tiles(2), &store);
  REQUIRE(resumed.resume().empty());
  CHECK(resumed.known_tiles() == 1);
  REQUIRE(resumed.find(CellIndex{0, 0}) != nullptr);
}

TEST_CASE("tiled map: unreadable tiles, a full directory and invalid cells are counted",
          "[tiled]") {
  MemoryTileStore store;
  auto cfg = small_tiles(1);
  cfg.max_tiles = 3;
  TiledTerrainMap tiled(cfg, &store);
  CellStats s;
  s.add(1.0, 1.0);
  tiled.absorb(CellIndex{0, 0}, s);
  tiled.absorb(CellIndex{8, 0}, s);  // evicts tile (0, 0) to the store
  REQUIRE(store.tiles.size() == 1);
  std::vector<std::byte>& file = store.tiles.begin()->second;
  file[100] ^= std::byte{0x04};  // a flipped bit in the stored tile
  tiled.absorb(CellIndex{1, 1}, s);
  CHECK(tiled.counters().dropped_by(TileDrop::kStoreReadFailed) == 1);
  CHECK(tiled.counters().read_failures == 1);
  CHECK(tiled.find(CellIndex{0, 0}) == nullptr);
  tiled.absorb(CellIndex{16, 0}, s);  // third tile: fits
  tiled.absorb(CellIndex{24, 0}, s);  // fourth: max_tiles reached
  CHECK(tiled.counters().dropped_by(TileDrop::kDirectoryFull) == 1);
  CellStats nan;
  nan.sw = std::nan("");
  nan.n = 1;
  tiled.absorb(CellIndex{16, 0}, nan);
  CHECK(tiled.counters().dropped_by(TileDrop::kInvalid) == 1);
}

TEST_CASE("tiled map: sizes are checked against the budget before allocating", "[tiled]") {
  TiledMapConfig c;  // defaults: 256-cell tiles of 32 B = 2 MiB each
  c.pool_tiles = 1000;
  c.memory_budget_mib = 256;
  const std::string why =
      terrastat::check_tiled_config(c, "global terrain map", sizeof(CellStats), 32);
  CHECK(why.find("needs 2") != std::string::npos);  // 2000 MiB of pool alone
  CHECK(why.find("memory_budget_mib is 256") != std::string::npos);
  CHECK_THROWS_AS(TiledTerrainMap(c), std::invalid_argument);
  c = TiledMapConfig{};
  CHECK(terrastat::check_tiled_config(c, "m", sizeof(CellStats), 32).empty());
  c.tile_cells = 100;  // not a power of two
  CHECK(terrastat::check_tiled_config(c, "m", sizeof(CellStats), 32).find("power of two") !=
        std::string::npos);
  c = TiledMapConfig{};
  c.max_tiles = 10;  // fewer than the pool
  CHECK_FALSE(terrastat::check_tiled_config(c, "m", sizeof(CellStats), 32).empty());
}

TEST_CASE("tiled map: a dense window equals the reference; an oversized one is refused",
          "[tiled]") {
  MemoryTileStore store;
  TiledTerrainMap tiled(small_tiles(), &store);
  ReferenceTerrain ref;
  ref.next = &tiled;
  terrastat::TerrainMap local(small_local());
  drive(local, ref, 300, 9);
  local.handover_all(ref);
  const auto bounds = tiled.known_bounds();
  REQUIRE(bounds.has_value());
  std::string err;
  // The drive's known bounds are close to 64 MiB dense: below it on x86-64, 66 MiB under
  // qemu-aarch64 (1440 x 1488 cells: its known bounds reach one tile further). The budget is
  // a memory cap, not a tolerance, so it is set clear of both; the refusal is checked below
  // on 400 M cells.
  const auto dense = tiled.to_dense(*bounds, 256, err);
  INFO(err);
  REQUIRE(dense != nullptr);
  std::size_t bad = 0;
  for (const auto& [xy, want] : ref.cells) {
    const CellStats* got = dense->find(CellIndex{xy.first, xy.second});
    bad += got == nullptr || !terrastat::test::same_bits(*got, want) ? 1U : 0U;
  }
  CHECK(bad == 0);
  terrastat::GridSpec huge = *bounds;
  huge.nx = huge.ny = 20000;  // 400 M cells
  CHECK(tiled.to_dense(huge, 64, err) == nullptr);
  CHECK(err.find("needs") != std::string::npos);
}

TEST_CASE("tiled map: a 10 km drive keeps every cell with a pool of four tiles", "[tiled]") {
  // Coarse cells (2 m) so the test stays fast: a 10 km straight drive with a 20 m swath is
  // 50 000 cells over 625 tiles of 16 m, through a pool of four. The fixed 400 m window it
  // replaces keeps only the cells within 200 m of the start.
  TiledMapConfig c;
  c.resolution_m = 2.0;
  c.tile_cells = 8;
  c.pool_tiles = 4;
  c.max_tiles = 4096;
  c.memory_budget_mib = 4;
  MemoryTileStore store;
  TiledTerrainMap tiled(c, &store);
  terrastat::GlobalMapConfig window;
  window.resolution_m = 2.0;  // today's 400 m × 400 m, centred on the start
  terrastat::GlobalTerrainMap fixed(window);
  long double given = 0;
  for (std::int32_t x = 0; x < 5000; ++x) {
    for (std::int32_t y = -5; y < 5; ++y) {
      CellStats s;
      s.add(0.01 * x, 1.0 + x % 3);
      given += s.sw;
      tiled.absorb(CellIndex{x, y}, s);
      fixed.absorb(CellIndex{x, y}, s);
    }
  }
  CHECK(tiled.counters().dropped_total() == 0);
  CHECK(tiled.resident_tiles() <= 4);
  CHECK(tiled.known_tiles() == std::size_t{625} * 2);  // y from -5 to 4 spans tiles -1 and 0
  CHECK(std::fabs(static_cast<double>((total_weight(tiled) - given) / given)) <= 1e-12);
  CHECK(tiled.find(CellIndex{4999, 4})->n == 1);
  CHECK(fixed.dropped_outside() == 49000);  // all but the first 100 columns
}
