#pragma once
// Test doubles for the tiled global maps: a tile store in memory with injectable faults, and
// an unbounded reference map (std::map of cells, no tiles, no eviction) to compare with.
#include <cstring>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "core/terrain/cell_sink.hpp"
#include "core/terrain/tile_store.hpp"

namespace terrastat::test {

class MemoryTileStore final : public TileStore {
 public:
  using Key = std::tuple<std::uint32_t, std::int32_t, std::int32_t, std::uint64_t>;
  std::map<Key, std::vector<std::byte>> tiles;
  std::map<std::uint32_t, std::vector<std::byte>> manifests;
  bool fail_writes = false;    // every tile write refused (a full disk)
  bool lose_writes = false;    // tile writes report success and store nothing (negative control)
  bool fail_manifest = false;  // manifest writes refused
  std::uint64_t writes = 0;

  static Key key(MapKind k, TileKey t, std::uint64_t g) {
    return {static_cast<std::uint32_t>(k), t.tx, t.ty, g};
  }
  TileIo write_tile(MapKind k, TileKey t, std::uint64_t g,
                    std::span<const std::byte> bytes) noexcept override {
    if (fail_writes) {
      return TileIo::kFailed;
    }
    ++writes;
    if (!lose_writes) {
      tiles[key(k, t, g)].assign(bytes.begin(), bytes.end());
    }
    return TileIo::kOk;
  }
  TileIo read_tile(MapKind k, TileKey t, std::uint64_t g, std::span<std::byte> out,
                   std::size_t& size) noexcept override {
    const auto it = tiles.find(key(k, t, g));
    return copy_out(it == tiles.end() ? nullptr : &it->second, out, size);
  }
  TileIo remove_tile(MapKind k, TileKey t, std::uint64_t g) noexcept override {
    tiles.erase(key(k, t, g));
    return TileIo::kOk;
  }
  TileIo sync() noexcept override { return TileIo::kOk; }
  TileIo write_manifest(MapKind k, std::span<const std::byte> bytes) noexcept override {
    if (fail_manifest) {
      return TileIo::kFailed;
    }
    manifests[static_cast<std::uint32_t>(k)].assign(bytes.begin(), bytes.end());
    return TileIo::kOk;
  }
  TileIo read_manifest(MapKind k, std::span<std::byte> out, std::size_t& size) noexcept override {
    const auto it = manifests.find(static_cast<std::uint32_t>(k));
    return copy_out(it == manifests.end() ? nullptr : &it->second, out, size);
  }
  PruneResult prune_tiles(MapKind k, const TileFileFilter& filter) noexcept override {
    PruneResult p;
    for (auto it = tiles.begin(); it != tiles.end();) {
      const auto& [kind, tx, ty, g] = it->first;
      if (kind == static_cast<std::uint32_t>(k)) {
        p.max_generation = std::max(p.max_generation, g);
        if (!filter.keep(TileKey{tx, ty}, g)) {
          it = tiles.erase(it);
          ++p.removed;
          continue;
        }
      }
      ++it;
    }
    return p;
  }

 private:
  static TileIo copy_out(const std::vector<std::byte>* v, std::span<std::byte> out,
                         std::size_t& size) noexcept {
    if (v == nullptr) {
      return TileIo::kAbsent;
    }
    if (v->size() > out.size()) {
      return TileIo::kTooLarge;
    }
    std::memcpy(out.data(), v->data(), v->size());
    size = v->size();
    return TileIo::kOk;
  }
};

// Every hand-over pooled into an unbounded map, and forwarded to `next` unchanged.
struct ReferenceTerrain final : CellSink {
  CellSink* next = nullptr;
  std::map<std::pair<std::int32_t, std::int32_t>, CellStats> cells;
  void absorb(CellIndex g, const CellStats& s) noexcept override {
    cells[{g.x, g.y}].merge(s);
    if (next != nullptr) {
      next->absorb(g, s);
    }
  }
};

// Bit for bit, on purpose: the tiled and dense maps must hold the same doubles, so equal
// values with other bits (-0.0 and 0.0, NaN payloads) must differ here. CellStats has no
// padding (core/terrain/cell_stats.hpp asserts its size), so every byte compared is a member's.
inline bool same_bits(const CellStats& a, const CellStats& b) noexcept {
  return std::memcmp(&a, &b, sizeof a) == 0;  // NOLINT(bugprone-suspicious-memory-comparison)
}

}  // namespace terrastat::test
