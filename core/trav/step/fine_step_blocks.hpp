#pragma once
// The fine-step detector (fine_step.hpp) per traversability cell from per-block summaries,
// for the shipped geometry where the patch margin equals the block (fine_margin_cells ==
// block_cells): the patch is then exactly the 3 × 3 blocks around the cell's own, so the
// patch's valid-cell count, its lowest bottom (the largest rise) and a bound of every pair
// key of a block come from nine summaries, and only the fine cells of the blocks whose
// bound can still decide are read. Bit for bit fine_step_cell (test/trav
// fine_step_pairs_test.cpp against the loop over every pair; docs/traversability.md, "Pairs
// that cannot decide are skipped").
//
// A summary is a pure function of its block's derived fine cells: it is rewritten whenever
// they are (FineStepGrid::derive_block, recompute_all). No allocation, no exception, no
// blocking; every loop is bounded by block_cells² (own cells) and 9·block_cells² (patch).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/terrain/ring_window.hpp"
#include "core/trav/grid/trav_cell.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/step/fine_step.hpp"

namespace terrastat {

// The largest block (block_cells) the per-block path takes: its valid fine cells are
// copied into the summary (below), a fixed 2 × 2. Larger blocks take the per-cell patch walk.
inline constexpr std::int32_t kFineBlockMaxCells = 2;
inline constexpr std::size_t kFineBlockSlots =
    static_cast<std::size_t>(kFineBlockMaxCells) * kFineBlockMaxCells;

// What the cells around a block need of it: its own sums (in the block's scan order, j then
// i, so they add exactly as fine_step_cell adds them), the extremes over its valid fine
// cells (unused when valid == 0), and those cells themselves, in scan order: the pair
// search reads them as short contiguous arrays, not through the 72-byte derived cells and
// their validity.
struct FineBlock {
  std::uint64_t returns = 0;   // returns in the block's fine cells (valid or not)
  double sw = 0.0;             // Σ S_w over the valid fine cells
  double swm = 0.0;            // Σ S_w·m
  double max_hi = 0.0;         // the highest top, m
  double max_var = 0.0;        // the largest variance of the mean, m²
  double min_lo = 0.0;         // the lowest bottom, m
  std::uint32_t valid = 0;     // fine cells with data
  std::size_t first_slot = 0;  // the fine storage slot of its cell (0, 0)
  // The first `valid` entries: each valid fine cell's top, bottom and variance (as in its
  // FineDerived), its offset in the 3·bc-wide patch of the block's own cell, i + j·3·bc,
  // and its fine storage slot.
  std::array<double, kFineBlockSlots> hi{};
  std::array<double, kFineBlockSlots> lo{};
  std::array<double, kFineBlockSlots> var{};
  std::array<std::uint32_t, kFineBlockSlots> slot{};
  std::array<std::uint8_t, kFineBlockSlots> at{};
};

// The summary of `block` (global block index) from the derived fine cells, into `out`.
// Preconditions: block_cells <= kFineBlockMaxCells; (the terrain map's block rule) the block's
// block_cells² fine cells are all in `fine`, and each of its rows is block_cells consecutive
// storage slots (the window's size and origin are multiples of block_cells, so a block never
// straddles the ring's wrap).
void summarise_block(const RingWindow& fine, const FineDerived* derived, CellIndex block,
                     std::int32_t block_cells, FineBlock& out) noexcept;

// fine_step_cell for config.fine_margin_cells == block_cells <= kFineBlockMaxCells:
// `fine` is the terrain map's fine window (`derived` is indexed by its slots; the sliver rule
// of face_edge.hpp looks at the own cells' neighbours through it), `blocks` its block window
// (blocks outside it hold no data) and `summary` its per-slot summaries, each current with
// `derived`.
TravCell fine_step_cell_blocks(const RingWindow& fine, const FineDerived* derived,
                               const RingWindow& blocks, const FineBlock* summary, CellIndex block,
                               std::int32_t block_cells, const TravConfig& config) noexcept;

// fine_step_cell_blocks in two steps, for a caller that keeps the deciding rise of a slot's
// previous computation (FineStepGrid: a cell recomputed because a neighbour block changed
// often decides on the same pair, and the posterior is a fifth of the cell's cost): decide
// gives the cell without P(O) and P(T) and the deciding rise (e, v) they come from; finish
// sets them from rise_decision(e, v). decide + finish == fine_step_cell_blocks bit for bit.
struct FineDecision {
  TravCell cell;         // P(O), P(T) not yet set unless !decided
  double e = 0.0;        // the deciding rise, m
  double v = 1.0;        // its variance, m²
  bool decided = false;  // false: the cell is unknown and complete as it is
};
FineDecision fine_step_decide_blocks(const RingWindow& fine, const FineDerived* derived,
                                     const RingWindow& blocks, const FineBlock* summary,
                                     CellIndex block, std::int32_t block_cells,
                                     const TravConfig& config) noexcept;
void fine_step_finish(FineDecision& d, const TravConfig& config) noexcept;

}  // namespace terrastat
