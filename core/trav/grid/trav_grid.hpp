#pragma once
// The local traversability grid (paper §3.4; docs/traversability.md): one cell per
// terrain-map block (0.4 m over 0.2 m by default), the exact moment pool of the block's fine cells,
// on its own ring window that follows the terrain map's block_window(). update() recomputes only
// the cells whose blocks changed and their four neighbours; recompute_all() redoes every cell
// through the same per-cell code, so the two agree bit for bit. Storage is allocated in the
// constructor; neither update allocates, throws or blocks. The method (TravConfig::method)
// is fixed at construction: kPaper runs the code below, kFineStep (the default) hands both
// updates to a FineStepGrid on the same layer and ring rule.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/grid/trav_sink.hpp"
#include "core/trav/grid/trav_update_stats.hpp"
#include "core/trav/step/fine_step_grid.hpp"
#include "core/trav/step/step_batch.hpp"
#include "core/trav/step/step_chunk.hpp"
#include "core/trav/step/step_hazard.hpp"

namespace terrastat {

// Thread safety: none inside. update() and recompute_all() run on the thread that owns the
// TerrainMap it reads (the map or trav task, never both); readers use that thread or a copy.
class TravGrid {
 public:
  // Sized from the map's block window. Throws std::invalid_argument (initialisation only)
  // when check_config fails.
  TravGrid(const TerrainMap& map, const TravConfig& config);
  // Bytes the constructor allocates for a map of `terrain`, not counting the object nor its
  // FineStepGrid (kFineStep: FineStepGrid::bytes_for): the memory report
  // (tools/terrastat/memory_check.hpp), held to the allocator's count by
  // test/cli/memory_check_test.cpp. Kept beside the members it counts so the two change together.
  static std::uint64_t bytes_for(const TerrainMapConfig& terrain) noexcept;

  // Incremental: drains the map's changed blocks. Only one consumer may drain a map.
  TravUpdateStats update(TerrainMap& map, TravSink* sink) noexcept;
  // Every cell from scratch; leaves the map's change tracking alone.
  TravUpdateStats recompute_all(const TerrainMap& map, TravSink* sink) noexcept;
  // Hands every known cell to the sink (shutdown, or before saving the global map).
  std::size_t handover_all(TravSink& sink) const noexcept;

  [[nodiscard]] const TravLayer& layer() const noexcept { return layer_; }
  [[nodiscard]] const TravConfig& config() const noexcept { return config_; }
  // Updates refused because the map is not the one this grid was sized for.
  [[nodiscard]] std::uint64_t mismatched_maps() const noexcept { return mismatched_maps_; }

 private:
  // kMaxProbability: a cell waiting for the kernel, its slot, stage-1 result and first lane.
  struct Pending {
    std::uint32_t slot = 0;
    std::uint8_t first_lane = 0;
    StepPrep prep;
  };

  bool matches(const TerrainMap& map) noexcept;
  void follow(const RingWindow& blocks, TravSink* sink, TravUpdateStats& st) noexcept;
  enum class PoolChange : std::uint8_t { kNone, kSelf, kNeighbours };
  PoolChange pool_slot(const TerrainMap& map, CellIndex block_slot) noexcept;
  void mark(CellIndex block) noexcept;
  void mark_slot(CellIndex slot_xy) noexcept;
  void mark_with_neighbours(CellIndex slot_xy) noexcept;
  void compute_slot(CellIndex slot_xy) noexcept;
  void flush() noexcept;
  // kMaxStep, both updates: cells go through chunk_ (trav_grid_chunk.cpp).
  void gather(CellIndex slot_xy) noexcept;
  void run_chunk() noexcept;
  void finish_chunk() noexcept;
  [[nodiscard]] CoarseRow row_view(std::size_t r) const noexcept;
  void pool_row(const TerrainMap& map, std::int32_t ly) noexcept;
  void compute_row(std::int32_t ly) noexcept;

  TravConfig config_;
  TravLayer layer_;
  std::int32_t block_cells_;
  std::vector<CoarseCell> coarse_;             // per slot, plus one never-valid cell at the end
  std::vector<std::uint8_t> dirty_;            // per slot: already in dirty_list_
  std::vector<CellIndex> dirty_list_;          // slot coordinates; capacity: every slot once
  std::vector<CellIndex> changed_list_;        // blocks drained from the map, slot coordinates
  static constexpr std::size_t kPrefetch = 8;  // entries ahead
  std::size_t dirty_count_ = 0;
  std::uint64_t mismatched_maps_ = 0;
  // The cells in flight (21 KB): allocated once in the constructor rather than held in the
  // object, so a TravGrid stays small enough for any thread's stack. Nothing allocates per
  // update.
  struct Work {
    StepBatch batch;  // kMaxProbability
    std::array<Pending, kStepBatch> pending;
    CellChunk chunk;  // kMaxStep
  };
  std::vector<Work> work_;  // exactly one
  std::size_t pending_count_ = 0;
  std::size_t lanes_used_ = 0;
  // The full update's rows in local order, padded (CoarseRow): three rolling rows and one
  // never-valid row, each mean, sigma2 and valid of nx + kChunk + 2 elements.
  std::vector<double> row_buf_;
  std::unique_ptr<FineStepGrid> fine_;  // kFineStep only; allocated in the constructor
};

}  // namespace terrastat
