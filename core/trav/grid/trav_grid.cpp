#include "core/trav/grid/trav_grid.hpp"

#include "core/trav/grid/trav_grid_detail.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace terrastat {
namespace {

TravConfig checked(const TravConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  return c;
}

constexpr std::array<CellIndex, 4> kSteps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

using trav_detail::index_of;
using trav_detail::neighbour_xy;

// Whether a neighbour reading `a` and one reading `b` compute the same (bit for bit).
bool same_for_neighbours(const CoarseCell& a, const CoarseCell& b) noexcept {
  if (!a.valid || !b.valid) {
    return a.valid == b.valid;
  }
  return std::bit_cast<std::uint64_t>(a.mean) == std::bit_cast<std::uint64_t>(b.mean) &&
         std::bit_cast<std::uint64_t>(a.sigma2) == std::bit_cast<std::uint64_t>(b.sigma2);
}

}  // namespace

TravGrid::TravGrid(const TerrainMap& map, const TravConfig& config)
    : config_(checked(config)),
      layer_(map.block_window().nx(), map.block_window().ny(), map.block_window().origin(),
             map.resolution() * map.config().block_cells),
      block_cells_(map.config().block_cells),
      coarse_(layer_.window().cell_count() + 1),
      dirty_(layer_.window().cell_count(), 0),
      dirty_list_(layer_.window().cell_count()),
      changed_list_(layer_.window().cell_count()),
      work_(1),
      row_buf_(12 * (static_cast<std::size_t>(layer_.window().nx()) + kChunk + 2), 0.0),
      fine_(config_.method == TravMethod::kFineStep ? std::make_unique<FineStepGrid>(map, config_)
                                                    : nullptr) {}

std::uint64_t TravGrid::bytes_for(const TerrainMapConfig& t) noexcept {
  // As the constructor: the map's block window sizes everything.
  const CellIndex b = TerrainMap::block_window_size(t);
  const std::int32_t nx = b.x;
  const std::int32_t ny = b.y;
  const auto n = static_cast<std::uint64_t>(nx) * static_cast<std::uint64_t>(ny);
  return TravLayer::bytes_for(nx, ny) + (n + 1) * sizeof(CoarseCell) + n * sizeof(std::uint8_t) +
         2 * n * sizeof(CellIndex) + sizeof(Work) +
         12 * (static_cast<std::uint64_t>(nx) + kChunk + 2) * sizeof(double);
}

bool TravGrid::matches(const TerrainMap& map) noexcept {
  const RingWindow& b = map.block_window();
  const RingWindow& w = layer_.window();
  if (b.nx() != w.nx() || b.ny() != w.ny() || map.config().block_cells != block_cells_) {
    ++mismatched_maps_;
    return false;
  }
  return true;
}

// Cells that scroll out are handed over and cleared; the cells next to them that stay lose
// a neighbour, so they are recomputed. The cells that scroll in were recycled by the terrain
// map too, so its change tracking reports them.
void TravGrid::follow(const RingWindow& blocks, TravSink* sink, TravUpdateStats& st) noexcept {
  RingWindow& w = layer_.mutable_window();
  const CellIndex o = blocks.origin();
  if (o == w.origin()) {
    return;
  }
  const RingWindow next(w.nx(), w.ny(), o);
  std::span<TravCell> cells = layer_.mutable_slots();
  st.cells_recycled += w.move_to(o, [&](CellIndex g, std::size_t slot) {
    if (sink != nullptr && cells[slot].known()) {
      sink->absorb(g, cells[slot]);
      ++st.cells_handed_over;
    }
    cells[slot] = TravCell{};
    coarse_[slot] = CoarseCell{};
    for (const CellIndex d : kSteps) {
      const CellIndex n{g.x + d.x, g.y + d.y};
      if (next.contains(n)) {
        mark(n);
      }
    }
  });
}

// The fine window's origin is the block window's times block_cells and both follow the same
// ring rule, so block slot (sx, sy) holds fine slots (sx, sy) * block_cells + (0..bc-1).
// Returns what the re-pooled cell changed for: nothing, itself only, or its neighbours too.
TravGrid::PoolChange TravGrid::pool_slot(const TerrainMap& map, CellIndex block_slot) noexcept {
  const std::size_t stride = static_cast<std::size_t>(map.window().nx());
  const std::size_t first = static_cast<std::size_t>(block_slot.y * block_cells_) * stride +
                            static_cast<std::size_t>(block_slot.x * block_cells_);
  CoarseCell& c = coarse_[index_of(layer_.window(), block_slot)];
  const CoarseCell now = pool_block(&map.slots()[first], stride, block_cells_, config_);
  const PoolChange change = !same_for_neighbours(c, now) ? PoolChange::kNeighbours
                            : c.returns != now.returns   ? PoolChange::kSelf
                                                         : PoolChange::kNone;
  c.mean = now.mean;  // field by field, as in pool_row
  c.sigma2 = now.sigma2;
  c.returns = now.returns;
  c.valid = now.valid;
  return change;
}

// By the ring rule alone, so it also holds for a cell of the window being scrolled to.
void TravGrid::mark(CellIndex block) noexcept {
  const RingWindow& w = layer_.window();
  mark_slot(CellIndex{floor_mod(block.x, w.nx()), floor_mod(block.y, w.ny())});
}

void TravGrid::mark_slot(CellIndex slot_xy) noexcept {
  const std::size_t s = index_of(layer_.window(), slot_xy);
  if (dirty_[s] == 0) {
    dirty_[s] = 1;
    dirty_list_[dirty_count_++] = slot_xy;
  }
}

void TravGrid::mark_with_neighbours(CellIndex slot_xy) noexcept {
  const RingWindow& w = layer_.window();
  mark_slot(slot_xy);
  for (const CellIndex n : neighbour_xy(w, slot_xy)) {
    if (n.x >= 0) {
      mark_slot(n);
    }
  }
}

// Stage 1 now; the probabilities when the batch is full (flush).
void TravGrid::compute_slot(CellIndex slot_xy) noexcept {
  const RingWindow& w = layer_.window();
  const std::size_t lanes_per_cell = config_.rule == NeighbourRule::kMaxProbability ? 4 : 1;
  if (lanes_used_ + lanes_per_cell > kStepBatch) {
    flush();
  }
  const std::size_t s = index_of(w, slot_xy);
  const std::array<CellIndex, 4> n = neighbour_xy(w, slot_xy);
  std::array<const CoarseCell*, 4> nbrs{};
  for (std::size_t k = 0; k < 4; ++k) {  // the sentinel (never valid) where there is none
    nbrs[k] = &coarse_[n[k].x >= 0 ? index_of(w, n[k]) : w.cell_count()];
  }
  Work& work = work_.front();
  Pending& p = work.pending[pending_count_];
  step_prepare(coarse_[s], nbrs, config_.rule, &work.batch.dz[lanes_used_],
               &work.batch.sigma2[lanes_used_], p.prep);
  if (p.prep.lanes == 0) {
    layer_.mutable_slots()[s] = p.prep.cell;
    return;
  }
  p.slot = static_cast<std::uint32_t>(s);
  p.first_lane = static_cast<std::uint8_t>(lanes_used_);
  lanes_used_ += p.prep.lanes;
  ++pending_count_;
}

void TravGrid::flush() noexcept {
  if (pending_count_ == 0) {
    return;
  }
  Work& work = work_.front();
  StepBatch& b = work.batch;
  step_probability_batch(b, config_.dz_max_m);
  std::span<TravCell> cells = layer_.mutable_slots();
  for (std::size_t k = 0; k < pending_count_; ++k) {
    const Pending& p = work.pending[k];
    step_finish(p.prep, &b.dz[p.first_lane], &b.sigma2[p.first_lane], &b.p_obstacle[p.first_lane],
                &b.p_flat[p.first_lane], cells[p.slot]);
  }
  pending_count_ = 0;
  lanes_used_ = 0;
}

TravUpdateStats TravGrid::update(TerrainMap& map, TravSink* sink) noexcept {
  TravUpdateStats st;
  if (!matches(map)) {
    return st;
  }
  if (fine_ != nullptr) {
    fine_->update(map, layer_, sink, st);
    return st;
  }
  follow(map.block_window(), sink, st);
  const RingWindow& w = layer_.window();
  const CellIndex o = w.origin();
  // Collect first, then pool with the fine cells of a later block already on their way
  // (they are rarely in cache: ingest has touched the whole map since).
  std::size_t changed = 0;
  map.drain_changed_blocks(
      [&](CellIndex block) { changed_list_[changed++] = w.slot_xy(block.x - o.x, block.y - o.y); });
  st.blocks_changed = changed;
  const std::size_t stride = static_cast<std::size_t>(map.window().nx());
  for (std::size_t k = 0; k < changed; ++k) {
    if (k + kPrefetch < changed) {
      const CellIndex a = changed_list_[k + kPrefetch];
      const CellStats* f = &map.slots()[static_cast<std::size_t>(a.y * block_cells_) * stride +
                                        static_cast<std::size_t>(a.x * block_cells_)];
      __builtin_prefetch(f);
      __builtin_prefetch(f + stride);
    }
    const CellIndex sxy = changed_list_[k];
    // Neighbours read only validity, mean and variance; the cell itself also its returns.
    const PoolChange change = pool_slot(map, sxy);
    if (change == PoolChange::kNeighbours) {
      mark_with_neighbours(sxy);
    } else if (change == PoolChange::kSelf) {
      mark_slot(sxy);
    }
  }
  const bool chunked = config_.rule == NeighbourRule::kMaxStep;
  const auto nx = static_cast<std::size_t>(w.nx());
  for (std::size_t k = 0; k < dirty_count_; ++k) {
    if (k + kPrefetch < dirty_count_) {  // the cell and the rows north and south of it
      const std::size_t s = index_of(w, dirty_list_[k + kPrefetch]);
      __builtin_prefetch(&coarse_[s]);
      __builtin_prefetch(&coarse_[s >= nx ? s - nx : s]);
      __builtin_prefetch(&coarse_[s + nx < w.cell_count() ? s + nx : s]);
    }
    dirty_[index_of(w, dirty_list_[k])] = 0;
    if (chunked) {
      gather(dirty_list_[k]);
    } else {
      compute_slot(dirty_list_[k]);
    }
  }
  run_chunk();
  flush();
  st.cells_computed = dirty_count_;
  dirty_count_ = 0;
  return st;
}

// Local row ly, in storage order within the row, so fine and coarse cells are read and
// written in memory order (the same pool_block as the incremental path; block slots map to
// fine slots as there).
void TravGrid::pool_row(const TerrainMap& map, std::int32_t ly) noexcept {
  const RingWindow& w = layer_.window();
  const auto bc = static_cast<std::size_t>(block_cells_);
  const auto stride = static_cast<std::size_t>(map.window().nx());
  const auto nx = static_cast<std::size_t>(w.nx());
  const CellIndex s0 = w.slot_xy(0, ly);
  const auto sy = static_cast<std::size_t>(s0.y);
  const CellStats* fine = &map.slots()[sy * bc * stride];
  CoarseCell* coarse = &coarse_[sy * nx];
  // The row buffer in local order: storage column sx is local column sx − s0.x (mod nx),
  // element + 1 for the pad.
  const std::size_t n = row_buf_.size() / 12;
  double* mean = &row_buf_[3 * static_cast<std::size_t>(ly % 3) * n];
  double* sigma2 = mean + n;
  double* valid = mean + 2 * n;
  // Element of storage column 0 (local column nx − s0.x, or 0 when the ring is unrotated).
  std::size_t e = (s0.x == 0 ? 0 : nx - static_cast<std::size_t>(s0.x)) + 1;
  for (std::size_t sx = 0; sx < nx; ++sx, e = e == nx ? 1 : e + 1) {
    const CoarseCell c = pool_block(fine + sx * bc, stride, block_cells_, config_);
    // Field by field: copying the returned struct whole reads back bytes just stored one
    // by one (returns, valid), a store-forwarding stall per block.
    coarse[sx].mean = c.mean;
    coarse[sx].sigma2 = c.sigma2;
    coarse[sx].returns = c.returns;
    coarse[sx].valid = c.valid;
    mean[e] = c.mean;
    sigma2[e] = c.sigma2;
    valid[e] = c.valid ? 1.0 : 0.0;
  }
}

TravUpdateStats TravGrid::recompute_all(const TerrainMap& map, TravSink* sink) noexcept {
  TravUpdateStats st;
  if (!matches(map)) {
    return st;
  }
  if (fine_ != nullptr) {
    fine_->recompute_all(map, layer_, sink, st);
    return st;
  }
  follow(map.block_window(), sink, st);
  const RingWindow& w = layer_.window();
  st.blocks_changed = w.cell_count();
  if (config_.rule == NeighbourRule::kMaxStep) {
    // Row by row, each pooled just before the row below it is computed, so the three rows a
    // row reads are still in cache.
    pool_row(map, 0);
    for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
      if (ly + 1 < w.ny()) {
        pool_row(map, ly + 1);
      }
      compute_row(ly);
    }
    if (work_.front().chunk.count != 0) {
      finish_chunk();
    }
  } else {
    for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
      pool_row(map, ly);
    }
    for (std::int32_t sy = 0; sy < w.ny(); ++sy) {
      for (std::int32_t sx = 0; sx < w.nx(); ++sx) {
        compute_slot(CellIndex{sx, sy});
      }
    }
    flush();
  }
  st.cells_computed = w.cell_count();
  for (std::size_t k = 0; k < dirty_count_; ++k) {
    dirty_[index_of(w, dirty_list_[k])] = 0;
  }
  dirty_count_ = 0;
  return st;
}

std::size_t TravGrid::handover_all(TravSink& sink) const noexcept {
  const RingWindow& w = layer_.window();
  const std::span<const TravCell> cells = layer_.slots();
  std::size_t n = 0;
  for (std::size_t s = 0; s < cells.size(); ++s) {
    if (cells[s].known()) {
      sink.absorb(w.cell_at_slot(s), cells[s]);
      ++n;
    }
  }
  return n;
}

}  // namespace terrastat
