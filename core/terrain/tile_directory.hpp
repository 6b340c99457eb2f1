#pragma once
// The directory of a tiled global map: every tile the map knows (resident in the pool or
// stored), with the generations of its files, in a fixed-capacity open-addressing table
// allocated once. Entries are never removed while the map lives (a tile once seen stays
// known), so an entry's address and index are stable.
//
// The manifest of a checkpoint (one map file, kind kTerrainManifest or
// kTraversabilityManifest, 32-byte records, header + CRC as every map file):
//   header grid: origin (0, 0), nx = 1 + tiles, ny = 1, resolution = the cells' (m)
//   record 0:    "TILEMNFT", tile_cells u32, tile map kind u32, sequence u64, tiles u64
//   record 1..:  tx i32, ty i32, generation u64, file bytes u64, file CRC u32, reserved u32
// The file CRC is the tile file's own trailer, so a checkpoint names one exact file version.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/terrain/tile_store.hpp"

namespace terrastat {

struct TileEntry {
  TileKey key;
  std::int32_t slot = -1;            // pool slot while resident, else -1
  std::uint64_t live_gen = 0;        // newest stored file (0: never stored)
  std::uint64_t live_bytes = 0;      // its length
  std::uint32_t live_crc = 0;        // its trailer CRC
  std::uint64_t checkpoint_gen = 0;  // the file the last committed manifest names (0: none)
  bool unreadable = false;           // its file failed to read or verify: never retried
};

class TileDirectory {
 public:
  // Allocates room for `capacity` tiles (initialisation only).
  explicit TileDirectory(std::uint32_t capacity);

  [[nodiscard]] TileEntry* find(TileKey key) noexcept;
  [[nodiscard]] const TileEntry* find(TileKey key) const noexcept;
  // Adds a tile that is not yet known; nullptr when the directory is full.
  TileEntry* insert(TileKey key) noexcept;
  [[nodiscard]] std::span<TileEntry> entries() noexcept { return {entries_.data(), count_}; }
  [[nodiscard]] std::span<const TileEntry> entries() const noexcept {
    return {entries_.data(), count_};
  }
  // Forgets every tile (a failed manifest load leaves nothing half-known).
  void clear() noexcept;
  [[nodiscard]] bool full() const noexcept { return count_ == entries_.size(); }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }

  // Bytes a directory of `capacity` tiles allocates (for the memory check).
  static std::uint64_t bytes_for(std::uint32_t capacity) noexcept;

 private:
  [[nodiscard]] std::size_t probe_start(TileKey key) const noexcept;
  [[nodiscard]] std::int32_t index_of(TileKey key) const noexcept;  // -1: absent
  std::vector<TileEntry> entries_;
  std::vector<std::int32_t> table_;  // entry index or -1; power-of-two size ≥ 2 × capacity
  std::size_t count_ = 0;
};

struct ManifestInfo {
  MapKind tile_kind = MapKind::kTerrain;
  std::int32_t tile_cells = 0;
  double resolution_m = 0.0;
  std::uint64_t sequence = 0;  // checkpoint number, 1 for the first
};

// Bytes of a manifest naming `tiles` tiles.
constexpr std::size_t manifest_bytes(std::size_t tiles) noexcept {
  return kMapHeaderBytes + 32 * (tiles + 1) + 4;
}
MapKind manifest_kind(MapKind tile_kind) noexcept;

// Encodes a manifest of every entry with a stored file into `out`; returns the bytes used,
// 0 if `out` is too small.
std::size_t encode_manifest(const ManifestInfo& info, std::span<const TileEntry> entries,
                            std::span<std::byte> out) noexcept;

struct ManifestLoad {
  std::string error;  // empty on success
  std::uint64_t sequence = 0;
  std::uint64_t max_generation = 0;
};
// Validates a manifest against the map's own parameters (`expect`, sequence ignored) and
// adds its tiles to an empty `dir` (live = checkpoint generation). On any error `dir` is
// left empty.
ManifestLoad decode_manifest(std::span<const std::byte> bytes, const ManifestInfo& expect,
                             TileDirectory& dir);

}  // namespace terrastat
