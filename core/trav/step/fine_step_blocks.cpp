#include "core/trav/step/fine_step_blocks.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "core/trav/step/face_edge.hpp"
#include "core/trav/step/fine_step_bounds.hpp"
#include "core/trav/step/rise_prior.hpp"

namespace terrastat {
namespace {

// The storage slot of a block's fine cell (i, j): its cells are consecutive in each storage
// row (the header's precondition), so no ring arithmetic per cell.
std::size_t cell_slot(const FineBlock& b, std::int32_t i, std::int32_t j, std::size_t nx) noexcept {
  return b.first_slot + static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx;
}

}  // namespace

using fine_bounds::OwnMax;
using fine_bounds::pair_bound;
using fine_bounds::patch_bound;

FineBlock summarise_block(const RingWindow& fine, const FineDerived* derived, CellIndex block,
                          std::int32_t block_cells) noexcept {
  FineBlock b;
  const std::int32_t bc = block_cells;
  b.first_slot = fine.slot(CellIndex{block.x * bc, block.y * bc});
  const auto nx = static_cast<std::size_t>(fine.nx());
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      const FineDerived& d = derived[cell_slot(b, i, j, nx)];
      b.returns += d.returns;
      if (!d.valid) {
        continue;
      }
      b.sw += d.sw;
      b.swm += d.sw * d.mean;
      // The first valid cell sets each extreme; then the same comparisons fine_step.cpp
      // folds its own and patch cells with.
      const bool first = b.valid == 0;
      b.max_hi = first || d.hi > b.max_hi ? d.hi : b.max_hi;
      b.max_var = first || d.var > b.max_var ? d.var : b.max_var;
      b.min_lo = first || d.lo < b.min_lo ? d.lo : b.min_lo;
      ++b.valid;
    }
  }
  return b;
}

namespace {

// A block of the patch: where it is (dx, dy ∈ −1..1 from the cell's own) and the bound of
// every pair key its fine cells give.
struct PatchBlock {
  const FineBlock* summary = nullptr;
  std::int32_t at0 = 0;  // that cell's offset in the patch, (i + m) + (j + m)·side
  double bound = 0.0;
};

struct BestRise {
  double e = 0.0;  // rise of the deciding pair, m
  double v = 1.0;  // its variance, m²
};

// The pair with the largest key, the first of equal keys in the patch's scan order (patch
// cell, then own cell), as fine_step_cell decides it. The blocks are visited block by
// block, not in scan order, so equal keys are ordered by the pair's scan position. First a
// key some pair reaches, L: the best exact key of the own cells against the best-bounded
// fine cell of the best-bounded block. The winner's key is ≥ L, so a block, a fine cell or
// a pair whose bound is < L cannot be it, nor one whose bound is < the best key so far (a
// bound equal to it can still tie and come earlier, so it is looked at); a NaN bound never
// skips.
class PairSearch {
 public:
  PairSearch(const RingWindow& fine, const FineDerived* derived, const FineScratch& s,
             std::uint32_t own, std::int32_t bc, std::int32_t side, const TravConfig& c) noexcept
      : nx_(static_cast<std::size_t>(fine.nx())),
        derived_(derived),
        s_(s),
        own_(own),
        bc_(bc),
        side_(side),
        dz_(c.dz_max_m),
        floor_(c.min_sigma2_m2) {}

  BestRise run(const std::array<PatchBlock, 9>& blocks, std::uint32_t n, const OwnMax& own_max) {
    std::uint32_t seed_block = 0;
    for (std::uint32_t b = 1; b < n; ++b) {
      seed_block = blocks[b].bound > blocks[seed_block].bound ? b : seed_block;
    }
    seed(blocks[seed_block], own_max);
    for (std::uint32_t b = 0; b < n; ++b) {
      if (blocks[b].bound < reached_) {
        continue;
      }
      visit(blocks[b], own_max);
    }
    return best_;
  }

 private:
  [[nodiscard]] const FineDerived& cell(const PatchBlock& b, std::int32_t i,
                                        std::int32_t j) const noexcept {
    return derived_[cell_slot(*b.summary, i, j, nx_)];
  }

  [[nodiscard]] double pair_v(std::uint32_t k, std::int32_t at,
                              const FineDerived& g) const noexcept {
    return s_.own_at[k] == at ? s_.own_var[k] : pair_variance(*s_.own_d[k], g, floor_);
  }

  // L from the block's valid fine cell with the largest bound (the first of equal ones).
  void seed(const PatchBlock& b, const OwnMax& own_max) noexcept {
    double top = 0.0;
    for (std::int32_t j = 0; j < bc_; ++j) {
      for (std::int32_t i = 0; i < bc_; ++i) {
        const FineDerived& g = cell(b, i, j);
        if (!g.valid) {
          continue;
        }
        const double pb = patch_bound(own_max, g.lo, g.var, dz_, floor_);
        if (seed_d_ == nullptr || pb > top) {
          top = pb;
          seed_d_ = &g;
          seed_at_ = b.at0 + i + j * side_;
        }
      }
    }
    for (std::uint32_t k = 0; k < own_; ++k) {
      const double gap = (s_.own_hi[k] - seed_d_->lo) - dz_;
      s_.seed_v[k] = pair_v(k, seed_at_, *seed_d_);  // reused when the pass reaches the seed
      const double key = gap * std::fabs(gap) / s_.seed_v[k];
      reached_ = key > reached_ ? key : reached_;
    }
  }

  void visit(const PatchBlock& b, const OwnMax& own_max) noexcept {
    for (std::int32_t j = 0; j < bc_; ++j) {
      for (std::int32_t i = 0; i < bc_; ++i) {
        const FineDerived& g = cell(b, i, j);
        if (!g.valid || patch_bound(own_max, g.lo, g.var, dz_, floor_) < reached_) {
          continue;
        }
        const std::int32_t at = b.at0 + i + j * side_;
        for (std::uint32_t k = 0; k < own_; ++k) {
          pair(g, at, k);
        }
      }
    }
  }

  void pair(const FineDerived& g, std::int32_t at, std::uint32_t k) noexcept {
    const double e = s_.own_hi[k] - g.lo;
    const double gap = e - dz_;
    const double pb = pair_bound(gap, s_.own_var[k], s_.own_at[k] == at, g.var, floor_);
    if (pb < reached_ || pb < best_key_) {
      return;
    }
    const std::int64_t order = std::int64_t{at} * (std::int64_t{bc_} * bc_) + k;
    const double v = &g == seed_d_ ? s_.seed_v[k] : pair_v(k, at, g);
    const double key = gap * std::fabs(gap) / v;
    if (key > best_key_ || (found_ && key == best_key_ && order < best_order_)) {
      best_key_ = key;
      best_order_ = order;
      found_ = true;
      best_.e = e;
      best_.v = v;
    }
  }

  std::size_t nx_;  // the fine window's storage row length
  const FineDerived* derived_;
  const FineScratch& s_;
  std::uint32_t own_;
  std::int32_t bc_;
  std::int32_t side_;
  double dz_;
  double floor_;
  const FineDerived* seed_d_ = nullptr;
  std::int32_t seed_at_ = 0;
  double reached_ = -std::numeric_limits<double>::infinity();
  double best_key_ = -std::numeric_limits<double>::infinity();
  std::int64_t best_order_ = 0;
  bool found_ = false;
  BestRise best_;
};

// The patch: the 3 × 3 blocks in the window that hold data, in scan order, with their
// valid-cell count and lowest bottom.
struct Patch {
  std::array<PatchBlock, 9> blocks{};
  std::uint32_t n = 0;
  std::uint32_t cells = 0;
  double min_lo = 0.0;
};

// The storage index (column or row) of the blocks at offsets −1, 0, +1 along one axis from
// local index l (its storage index s), −1 where the block is outside the window: one wrap
// per axis instead of one per block.
std::array<std::int32_t, 3> axis_slots(std::int32_t l, std::int32_t s, std::int32_t n) noexcept {
  return {l > 0 ? (s > 0 ? s - 1 : n - 1) : -1, s, l + 1 < n ? (s + 1 < n ? s + 1 : 0) : -1};
}

void patch_blocks(const RingWindow& blocks, const FineBlock* summary, CellIndex block,
                  std::int32_t bc, const OwnMax& own_max, const TravConfig& config,
                  Patch& p) noexcept {
  const std::int32_t side = 3 * bc;
  const CellIndex l{block.x - blocks.origin().x, block.y - blocks.origin().y};
  const CellIndex s0 = blocks.slot_xy(l.x, l.y);
  const std::array<std::int32_t, 3> cols = axis_slots(l.x, s0.x, blocks.nx());
  const std::array<std::int32_t, 3> rows = axis_slots(l.y, s0.y, blocks.ny());
  for (std::size_t dy = 0; dy < 3; ++dy) {
    for (std::size_t dx = 0; dx < 3; ++dx) {
      if (rows[dy] < 0 || cols[dx] < 0) {
        continue;
      }
      const FineBlock& s = summary[blocks.slot_of_xy(CellIndex{cols[dx], rows[dy]})];
      if (s.valid == 0) {
        continue;
      }
      p.min_lo = p.cells == 0 || s.min_lo < p.min_lo ? s.min_lo : p.min_lo;
      p.cells += s.valid;
      p.blocks[p.n++] = PatchBlock{
          &s, static_cast<std::int32_t>(dx) * bc + static_cast<std::int32_t>(dy) * bc * side,
          patch_bound(own_max, s.min_lo, s.max_var, config.dz_max_m, config.min_sigma2_m2)};
    }
  }
}

// The own block's valid fine cells that are higher ends (not a sliver of a neighbour's face,
// face_edge.hpp), in scan order, into the scratch's own arrays.
std::uint32_t own_cells(const RingWindow& fine, const FineDerived* derived, const FineBlock& mine,
                        CellIndex block, std::int32_t bc, double dz_max,
                        const FineScratch& scratch) noexcept {
  const std::int32_t side = 3 * bc;
  const auto nx = static_cast<std::size_t>(fine.nx());
  std::uint32_t own = 0;
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      const FineDerived& d = derived[cell_slot(mine, i, j, nx)];
      const CellIndex f{block.x * bc + i, block.y * bc + j};
      if (!d.valid) {
        continue;
      }
      if (sliver_of_neighbour(fine, derived, f, d, dz_max)) {
        continue;  // as fine_step.cpp's gather
      }
      scratch.own_hi[own] = d.hi;
      scratch.own_var[own] = d.var;
      scratch.own_at[own] = (i + bc) + (j + bc) * side;
      scratch.own_d[own] = &d;
      ++own;
    }
  }
  return own;
}

}  // namespace

TravCell fine_step_cell_blocks(const RingWindow& fine, const FineDerived* derived,
                               const RingWindow& blocks, const FineBlock* summary, CellIndex block,
                               std::int32_t block_cells, const TravConfig& config,
                               const FineScratch& scratch) noexcept {
  TravCell out;
  const std::int32_t bc = block_cells;
  const FineBlock& mine = summary[blocks.slot(block)];
  out.returns = mine.returns > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(mine.returns);
  if (mine.valid == 0 || out.returns < config.min_returns) {
    return out;
  }
  out.mean_z_m = static_cast<float>(mine.swm / mine.sw);
  const OwnMax own_max{mine.max_hi, mine.max_var};
  Patch patch;
  patch_blocks(blocks, summary, block, bc, own_max, config, patch);
  out.neighbours = static_cast<std::uint8_t>(patch.cells > 255 ? 255 : patch.cells);
  if (patch.cells < config.min_patch_cells) {
    return out;
  }
  const std::uint32_t own = own_cells(fine, derived, mine, block, bc, config.dz_max_m, scratch);
  if (own == 0) {
    return out;  // every own fine cell a sliver of a neighbour's face: unknown, as fine_step_cell
  }
  // The summary's extremes cover the slivers too: the bounds stay upper bounds (only looser);
  // the largest rise is taken over the own cells that are higher ends, as fine_step_cell's.
  double top = scratch.own_hi[0];
  for (std::uint32_t k = 1; k < own; ++k) {
    top = scratch.own_hi[k] > top ? scratch.own_hi[k] : top;
  }
  PairSearch search(fine, derived, scratch, own, bc, 3 * bc, config);
  const BestRise best = search.run(patch.blocks, patch.n, own_max);
  const StepTail p = rise_decision(best.e, best.v, config);  // as fine_step_cell: the prior
  out.p_obstacle = static_cast<float>(p.p_obstacle);
  out.p_flat = static_cast<float>(p.p_flat);
  out.dz_m = static_cast<float>(best.e);
  out.sigma2_m2 = static_cast<float>(best.v);
  // The largest rise, (max hi_f) − (min lo_g) rounded once (fine_step.cpp's largest_rise).
  const double e = top - patch.min_lo;
  out.obstacle_height_m = static_cast<float>(e > 0.0 ? e : 0.0);
  out.state = TravState::kKnown;
  return out;
}

}  // namespace terrastat
