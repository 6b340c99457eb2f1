// The files of a tiled checkpoint keep the map file family's guarantees: a tile is a
// complete map file of its own grid; the manifest refuses every truncation, bit flips,
// absurd headers (before allocating), duplicates and more tiles than configured; a stored
// tile swapped for another is refused on reload.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/map_file_buffers.hpp"
#include "core/terrain/tile_directory.hpp"
#include "test/core/tile_test_support.hpp"

using namespace terrastat;

namespace {

TiledMapConfig tiles_of_8(std::uint32_t pool) {
  TiledMapConfig c;
  c.resolution_m = 0.5;
  c.tile_cells = 8;
  c.pool_tiles = pool;
  c.max_tiles = 64;
  c.memory_budget_mib = 4;
  return c;
}

// A map of three tiles with random cells, checkpointed into `store`.
void checkpointed_map(test::MemoryTileStore& store) {
  TiledTerrainMap m(tiles_of_8(4), &store);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> z(100.0, 0.3);
  for (int i = 0; i < 300; ++i) {
    CellStats s;
    s.add(z(rng), 1.0 + static_cast<double>(rng() % 5));
    m.absorb(
        CellIndex{static_cast<std::int32_t>(rng() % 24) - 8, static_cast<std::int32_t>(rng() % 8)},
        s);
  }
  REQUIRE(m.checkpoint().ok);
}

const ManifestInfo kExpect{MapKind::kTerrain, 8, 0.5, 0};

std::string decode_error(std::span<const std::byte> bytes, std::uint32_t capacity = 64) {
  TileDirectory dir(capacity);
  const auto l = decode_manifest(bytes, kExpect, dir);
  if (!l.error.empty()) {
    CHECK(dir.size() == 0);  // nothing half-known after a refusal
  }
  return l.error;
}

}  // namespace

TEST_CASE("a stored tile is a map file of its own grid, bit for bit", "[mapfile][tiled]") {
  test::MemoryTileStore store;
  checkpointed_map(store);
  REQUIRE(store.tiles.size() == 3);
  TiledTerrainMap m(tiles_of_8(4), &store);
  REQUIRE(m.resume().empty());
  for (const auto& [key, bytes] : store.tiles) {
    SpanSource src(bytes);
    const auto loaded = load_terrain_map(src);
    REQUIRE(loaded.map != nullptr);
    const CellIndex origin{std::get<1>(key) * 8, std::get<2>(key) * 8};
    CHECK(loaded.map->origin() == origin);
    CHECK(loaded.map->nx() == 8);
    for (std::int32_t y = 0; y < 8; ++y) {
      for (std::int32_t x = 0; x < 8; ++x) {
        const CellIndex g{origin.x + x, origin.y + y};
        const CellStats* a = loaded.map->find(g);
        const CellStats* b = m.find(g);
        REQUIRE(b != nullptr);
        CHECK(test::same_bits(*a, *b));
      }
    }
  }
}

TEST_CASE("every truncation and 400 bit flips of a manifest are refused", "[mapfile][tiled]") {
  test::MemoryTileStore store;
  checkpointed_map(store);
  const std::vector<std::byte> good = store.manifests.begin()->second;
  REQUIRE(good.size() == manifest_bytes(3));
  CHECK(decode_error(good).empty());
  for (std::size_t len = 0; len < good.size(); ++len) {
    INFO("length " << len);
    REQUIRE_FALSE(decode_error(std::span<const std::byte>(good).first(len)).empty());
  }
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 400; ++trial) {
    auto bytes = good;
    const std::size_t at = rng() % bytes.size();
    bytes[at] ^= std::byte{static_cast<unsigned char>(1U << (rng() % 8))};
    INFO("byte " << at);
    REQUIRE_FALSE(decode_error(bytes).empty());
  }
}

TEST_CASE("absurd, oversized and inconsistent manifests are refused with reasons",
          "[mapfile][tiled]") {
  test::MemoryTileStore store;
  checkpointed_map(store);
  const std::vector<std::byte> good = store.manifests.begin()->second;
  // A header claiming 2^24 + 1 records is refused before anything is read or allocated.
  auto huge = good;
  const std::uint32_t big = (1U << 24U) + 1;
  std::memcpy(huge.data() + 32, &big, 4);
  CHECK(decode_error(huge).find("impossible grid") != std::string::npos);
  // More tiles than max_tiles: a clear reason, whatever the CRC.
  CHECK(decode_error(good, 2).find("more than the configured max_tiles") != std::string::npos);
  // A manifest of other tiles (size, or resolution) is refused.
  TileDirectory dir(64);
  ManifestInfo other = kExpect;
  other.tile_cells = 16;
  CHECK(decode_manifest(good, other, dir).error.find("tiles of 8 cells") != std::string::npos);
  other = kExpect;
  other.resolution_m = 0.25;
  CHECK(decode_manifest(good, other, dir).error.find("resolution") != std::string::npos);
  // A duplicated tile, with a valid CRC, is refused.
  std::vector<TileEntry> entries(2);
  entries[0].key = entries[1].key = TileKey{1, 1};
  entries[0].live_gen = 1;
  entries[1].live_gen = 2;
  std::vector<std::byte> buf(manifest_bytes(2));
  const std::size_t n = encode_manifest(ManifestInfo{MapKind::kTerrain, 8, 0.5, 1}, entries, buf);
  REQUIRE(n == buf.size());
  CHECK(decode_error(buf).find("listed twice") != std::string::npos);
  // A traversability manifest is not a terrain one.
  CHECK(decode_manifest(good, ManifestInfo{MapKind::kTraversability, 8, 0.5, 0}, dir)
            .error.find("another kind") != std::string::npos);
}

TEST_CASE("a stored tile swapped for another is refused on reload", "[mapfile][tiled]") {
  test::MemoryTileStore store;
  checkpointed_map(store);
  auto a = store.tiles.begin();
  auto b = std::next(a);
  std::swap(a->second, b->second);  // both valid map files, under each other's names
  TiledTerrainMap m(tiles_of_8(4), &store);
  REQUIRE(m.resume().empty());
  const CellIndex in_a{std::get<1>(a->first) * 8, std::get<2>(a->first) * 8};
  CHECK(m.find(in_a) == nullptr);
  CHECK(m.counters().read_failures == 1);
  CHECK(m.counters().lookup_failures == 1);
  CellStats s;
  s.add(1.0, 1.0);
  m.absorb(in_a, s);  // never retried: counted as unreadable, the bytes are left alone
  CHECK(m.counters().dropped_by(TileDrop::kStoreReadFailed) == 1);
}
