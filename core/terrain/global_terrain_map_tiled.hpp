#pragma once
// The tiled global terrain map (paper §3.3, eq. 11; paper-notes §3): the same exact pooling
// of cell moments as GlobalTerrainMap, over an unbounded grid of sparse tiles (tile_grid.hpp)
// instead of a fixed extent, so a drive of any length keeps every cell it saw with bounded
// RAM (cold tiles go to the TileStore and come back bit for bit). Because the local map
// hands a cell over exactly once and a tile's bytes are only ever copied, Σ S_w over this
// map + the local map + dropped_weight() equals Σ w ingested, across evictions, reloads,
// checkpoints and restarts from a checkpoint.
//
// Drop-in for GlobalTerrainMap where it is fed: absorb() (CellSink), find(), checkpoint()
// and resume() in place of save/load; to_dense() gives a GlobalTerrainMap window for the
// renderers and the single-file format (save_terrain_map).
//
// Thread role: the global-map worker only (see tile_grid.hpp): with a store, absorb() may
// write or read a tile file, so unlike CellSink's general contract it blocks; the map task
// must hand cells over through a ring, never call this directly. No allocation or exception
// after construction (to_dense, open_fresh and resume excepted: start-up and tools).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/terrain/cell_sink.hpp"
#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/map_file.hpp"
#include "core/terrain/tile_grid.hpp"

namespace terrastat {

struct TerrainTileTraits {
  using Cell = CellStats;
  static constexpr MapKind kKind = MapKind::kTerrain;
  static constexpr std::size_t kRecordBytes = kTerrainRecordBytes;
  static std::array<std::byte, kRecordBytes> encode(const CellStats& c) noexcept {
    return encode_terrain_record(c);
  }
  static bool decode(std::span<const std::byte> r, CellStats& c) noexcept {
    return decode_terrain_record(r, c);
  }
};

extern template class TileGrid<TerrainTileTraits>;

class TiledTerrainMap final : public CellSink {
 public:
  // Throws std::invalid_argument (initialisation only) with check_tiled_config's reason,
  // e.g. "global terrain map: needs 1030 MiB ...". `store` may be null (RAM only).
  explicit TiledTerrainMap(const TiledMapConfig& config, TileStore* store = nullptr);

  std::string open_fresh() { return grid_.open_fresh(); }
  std::string resume() { return grid_.resume(); }
  std::string resume_or_fresh(bool* resumed) { return grid_.resume_or_fresh(resumed); }

  // Pools `stats` into the cell (exact; see CellStats::merge). A cell that cannot be kept
  // is counted by cause and its weight added to dropped_weight().
  void absorb(CellIndex cell, const CellStats& stats) noexcept override;

  const CellStats* find(CellIndex g) noexcept { return grid_.find(g); }
  [[nodiscard]] const CellStats* find_resident(CellIndex g) const noexcept {
    return grid_.find_resident(g);
  }
  CheckpointResult checkpoint() noexcept { return grid_.checkpoint(); }
  template <class F>
  std::uint64_t visit_tiles(F&& f) noexcept {
    return grid_.visit_tiles(std::forward<F>(f));
  }

  // A dense copy of `window` (cells never written are empty). Refused, with the reason in
  // `error`, when it would exceed `budget_mib` or 2^24 cells, or a wanted tile cannot be
  // read. For tools and exports, not the worker's loop (it allocates the window).
  std::unique_ptr<GlobalTerrainMap> to_dense(const GridSpec& window, std::uint64_t budget_mib,
                                             std::string& error);
  // The tile-aligned cells covered so far (nullopt if none).
  [[nodiscard]] std::optional<GridSpec> known_bounds() const noexcept {
    return grid_.known_bounds();
  }

  [[nodiscard]] double resolution() const noexcept { return grid_.config().resolution_m; }
  [[nodiscard]] const TiledMapConfig& config() const noexcept { return grid_.config(); }
  [[nodiscard]] std::uint64_t absorbed() const noexcept { return absorbed_; }
  [[nodiscard]] double dropped_weight() const noexcept { return dropped_weight_; }
  [[nodiscard]] const TileCounters& counters() const noexcept { return grid_.counters(); }
  [[nodiscard]] std::uint64_t checkpoint_sequence() const noexcept {
    return grid_.checkpoint_sequence();
  }
  [[nodiscard]] std::size_t known_tiles() const noexcept { return grid_.known_tiles(); }
  [[nodiscard]] std::size_t resident_tiles() const noexcept { return grid_.resident_tiles(); }

 private:
  TileGrid<TerrainTileTraits> grid_;
  std::uint64_t absorbed_ = 0;
  double dropped_weight_ = 0.0;
};

}  // namespace terrastat
