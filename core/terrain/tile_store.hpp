#pragma once
// Where a tiled global map (tile_grid.hpp) keeps its cold tiles and its checkpoints. core
// defines the protocol — which tile files exist, when a checkpoint is complete, which files
// may be removed — and stays OS-free; hal/storage/file_tile_store.hpp implements this
// interface over the files of one map folder, tests over memory with injected faults.
//
// Each tile file is a complete map file (map_file.hpp, kind kTerrain or kTraversability, the
// tile's own grid) named by (kind, tile, generation). A generation is written once and never
// changed, so a manifest that names it stays valid until the map itself removes the file,
// which it does only once no committed manifest names it.
//
// Thread role: every call may block on I/O. Only the global-map worker (SCHED_OTHER, not a
// real-time task) calls a store. Allocation: implementations allocate nothing per call; the
// buffers are the caller's. Errors are values (TileIo), never exceptions.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/terrain/map_file.hpp"

namespace terrastat {

// A tile's position: it covers cells [tx·n, tx·n + n) × [ty·n, ty·n + n) for tiles of n cells.
struct TileKey {
  std::int32_t tx = 0;
  std::int32_t ty = 0;
  friend bool operator==(TileKey, TileKey) = default;
};

enum class TileIo : std::uint8_t {
  kOk,
  kAbsent,    // no such file
  kTooLarge,  // the file does not fit the caller's buffer (so it is not one of ours)
  kFailed,    // an I/O error (the store's error() says which call and why)
};

const char* to_string(TileIo r) noexcept;

// Decides, for each tile file a store lists, whether it stays.
class TileFileFilter {
 public:
  TileFileFilter() = default;
  TileFileFilter(const TileFileFilter&) = delete;
  TileFileFilter& operator=(const TileFileFilter&) = delete;
  TileFileFilter(TileFileFilter&&) = delete;
  TileFileFilter& operator=(TileFileFilter&&) = delete;
  virtual ~TileFileFilter() = default;
  [[nodiscard]] virtual bool keep(TileKey key, std::uint64_t generation) const noexcept = 0;
};

struct PruneResult {
  std::uint64_t removed = 0;
  std::uint64_t failed = 0;          // files that should have gone but could not be removed
  std::uint64_t max_generation = 0;  // highest generation seen in any file name, kept or not
  bool ok = true;                    // false if the folder could not be listed
};

class TileStore {
 public:
  TileStore() = default;
  TileStore(const TileStore&) = delete;
  TileStore& operator=(const TileStore&) = delete;
  TileStore(TileStore&&) = delete;
  TileStore& operator=(TileStore&&) = delete;
  virtual ~TileStore() = default;

  // Writes a whole tile file so that after a crash its name either does not exist or holds
  // every byte (temporary file, fsync, rename). Not yet durable across power loss until
  // sync() (the folder entry).
  virtual TileIo write_tile(MapKind kind, TileKey key, std::uint64_t generation,
                            std::span<const std::byte> bytes) noexcept = 0;
  // Reads a whole tile file into `out`; `size` receives its length.
  virtual TileIo read_tile(MapKind kind, TileKey key, std::uint64_t generation,
                           std::span<std::byte> out, std::size_t& size) noexcept = 0;
  virtual TileIo remove_tile(MapKind kind, TileKey key, std::uint64_t generation) noexcept = 0;
  // Makes every tile written so far durable (fsync of the folder).
  virtual TileIo sync() noexcept = 0;
  // Replaces the manifest of `kind` (kTerrain or kTraversability) atomically and durably:
  // after a crash at any moment the old or the new manifest is there, whole.
  virtual TileIo write_manifest(MapKind kind, std::span<const std::byte> bytes) noexcept = 0;
  virtual TileIo read_manifest(MapKind kind, std::span<std::byte> out,
                               std::size_t& size) noexcept = 0;
  // Lists every tile file of `kind` and removes the ones `filter` does not keep.
  virtual PruneResult prune_tiles(MapKind kind, const TileFileFilter& filter) noexcept = 0;
};

}  // namespace terrastat
