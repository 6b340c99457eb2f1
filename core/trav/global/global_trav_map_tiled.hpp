#pragma once
// The tiled global traversability map (paper §3.5; paper-notes §6): the variance-weighted
// fusion of GlobalTravMap (fuse_visit, bit for bit the same) over an unbounded grid of
// sparse tiles at the traversability resolution (core/terrain/tile_grid.hpp), so a drive of
// any length keeps every cell it saw with bounded RAM; cold tiles go to the TileStore and
// come back bit for bit. Defaults: 128-cell tiles of 0.4 m = 51.2 m, 384 KiB each.
//
// Drop-in for GlobalTravMap where it is fed: absorb() (TravSink), fuse(), find(),
// checkpoint()/resume(); to_dense() gives a GlobalTravMap window for the renderers and the
// single-file format (save_trav_map).
//
// Thread role: the global-map worker only (see tile_grid.hpp): with a store, absorb() may
// block on a tile file, so the traversability task hands cells over through a ring. No
// allocation or exception after construction (to_dense, open_fresh, resume excepted).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/terrain/tile_grid.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_sink.hpp"

namespace terrastat {

struct TravTileTraits {
  using Cell = GlobalTravCell;
  static constexpr MapKind kKind = MapKind::kTraversability;
  static constexpr std::size_t kRecordBytes = kTravRecordBytes;
  static std::array<std::byte, kRecordBytes> encode(const GlobalTravCell& c) noexcept {
    return encode_trav_record(c);
  }
  static bool decode(std::span<const std::byte> r, GlobalTravCell& c) noexcept {
    return decode_trav_record(r, c);
  }
};

extern template class TileGrid<TravTileTraits>;

// The defaults for the traversability resolution (0.4 m, 128-cell tiles).
TiledMapConfig default_tiled_trav_config() noexcept;

class TiledTravMap final : public TravSink {
 public:
  // Throws std::invalid_argument (initialisation only): a bad config, its memory above the
  // budget ("needs N MiB"), or min_variance not positive. `store` may be null (RAM only).
  explicit TiledTravMap(const TiledMapConfig& config, TileStore* store = nullptr,
                        double min_variance = 1e-6);

  std::string open_fresh() { return grid_.open_fresh(); }
  std::string resume() { return grid_.resume(); }
  std::string resume_or_fresh(bool* resumed) { return grid_.resume_or_fresh(resumed); }

  void absorb(CellIndex cell, const TravCell& result) noexcept override;
  // One visit with an explicit (τ, σ²); invalid visits and cells that cannot be kept are
  // counted by cause (counters().dropped), unknown ones by dropped_unknown().
  void fuse(CellIndex cell, double tau, double variance) noexcept;

  const GlobalTravCell* find(CellIndex g) noexcept { return grid_.find(g); }
  [[nodiscard]] const GlobalTravCell* find_resident(CellIndex g) const noexcept {
    return grid_.find_resident(g);
  }
  CheckpointResult checkpoint() noexcept { return grid_.checkpoint(); }
  template <class F>
  std::uint64_t visit_tiles(F&& f) noexcept {
    return grid_.visit_tiles(std::forward<F>(f));
  }
  // A dense copy of `window`; refused (reason in `error`) above `budget_mib`, 2^24 cells,
  // or when a wanted tile cannot be read. For tools, not the worker's loop.
  std::unique_ptr<GlobalTravMap> to_dense(const GridSpec& window, std::uint64_t budget_mib,
                                          std::string& error);
  [[nodiscard]] std::optional<GridSpec> known_bounds() const noexcept {
    return grid_.known_bounds();
  }

  [[nodiscard]] const TiledMapConfig& config() const noexcept { return grid_.config(); }
  [[nodiscard]] std::uint64_t fused() const noexcept { return fused_; }
  [[nodiscard]] std::uint64_t dropped_unknown() const noexcept { return dropped_unknown_; }
  [[nodiscard]] const TileCounters& counters() const noexcept { return grid_.counters(); }
  [[nodiscard]] std::uint64_t checkpoint_sequence() const noexcept {
    return grid_.checkpoint_sequence();
  }
  [[nodiscard]] std::size_t known_tiles() const noexcept { return grid_.known_tiles(); }
  [[nodiscard]] std::size_t resident_tiles() const noexcept { return grid_.resident_tiles(); }

 private:
  TileGrid<TravTileTraits> grid_;
  double min_variance_;
  std::uint64_t fused_ = 0;
  std::uint64_t dropped_unknown_ = 0;
};

}  // namespace terrastat
