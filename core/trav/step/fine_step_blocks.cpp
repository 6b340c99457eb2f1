#include "core/trav/step/fine_step_blocks.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "core/trav/step/face_edge.hpp"
#include "core/trav/step/fine_step_bounds.hpp"
#include "core/trav/step/fine_step_lanes.hpp"
#include "core/trav/step/rise_prior.hpp"

namespace terrastat {

using fine_bounds::OwnMax;
using fine_bounds::patch_bound;

void summarise_block(const RingWindow& fine, const FineDerived* derived, CellIndex block,
                     std::int32_t block_cells, FineBlock& b) noexcept {
  const std::int32_t bc = block_cells;
  b.first_slot = fine.slot(CellIndex{block.x * bc, block.y * bc});
  const auto nx = static_cast<std::size_t>(fine.nx());
  std::uint64_t returns = 0;
  double sw = 0.0;
  double swm = 0.0;
  double max_hi = 0.0;
  double max_var = 0.0;
  double min_lo = 0.0;
  std::uint32_t valid = 0;
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      // The block's cells are consecutive in each storage row (the header's precondition),
      // so no ring arithmetic per cell.
      const std::size_t s =
          b.first_slot + static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx;
      const FineDerived& d = derived[s];
      returns += d.returns;
      if (!d.valid) {
        continue;
      }
      sw += d.sw;
      swm += d.sw * d.mean;
      // The first valid cell sets each extreme; then the same comparisons fine_step.cpp
      // folds its own and patch cells with.
      const bool first = valid == 0;
      max_hi = first || d.hi > max_hi ? d.hi : max_hi;
      max_var = first || d.var > max_var ? d.var : max_var;
      min_lo = first || d.lo < min_lo ? d.lo : min_lo;
      // Only the first `valid` entries are read: the others keep whatever they held.
      b.hi[valid] = d.hi;
      b.lo[valid] = d.lo;
      b.var[valid] = d.var;
      b.slot[valid] = static_cast<std::uint32_t>(s);
      b.at[valid] = static_cast<std::uint8_t>(i + j * 3 * bc);
      ++valid;
    }
  }
  b.returns = returns;
  b.sw = sw;
  b.swm = swm;
  b.max_hi = max_hi;
  b.max_var = max_var;
  b.min_lo = min_lo;
  b.valid = valid;
}

namespace {

// A block of the patch: where it is (dx, dy ∈ −1..1 from the cell's own: its cell (0, 0)'s
// offset in the patch, (i + m) + (j + m)·side with m = bc) and the bound of every pair key
// its fine cells give.
struct PatchBlock {
  const FineBlock* summary;
  std::int32_t at0;
  double bound;
};

struct BestRise {
  double e = 0.0;  // rise of the deciding pair, m
  double v = 1.0;  // its variance, m²
};

// The cell's own valid fine cells (its block's, in scan order).
// The own cell's higher ends: its block's valid fine cells less the slivers of a
// neighbour's face (face_edge.hpp), with their tops and variances.
struct Own {
  const FineBlock* block = nullptr;
  std::uint32_t n = 0;
  std::array<std::int32_t, kFineBlockSlots> at{};  // offsets in the patch
  std::array<const FineDerived*, kFineBlockSlots> d{};
  std::array<double, kFineBlockSlots> hi{};
  std::array<double, kFineBlockSlots> var{};
};

// The pair with the largest key, the first of equal keys in the patch's scan order (patch
// cell, then own cell), as fine_step_cell decides it. Every pair of one patch cell, the
// seed (the best-bounded valid fine cell of the best-bounded block), is decided exactly
// first: its best key is one some pair reaches, L, and the winner's key is >= L. Then the
// blocks are visited block by block, not in scan order, so equal keys are ordered by the
// pair's scan position; a block, a fine cell or a pair whose bound is below the best key so
// far (>= L) cannot be the winner (a bound equal to it can still tie and come earlier, so
// it is looked at); a NaN bound never skips. The seed's pairs are not looked at again.
class PairSearch {
 public:
  PairSearch(const FineDerived* derived, const Own& own, std::int32_t bc,
             const TravConfig& c) noexcept
      : derived_(derived),
        own_(own),
        own_hi_(own.hi.data()),
        own_var_(own.var.data()),
        own_hi4_(fine_lanes::load4(own.hi.data())),
        own_var4_(fine_lanes::load4(own.var.data())),
        own_at4_{own.at[0], own.at[1], own.at[2], own.at[3]},
        bc2_(std::int64_t{bc} * bc),
        dz_(c.dz_max_m),
        floor_(c.min_sigma2_m2) {}

  BestRise run(const std::array<PatchBlock, 9>& blocks, std::uint32_t n, const OwnMax& own_max) {
    std::uint32_t seed_block = 0;
    for (std::uint32_t b = 1; b < n; ++b) {
      seed_block = blocks[b].bound > blocks[seed_block].bound ? b : seed_block;
    }
    seed(blocks[seed_block], own_max);
    for (std::uint32_t b = 0; b < n; ++b) {
      if (blocks[b].bound < best_key_) {
        continue;
      }
      visit(blocks[b], own_max);
    }
    return best_;
  }

 private:
  [[nodiscard]] double pair_v(std::uint32_t k, std::int32_t at,
                              const FineDerived& g) const noexcept {
    return own_.at[k] == at ? own_var_[k] : pair_variance(*own_.d[k], g, floor_);
  }

  // Every pair of the block's valid fine cell with the largest bound (the first of equal
  // ones), decided exactly.
  void seed(const PatchBlock& b, const OwnMax& own_max) noexcept {
    const FineBlock& s = *b.summary;
    const fine_lanes::v4d cb =
        fine_lanes::patch_bound4(own_max.hi, own_max.var, fine_lanes::load4(s.lo.data()),
                                 fine_lanes::load4(s.var.data()), dz_, floor_);
    std::uint32_t c = 0;
    double top = cb[0];
    for (std::uint32_t x = 1; x < s.valid; ++x) {
      c = cb[x] > top ? x : c;
      top = cb[x] > top ? cb[x] : top;
    }
    seed_at_ = b.at0 + s.at[c];
    const FineDerived& g = derived_[s.slot[c]];
    const double lo = s.lo[c];
    for (std::uint32_t k = 0; k < own_.n; ++k) {
      const double e = own_hi_[k] - lo;
      const double gap = e - dz_;
      const double v = pair_v(k, seed_at_, g);
      take(gap * std::fabs(gap) / v, e, v, seed_at_, k);
    }
  }

  // The block's fine cells whose bound reaches the best key so far, and of their pairs those
  // whose bound does, four bounds at a time (fine_step_lanes.hpp: the scalar bounds, lane by
  // lane); each candidate is checked again against the best key as it is then.
  void visit(const PatchBlock& b, const OwnMax& own_max) noexcept {
    const FineBlock& s = *b.summary;
    const fine_lanes::v4d lo4 = fine_lanes::load4(s.lo.data());
    const fine_lanes::v4d var4 = fine_lanes::load4(s.var.data());
    const fine_lanes::v4d cb =
        fine_lanes::patch_bound4(own_max.hi, own_max.var, lo4, var4, dz_, floor_);
    for (unsigned m = fine_lanes::bits4(!(cb < best_key_), s.valid); m != 0; m &= m - 1) {
      const auto c = static_cast<std::uint32_t>(__builtin_ctz(m));
      const std::int32_t at = b.at0 + s.at[c];
      if (at == seed_at_ || cb[c] < best_key_) {
        continue;
      }
      const double lo = s.lo[c];
      const fine_lanes::v4d pb =
          fine_lanes::pair_bound4(own_hi4_, own_var4_, own_at4_, lo, s.var[c], at, dz_, floor_);
      for (unsigned q = fine_lanes::bits4(!(pb < best_key_), own_.n); q != 0; q &= q - 1) {
        const auto k = static_cast<std::uint32_t>(__builtin_ctz(q));
        if (pb[k] < best_key_) {
          continue;
        }
        const double e = own_hi_[k] - lo;
        const double gap = e - dz_;
        const double v = pair_v(k, at, derived_[s.slot[c]]);
        take(gap * std::fabs(gap) / v, e, v, at, k);
      }
    }
  }

  void take(double key, double e, double v, std::int32_t at, std::uint32_t k) noexcept {
    const std::int64_t order = std::int64_t{at} * bc2_ + k;
    if (key > best_key_ || (found_ && key == best_key_ && order < best_order_)) {
      best_key_ = key;
      best_order_ = order;
      found_ = true;
      best_.e = e;
      best_.v = v;
    }
  }

  const FineDerived* derived_;
  const Own& own_;
  const double* own_hi_;
  const double* own_var_;
  fine_lanes::v4d own_hi4_;  // lanes past own_.n hold stale values, masked off
  fine_lanes::v4d own_var4_;
  fine_lanes::v4l own_at4_;
  std::int64_t bc2_;
  double dz_;
  double floor_;
  std::int32_t seed_at_ = -1;
  double best_key_ = -std::numeric_limits<double>::infinity();
  std::int64_t best_order_ = 0;
  bool found_ = false;
  BestRise best_;
};

// The patch: the 3 × 3 blocks in the window that hold data, in scan order, with their
// valid-cell count and lowest bottom.
// NOLINTNEXTLINE(cppcoreguidelines-pro-type-member-init): blocks, on purpose (below)
struct Patch {
  // Left uninitialised: only the first n are read, each written before.
  std::array<PatchBlock, 9> blocks;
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

}  // namespace

FineDecision fine_step_decide_blocks(const RingWindow& fine, const FineDerived* derived,
                                     const RingWindow& blocks, const FineBlock* summary,
                                     CellIndex block, std::int32_t block_cells,
                                     const TravConfig& config) noexcept {
  FineDecision d;
  TravCell& out = d.cell;
  const std::int32_t bc = block_cells;
  const FineBlock& mine = summary[blocks.slot(block)];
  out.returns = mine.returns > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(mine.returns);
  if (mine.valid == 0 || out.returns < config.min_returns) {
    return d;
  }
  out.mean_z_m = static_cast<float>(mine.swm / mine.sw);
  const OwnMax own_max{mine.max_hi, mine.max_var};
  Patch patch;
  patch_blocks(blocks, summary, block, bc, own_max, config, patch);
  out.neighbours = static_cast<std::uint8_t>(patch.cells > 255 ? 255 : patch.cells);
  if (patch.cells < config.min_patch_cells) {
    return d;
  }
  // The own block is the patch's middle one: its cell (0, 0) sits at (bc, bc). Its valid fine
  // cells that are higher ends: not a sliver of a neighbour's face (face_edge.hpp), as
  // fine_step.cpp's gather, in the summary's scan order.
  Own own;
  own.block = &mine;
  const std::int32_t side = 3 * bc;
  const std::int32_t mid = bc + bc * side;
  double top = 0.0;
  for (std::uint32_t k = 0; k < mine.valid; ++k) {
    const FineDerived& fd = derived[mine.slot[k]];
    const CellIndex f{block.x * bc + mine.at[k] % side, block.y * bc + mine.at[k] / side};
    if (fd.far_edges != 0 && sliver_of_neighbour(fine, derived, f, fd, config.dz_max_m)) {
      continue;
    }
    top = own.n == 0 || mine.hi[k] > top ? mine.hi[k] : top;
    own.at[own.n] = mid + mine.at[k];
    own.d[own.n] = &fd;
    own.hi[own.n] = mine.hi[k];
    own.var[own.n] = mine.var[k];
    ++own.n;
  }
  if (own.n == 0) {
    return d;  // every own fine cell a sliver of a neighbour's face: unknown, as fine_step_cell
  }
  // own_max (the summary's extremes) covers the slivers too: the bounds stay upper bounds,
  // only looser; the largest rise is taken over the higher ends, as fine_step_cell's.
  PairSearch search(derived, own, bc, config);
  const BestRise best = search.run(patch.blocks, patch.n, own_max);
  d.e = best.e;
  d.v = best.v;
  d.decided = true;
  out.dz_m = static_cast<float>(best.e);
  out.sigma2_m2 = static_cast<float>(best.v);
  // The largest rise, (max hi_f) − (min lo_g) rounded once (fine_step.cpp's largest_rise).
  const double e = top - patch.min_lo;
  out.obstacle_height_m = static_cast<float>(e > 0.0 ? e : 0.0);
  out.state = TravState::kKnown;
  return d;
}

void fine_step_finish(FineDecision& d, const TravConfig& config) noexcept {
  if (!d.decided) {
    return;
  }
  const StepTail p = rise_decision(d.e, d.v, config);  // as fine_step_cell: the prior
  d.cell.p_obstacle = static_cast<float>(p.p_obstacle);
  d.cell.p_flat = static_cast<float>(p.p_flat);
}

TravCell fine_step_cell_blocks(const RingWindow& fine, const FineDerived* derived,
                               const RingWindow& blocks, const FineBlock* summary, CellIndex block,
                               std::int32_t block_cells, const TravConfig& config) noexcept {
  FineDecision d =
      fine_step_decide_blocks(fine, derived, blocks, summary, block, block_cells, config);
  fine_step_finish(d, config);
  return d.cell;
}

}  // namespace terrastat
