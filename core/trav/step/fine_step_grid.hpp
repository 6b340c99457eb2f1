#pragma once
// The fine-grid step detector (fine_step.hpp) over the whole local grid: the derived fine
// cells on the terrain map's fine ring rule, and the traversability cells on its block
// rule. A cell reads the fine cells of its own block and the margin around it (at most one
// block away), so a changed block re-derives its fine cells and marks itself and its eight
// neighbours; a cell that scrolls out marks the eight around it. update() recomputes only
// marked cells, recompute_all() every cell, through the same fine_step_cell: the two agree
// bit for bit. With the shipped margin (fine_margin_cells == block_cells) each cell is
// computed from per-block summaries (fine_step_blocks.hpp), rewritten with their blocks'
// fine cells; otherwise from its gathered patch (fine_step_cell). Storage is allocated in the
// constructor; neither update allocates, throws or blocks. TravGrid owns one when its method is
// kFineStep.
#include <cstdint>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/grid/trav_sink.hpp"
#include "core/trav/grid/trav_update_stats.hpp"
#include "core/trav/step/fine_step.hpp"
#include "core/trav/step/fine_step_blocks.hpp"
#include "core/trav/step/window_bits.hpp"

namespace terrastat {

class FineStepGrid {
 public:
  // Throws std::invalid_argument (initialisation only) when the margin exceeds a block.
  FineStepGrid(const TerrainMap& map, const TravConfig& config);
  // Bytes `std::make_unique<FineStepGrid>(map, config)` allocates, the object included
  // (TravGrid holds it so), for a map of `terrain` that check_config accepts: the memory report
  // (tools/terrastat/memory_check.hpp), held to the allocator's count by
  // test/cli/memory_check_test.cpp. Kept beside the members it counts so the two change together.
  static std::uint64_t bytes_for(const TerrainMapConfig& terrain,
                                 const TravConfig& config) noexcept;

  // Incremental: drains the map's changed blocks (only one consumer may drain a map).
  void update(TerrainMap& map, TravLayer& layer, TravSink* sink, TravUpdateStats& st) noexcept;
  // Every fine cell re-derived, every cell recomputed; the map's change tracking untouched.
  void recompute_all(const TerrainMap& map, TravLayer& layer, TravSink* sink,
                     TravUpdateStats& st) noexcept;
  // Cells whose P(O) and P(T) update() took from the slot's previous cell (same deciding
  // rise, bit for bit) instead of evaluating the posterior again.
  [[nodiscard]] std::uint64_t rises_reused() const noexcept { return rises_reused_; }

 private:
  void follow(const RingWindow& blocks, TravLayer& layer, TravSink* sink,
              TravUpdateStats& st) noexcept;
  void derive_block(const TerrainMap& map, CellIndex block) noexcept;
  // One fine slot: derive_fine and, with claim_edge_faces, the far edges it is a sliver
  // along (face_edge.hpp).
  void derive_one(const TerrainMap& map, std::size_t slot) noexcept;
  void mark_one(const RingWindow& w, CellIndex block) noexcept;
  [[nodiscard]] TravCell cell(const TerrainMap& map, CellIndex block,
                              const FineScratch& scratch) const noexcept;
  // cell() for update(): on the per-block path, P(O) and P(T) are taken from the slot's
  // current cell `prev` when the deciding rise is the one (bit for bit) they came from.
  [[nodiscard]] TravCell cell_reusing(const TerrainMap& map, CellIndex block, std::size_t slot,
                                      const TravCell& prev, const FineScratch& scratch) noexcept;

  TravConfig config_;
  std::int32_t block_cells_;
  std::vector<FineDerived> derived_;  // per fine slot (the terrain map's)
  bool by_blocks_;                    // fine_margin_cells == block_cells <= kFineBlockMaxCells
  std::vector<FineBlock> summary_;    // per block slot (the map's block window), by_blocks_
  // Local to the layer's window (the map's block window after follow()): the blocks the
  // map reported changed, and the cells to recompute (the changed blocks dilated by one
  // cell, and the scroll border).
  WindowBits changed_;
  WindowBits dirty_;
  // Per layer slot, by_blocks_: the deciding rise of the cell the slot holds, when update()
  // wrote it (ok); cleared when the slot is written otherwise (recycled, recompute_all).
  struct RiseMemo {
    std::uint64_t e_bits = 0;
    std::uint64_t v_bits = 0;
    bool ok = false;
  };
  std::vector<RiseMemo> rise_;
  std::uint64_t rises_reused_ = 0;
  // fine_step_cell's working storage, viewed through scratch() (spans made per update, so a
  // moved or copied grid never points into another's vectors).
  [[nodiscard]] FineScratch scratch() noexcept;
  std::vector<double> own_hi_, own_var_, patch_lo_, patch_var_, bound_, seed_v_;
  std::vector<std::int32_t> own_at_, patch_at_;
  std::vector<const FineDerived*> own_d_, patch_d_;
};

}  // namespace terrastat
