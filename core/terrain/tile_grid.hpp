#pragma once
// A sparse tiled grid: the storage of both tiled global maps (global_terrain_map_tiled.hpp,
// core/trav/global/global_trav_map_tiled.hpp). The unbounded map-frame cell grid is cut into square
// tiles of `tile_cells` × `tile_cells` cells; a tile exists once a cell in it is written.
// Tiles live in a fixed pool allocated at construction; when the pool is full the least
// recently used tile is written to the TileStore (if it changed since it was last stored)
// and its slot reused; a stored tile is read back, bit for bit, the next time it is needed.
// A map therefore keeps every cell it was given with bounded RAM, for as long as the
// directory (max_tiles) and the store last; whatever it cannot keep is counted by cause
// (TileDrop), never dropped silently.
//
// Checkpoints (checkpoint()): every changed resident tile is written as a new generation
// file, the folder synced, then one manifest naming every tile's current file replaces the
// previous one atomically. Files named by the committed manifest are never changed or
// removed until a newer manifest is committed, so a crash at any moment leaves the previous
// complete checkpoint (or the new one) loadable; resume() loads it and removes tile files
// no manifest names (left by a killed run). Exactly-once pooling survives evictions,
// reloads and checkpoints: a cell's bytes are copied, never recomputed.
//
// Thread role: one thread, the global-map worker (SCHED_OTHER). With a store attached any
// call except the const lookups may block on file I/O; never call it from a real-time task
// (the map task hands cells over through a ring). Allocation: everything at construction;
// absorbing, evicting, reloading and checkpointing allocate nothing (tested), except the
// error text of a reload that fails, the folder listing of the prune that follows a failed
// manifest write, and resume()/open_fresh() at start-up. No exceptions after construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/terrain/tile_directory.hpp"
#include "core/terrain/tile_store.hpp"

namespace terrastat {

struct TiledMapConfig {
  double resolution_m = 0.2;              // cell side (m); must equal the local map's
  std::int32_t tile_cells = 256;          // tile side in cells, a power of two in 8..4096
  std::uint32_t pool_tiles = 64;          // tiles held in RAM at once (1..65536)
  std::uint32_t max_tiles = 65536;        // tiles the map can know in all (pool_tiles..2^22)
  std::uint64_t memory_budget_mib = 256;  // RAM the map may allocate, checked before it does
};

// Why a cell handed to the map could not be kept.
enum class TileDrop : std::uint8_t {
  kPoolExhausted,     // pool full and no store to evict to
  kStoreWriteFailed,  // pool full of changed tiles and the store refused to write one
  kStoreReadFailed,   // the cell's tile is stored but could not be read or verified
  kDirectoryFull,     // a new tile, and max_tiles are already known
  kInvalid,           // the value itself is not fusable (NaN, negative weight, ...)
};
inline constexpr std::size_t kTileDropCauses = 5;
const char* to_string(TileDrop d) noexcept;

struct TileCounters {
  std::array<std::uint64_t, kTileDropCauses> dropped{};  // cells not kept, per TileDrop
  std::uint64_t tiles_created = 0;
  std::uint64_t evictions = 0;
  std::uint64_t tile_writes = 0;
  std::uint64_t tile_reads = 0;
  std::uint64_t bytes_written = 0;
  std::uint64_t bytes_read = 0;
  std::uint64_t write_failures = 0;
  std::uint64_t read_failures = 0;    // store errors and files that failed to verify
  std::uint64_t remove_failures = 0;  // superseded files left behind (pruned later)
  std::uint64_t lookup_failures = 0;  // a lookup could not bring a stored tile in
  std::uint64_t checkpoints = 0;
  std::uint64_t checkpoint_failures = 0;
  [[nodiscard]] std::uint64_t dropped_total() const noexcept {
    std::uint64_t s = 0;
    for (const std::uint64_t d : dropped) {
      s += d;
    }
    return s;
  }
  [[nodiscard]] std::uint64_t dropped_by(TileDrop d) const noexcept {
    return dropped[static_cast<std::size_t>(d)];
  }
};

// What a configuration allocates, in bytes.
struct TileMemory {
  std::uint64_t pool = 0;
  std::uint64_t directory = 0;
  std::uint64_t buffers = 0;  // one tile file and one manifest
  [[nodiscard]] std::uint64_t total() const noexcept { return pool + directory + buffers; }
};
TileMemory tile_memory(const TiledMapConfig& c, std::size_t cell_bytes,
                       std::size_t record_bytes) noexcept;
// Empty when `c` is valid and fits its budget, else the reason, e.g. "global terrain map:
// needs 1030 MiB (pool 1024, directory 2, buffers 4), memory_budget_mib is 256".
std::string check_tiled_config(const TiledMapConfig& c, const char* name, std::size_t cell_bytes,
                               std::size_t record_bytes);

// `c` itself, or throws std::invalid_argument with check_tiled_config's reason. Runs before
// anything is allocated: a clear "needs N MiB", never bad_alloc.
TiledMapConfig checked_tiled_config(const TiledMapConfig& c, const char* name,
                                    std::size_t cell_bytes, std::size_t record_bytes);

struct CheckpointResult {
  bool ok = false;
  std::uint64_t sequence = 0;       // the committed checkpoint's number
  std::uint64_t tiles = 0;          // tiles it names
  std::uint64_t tiles_written = 0;  // of which written by this call
  const char* failed_step = nullptr;
};

// Traits: Cell (trivially copyable), kKind (kTerrain | kTraversability), kRecordBytes,
// encode(const Cell&) -> std::array<std::byte, kRecordBytes>, decode(span, Cell&) -> bool.
template <class Traits>
class TileGrid {
 public:
  using Cell = typename Traits::Cell;

  // Allocates the pool, directory and I/O buffers. `store` may be null (RAM only: a full
  // pool then drops new tiles as kPoolExhausted); it must outlive the grid. Throws
  // std::invalid_argument with check_tiled_config's message (initialisation only).
  TileGrid(const TiledMapConfig& config, TileStore* store, const char* name);

  // A store-backed map starts with one of these (start-up, may allocate error text):
  // open_fresh() refuses a folder that holds a checkpoint of this kind and removes stale
  // tile files of a run that never checkpointed; resume() loads the checkpoint (tiles stay
  // stored until needed) and removes tile files it does not name. Empty string: success.
  // resume_or_fresh() resumes where a checkpoint exists and otherwise opens fresh, saying
  // which in *resumed: what a restart after a crash needs, whenever the crash came (before
  // the first checkpoint, or between the two maps' first manifests).
  std::string open_fresh();
  std::string resume();
  std::string resume_or_fresh(bool* resumed);

  // The cell at `g`, brought into the pool (created empty, or read back) and marked changed;
  // nullptr when it cannot be kept (the cause is counted, the caller counts the value).
  Cell* cell_for_update(CellIndex g) noexcept;
  // The cell at `g` if its tile is known, reading it back if stored (so it may evict); the
  // pointer is valid until the next non-const call. nullptr: never written, or unreadable.
  const Cell* find(CellIndex g) noexcept;
  // Never does I/O: nullptr unless the tile is resident.
  [[nodiscard]] const Cell* find_resident(CellIndex g) const noexcept;

  CheckpointResult checkpoint() noexcept;

  // Calls f(TileKey, std::span<const Cell>) once per known tile for which want(TileKey) is
  // true, bringing stored tiles in one at a time (so it may evict); f must not call the
  // grid. Returns the wanted tiles it could not bring in.
  template <class F, class Want>
  std::uint64_t visit_tiles(F&& f, Want&& want) noexcept {
    std::uint64_t skipped = 0;
    for (std::size_t i = 0; i < dir_.size(); ++i) {
      const TileKey key = dir_.entries()[i].key;
      if (!want(key)) {
        continue;
      }
      const std::int32_t s = acquire(key, false);
      if (s < 0) {
        ++skipped;
        continue;
      }
      f(key, std::span<const Cell>(cells_.data() + slot_offset(s), area_));
    }
    return skipped;
  }
  template <class F>
  std::uint64_t visit_tiles(F&& f) noexcept {
    return visit_tiles(std::forward<F>(f), [](TileKey) { return true; });
  }

  // Cells covered by the known tiles (tile-aligned), nullopt if none.
  [[nodiscard]] std::optional<GridSpec> known_bounds() const noexcept;
  [[nodiscard]] TileKey tile_of(CellIndex g) const noexcept;
  [[nodiscard]] const TiledMapConfig& config() const noexcept { return config_; }
  [[nodiscard]] const TileCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::size_t known_tiles() const noexcept { return dir_.size(); }
  [[nodiscard]] std::size_t resident_tiles() const noexcept { return slots_.size() - free_count_; }
  [[nodiscard]] std::uint64_t checkpoint_sequence() const noexcept { return sequence_; }
  void count_drop(TileDrop d) noexcept { ++counters_.dropped[static_cast<std::size_t>(d)]; }

 private:
  struct Slot {
    std::int32_t entry = -1;  // directory index, -1 when free
    bool dirty = false;       // changed since last stored
    std::uint64_t stamp = 0;  // last acquisition, for LRU
  };

  [[nodiscard]] std::size_t slot_offset(std::int32_t s) const noexcept {
    return static_cast<std::size_t>(s) * area_;
  }
  [[nodiscard]] std::size_t local_index(CellIndex g, TileKey k) const noexcept;
  [[nodiscard]] GridSpec tile_grid(TileKey k) const noexcept;
  std::int32_t acquire(TileKey key, bool update) noexcept;
  std::int32_t bring_in(TileEntry* e, TileKey key, bool update) noexcept;
  std::int32_t free_slot(TileDrop& why) noexcept;
  [[nodiscard]] std::int32_t lru_slot(bool clean_only) const noexcept;
  void attach(TileEntry& e, std::int32_t s) noexcept;
  void detach(std::int32_t s) noexcept;
  bool write_slot(std::int32_t s) noexcept;
  bool read_slot(const TileEntry& e, std::int32_t s) noexcept;
  std::size_t encode_tile(std::int32_t s, TileKey key) noexcept;
  bool decode_tile(std::int32_t s, TileKey key, std::size_t bytes) noexcept;
  void remove_file(TileKey key, std::uint64_t gen) noexcept;
  bool commit_manifest(CheckpointResult& out) noexcept;
  PruneResult prune() noexcept;

  TiledMapConfig config_;
  TileStore* store_;
  std::size_t area_;
  std::vector<Cell> cells_;
  std::vector<Slot> slots_;
  std::vector<std::int32_t> free_;
  std::size_t free_count_ = 0;
  TileDirectory dir_;
  std::vector<std::byte> io_;        // one tile file
  std::vector<std::byte> manifest_;  // one manifest of max_tiles tiles
  std::uint64_t clock_ = 0;
  std::uint64_t next_gen_ = 1;
  std::uint64_t sequence_ = 0;
  bool uncertain_ = false;  // a manifest write failed: it may or may not be on disk
  TileKey last_key_;
  std::int32_t last_slot_ = -1;
  TileCounters counters_;
};

}  // namespace terrastat
