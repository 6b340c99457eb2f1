// The tiled maps over a real map folder: names, the folder lock, stale temporaries, failed
// writes, allocation-free eviction, and crash consistency — a kill between any two file
// system calls of a drive and its checkpoint leaves the previous or the new checkpoint
// loadable bit for bit, and never a corrupt file.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/map_file.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/terrain/tile_directory.hpp"
#include "hal/storage/file_source.hpp"
#include "hal/storage/file_tile_store.hpp"
#include "test/core/tile_test_support.hpp"
#include "test/storage/faulty_file_ops.hpp"
#include "test/storage/storage_scratch.hpp"
#include "test/support/alloc_counter.hpp"

namespace fs = std::filesystem;
using terrastat::CellIndex;
using terrastat::CellStats;
using terrastat::MapKind;
using terrastat::TiledMapConfig;
using terrastat::TileDrop;
using terrastat::TiledTerrainMap;
using terrastat::TileKey;
using terrastat::hal::FileTileStore;
using terrastat::test::FaultyFileOps;
using terrastat::test::ReferenceTerrain;
using terrastat::test::Scratch;

namespace {

TiledMapConfig tiny_tiles(std::uint32_t pool) {
  TiledMapConfig c;
  c.resolution_m = 0.5;
  c.tile_cells = 8;
  c.pool_tiles = pool;
  c.max_tiles = 1024;
  c.memory_budget_mib = 4;
  return c;
}

std::unique_ptr<FileTileStore> open_store(
    const Scratch& s, terrastat::hal::FileOps& ops = terrastat::hal::posix_file_ops()) {
  std::string err;
  auto store = FileTileStore::open(s.str(), err, ops);
  INFO(err);
  REQUIRE(store != nullptr);
  return store;
}

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

// A short deterministic drive of the local map (4 m × 4 m window of 0.5 m cells), handing
// cells to `sink`.
void drive(terrastat::TerrainMap& local, terrastat::CellSink& sink, int steps, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> around(-2.0, 2.0), w(0.5, 5.0), dir(-3.0, 3.0);
  std::normal_distribution<double> z(1.0, 0.1);
  double x = 0.0, y = 0.0;
  for (int i = 0; i < steps; ++i) {
    x += dir(rng);
    y += dir(rng);
    x *= 0.9;  // stays within ~±15 m: revisits
    y *= 0.9;
    local.scroll_to(x, y, &sink);
    for (int k = 0; k < 20; ++k) {
      local.add_sample(x + around(rng), y + around(rng), z(rng), w(rng));
    }
  }
}

terrastat::TerrainMapConfig tiny_local() {
  terrastat::TerrainMapConfig c;
  c.cells_x = 8;
  c.cells_y = 8;
  c.resolution_m = 0.5;
  return c;
}

// Cells that differ in any bit, either way (tile by tile: each stored tile read once).
std::size_t mismatches(TiledTerrainMap& m,
                       const std::map<std::pair<std::int32_t, std::int32_t>, CellStats>& ref) {
  std::size_t bad = 0, matched = 0;
  const std::int32_t n = m.config().tile_cells;
  m.visit_tiles([&](TileKey k, std::span<const CellStats> cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const auto it = ref.find({k.tx * n + static_cast<std::int32_t>(i) % n,
                                k.ty * n + static_cast<std::int32_t>(i) / n});
      if (it == ref.end()) {
        bad += cells[i].empty() ? 0U : 1U;
      } else {
        ++matched;
        bad += terrastat::test::same_bits(cells[i], it->second) ? 0U : 1U;
      }
    }
  });
  return bad + (ref.size() - matched);
}

// Every file under its final name in the folder is a whole, valid map file.
std::size_t corrupt_files(const fs::path& dir) {
  std::size_t bad = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    MapKind kind{};
    TileKey key;
    std::uint64_t gen = 0;
    if (terrastat::hal::parse_tile_name(name.c_str(), kind, key, gen)) {
      terrastat::hal::FileSource src(e.path().string());
      bad += terrastat::load_terrain_map(src).map == nullptr ? 1U : 0U;
    } else if (name == "terrain_manifest.tstat") {
      std::ifstream in(e.path(), std::ios::binary);
      std::vector<char> raw((std::istreambuf_iterator<char>(in)), {});
      terrastat::TileDirectory tiles(1024);
      const terrastat::ManifestInfo expect{MapKind::kTerrain, 8, 0.5, 0};
      const auto l = terrastat::decode_manifest(std::as_bytes(std::span(raw)), expect, tiles);
      bad += l.error.empty() ? 0U : 1U;
    }
  }
  return bad;
}

std::size_t count_matching(const fs::path& dir, const std::string& needle) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    n += e.path().filename().string().find(needle) != std::string::npos ? 1U : 0U;
  }
  return n;
}

}  // namespace

TEST_CASE("tile file names parse exactly, negatives included", "[storage][tiles]") {
  MapKind k{};
  TileKey key;
  std::uint64_t g = 0;
  REQUIRE(terrastat::hal::parse_tile_name("terrain_tile_-3_12_g17.tstat", k, key, g));
  CHECK(k == MapKind::kTerrain);
  CHECK(key == TileKey{-3, 12});
  CHECK(g == 17);
  REQUIRE(terrastat::hal::parse_tile_name("trav_tile_2147483647_-2147483648_g1.tstat", k, key, g));
  CHECK(key == TileKey{2147483647, -2147483648});
  for (const char* bad :
       {"terrain_tile_1_2_g0.tstat", "terrain_tile_1_2_g3.tstat.tmp.99", "terrain_tile_1_2.tstat",
        "terrain_tile_2147483648_0_g1.tstat", "terrain_tile_1_2_g-1.tstat", "x_tile_1_2_g3.tstat",
        "terrain_tile_1_2_g99999999999999999999999.tstat", "terrain_tile__2_g3.tstat"}) {
    INFO(bad);
    CHECK_FALSE(terrastat::hal::parse_tile_name(bad, k, key, g));
  }
}

TEST_CASE("open removes our stale temporaries and nothing else; a second open is refused",
          "[storage][tiles]") {
  Scratch s("stale");
  const char* stale[] = {"terrain_tile_1_2_g3.tstat.tmp.12345", "trav_manifest.tstat.tmp.7",
                         "terrain.tstat.tmp.4242"};
  const char* kept[] = {"other.tmp.5", "terrain.tstat.tmp.x", "notes.txt", "terrain.tstat",
                        "trav.tmp."};
  for (const char* n : stale) {
    touch(s.path() / n);
  }
  for (const char* n : kept) {
    touch(s.path() / n);
  }
  fs::create_directory(s.path() / "terrain_sub.tmp.1");  // a folder is never ours
  auto store = open_store(s);
  CHECK(store->stale_removed() == 3);
  for (const char* n : stale) {
    CHECK_FALSE(fs::exists(s.path() / n));
  }
  for (const char* n : kept) {
    CHECK(fs::exists(s.path() / n));
  }
  std::string err;
  CHECK(FileTileStore::open(s.str(), err) == nullptr);
  CHECK(err.find("in use") != std::string::npos);
  store.reset();
  CHECK(FileTileStore::open(s.str(), err) != nullptr);  // the lock died with the store
}

TEST_CASE("a fresh map refuses a folder holding a checkpoint; resume refuses other tiles",
          "[storage][tiles]") {
  Scratch s("fresh");
  CellStats c;
  c.add(2.0, 1.0);
  {
    auto store = open_store(s);
    TiledTerrainMap m(tiny_tiles(2), store.get());
    REQUIRE(m.open_fresh().empty());
    m.absorb(CellIndex{3, 3}, c);
    REQUIRE(m.checkpoint().ok);
  }
  auto store = open_store(s);
  TiledTerrainMap fresh(tiny_tiles(2), store.get());
  CHECK(fresh.open_fresh().find("already holds a checkpoint") != std::string::npos);
  auto other = tiny_tiles(2);
  other.tile_cells = 16;
  TiledTerrainMap wrong(other, store.get());
  CHECK(wrong.resume().find("tiles of 8 cells") != std::string::npos);
  TiledTerrainMap right(tiny_tiles(2), store.get());
  REQUIRE(right.resume().empty());
  REQUIRE(right.find(CellIndex{3, 3}) != nullptr);
  CHECK(right.find(CellIndex{3, 3})->sw == 1.0);
}

TEST_CASE("a full disk is reported by cause and the previous checkpoint survives",
          "[storage][tiles]") {
  Scratch s("full");
  FaultyFileOps ops;
  auto store = open_store(s, ops);
  TiledTerrainMap m(tiny_tiles(2), store.get());
  REQUIRE(m.open_fresh().empty());
  CellStats c;
  c.add(1.0, 1.0);
  m.absorb(CellIndex{0, 0}, c);
  REQUIRE(m.checkpoint().ok);
  ops.write_errno = ENOSPC;
  m.absorb(CellIndex{0, 0}, c);   // tile (0, 0) changed again
  m.absorb(CellIndex{8, 0}, c);   // tile (1, 0)
  m.absorb(CellIndex{16, 0}, c);  // needs an eviction of a changed tile: refused
  CHECK(m.counters().dropped_by(TileDrop::kStoreWriteFailed) == 1);
  CHECK(std::string(store->last_error()).find("No space left") != std::string::npos);
  CHECK_FALSE(m.checkpoint().ok);
  CHECK(count_matching(s.path(), ".tmp.") == 0);  // failed writes leave no temporary
  ops.write_errno = 0;
  store.reset();
  auto again = open_store(s);
  TiledTerrainMap back(tiny_tiles(2), again.get());
  REQUIRE(back.resume().empty());
  CHECK(back.find(CellIndex{0, 0})->sw == 1.0);  // the first checkpoint's value
  CHECK(back.find(CellIndex{8, 0}) == nullptr);
}

TEST_CASE("eviction, reload and checkpoint allocate nothing", "[storage][tiles]") {
  Scratch s("alloc");
  auto store = open_store(s);
  TiledTerrainMap m(tiny_tiles(2), store.get());
  REQUIRE(m.open_fresh().empty());
  CellStats c;
  c.add(1.0, 1.0);
  m.absorb(CellIndex{0, 0}, c);  // first use of every code path before counting
  REQUIRE(m.checkpoint().ok);
  terrastat::test::AllocationScope scope;
  for (int round = 0; round < 20; ++round) {
    for (int t = 0; t < 5; ++t) {  // five tiles through a pool of two: evict and reload
      m.absorb(CellIndex{8 * t, round % 8}, c);
    }
  }
  const bool ok = m.checkpoint().ok;
  CHECK(scope.count() == 0);
  CHECK(ok);
  CHECK(m.counters().tile_reads > 50);
  CHECK(m.counters().dropped_total() == 0);
}

TEST_CASE("a kill between any two file calls leaves a loadable checkpoint, no corrupt file",
          "[storage][tiles][crash]") {
  // Phase 1 (no fault): drive, checkpoint 1. Phase 2: drive on (evicting), checkpoint 2,
  // with the process killed after its N-th file call, for every N up to beyond the end.
  std::uint64_t total_calls = 0;
  std::size_t saw_first = 0, saw_second = 0;
  for (std::uint64_t n = 0;; ++n) {
    Scratch s("crash");
    FaultyFileOps ops;
    std::map<std::pair<std::int32_t, std::int32_t>, CellStats> first, second;
    {
      auto store = open_store(s, ops);
      TiledTerrainMap m(tiny_tiles(3), store.get());
      REQUIRE(m.open_fresh().empty());
      ReferenceTerrain ref;
      ref.next = &m;
      terrastat::TerrainMap local(tiny_local());
      drive(local, ref, 40, 1);
      REQUIRE(m.checkpoint().ok);
      first = ref.cells;
      ops.calls = 0;
      ops.die_after = n;
      drive(local, ref, 25, 2);
      const bool ok = m.checkpoint().ok;
      second = ref.cells;
      if (!ops.dead()) {
        REQUIRE(ok);
        total_calls = ops.calls;
      }
    }  // the killed process's objects go; everything they try fails
    INFO("killed after call " << n << " of " << total_calls);
    REQUIRE(corrupt_files(s.path()) == 0);
    auto store = open_store(s);
    TiledTerrainMap back(tiny_tiles(3), store.get());
    const std::string err = back.resume();
    REQUIRE(err.empty());
    REQUIRE((back.checkpoint_sequence() == 1 || back.checkpoint_sequence() == 2));
    const auto& want = back.checkpoint_sequence() == 1 ? first : second;
    REQUIRE(mismatches(back, want) == 0);
    (back.checkpoint_sequence() == 1 ? saw_first : saw_second) += 1;
    // Restart left exactly the files the checkpoint names, and no temporary.
    CHECK(count_matching(s.path(), ".tmp.") == 0);
    CHECK(count_matching(s.path(), "terrain_tile_") == back.known_tiles());
    if (total_calls != 0 && n > total_calls) {
      break;
    }
  }
  CHECK(total_calls > 50);  // the phase really did file work worth killing
  CHECK(saw_first > 0);
  CHECK(saw_second > 0);
}
