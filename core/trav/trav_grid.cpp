#include "core/trav/trav_grid.hpp"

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

std::size_t index_of(const RingWindow& w, CellIndex sxy) noexcept { return w.slot_of_xy(sxy); }

// Slot coordinates of the four neighbours (east, west, north, south) of the cell stored at
// slot coordinates sxy; x = -1 where the neighbour is outside the window. Window edges in
// slot terms: the origin's slot column/row is the west/south edge, the one before it (mod n)
// the east/north edge, so no division is needed.
std::array<CellIndex, 4> neighbour_xy(const RingWindow& w, CellIndex sxy) noexcept {
  const CellIndex o = w.slot_xy(0, 0);
  const std::int32_t nx = w.nx();
  const std::int32_t ny = w.ny();
  const std::int32_t last_x = o.x == 0 ? nx - 1 : o.x - 1;
  const std::int32_t last_y = o.y == 0 ? ny - 1 : o.y - 1;
  const std::int32_t east = sxy.x + 1 == nx ? 0 : sxy.x + 1;
  const std::int32_t west = sxy.x == 0 ? nx - 1 : sxy.x - 1;
  const std::int32_t north = sxy.y + 1 == ny ? 0 : sxy.y + 1;
  const std::int32_t south = sxy.y == 0 ? ny - 1 : sxy.y - 1;
  return {CellIndex{sxy.x != last_x ? east : -1, sxy.y}, CellIndex{sxy.x != o.x ? west : -1, sxy.y},
          CellIndex{sxy.y != last_y ? sxy.x : -1, north},
          CellIndex{sxy.y != o.y ? sxy.x : -1, south}};
}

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
      dirty_list_(layer_.window().cell_count()) {}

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
// Returns whether the pooled cell changed in a way its neighbours can see.
bool TravGrid::pool_slot(const TerrainMap& map, CellIndex block_slot) noexcept {
  const std::size_t stride = static_cast<std::size_t>(map.window().nx());
  const std::size_t first = static_cast<std::size_t>(block_slot.y * block_cells_) * stride +
                            static_cast<std::size_t>(block_slot.x * block_cells_);
  CoarseCell& c = coarse_[index_of(layer_.window(), block_slot)];
  const CoarseCell before = c;
  c = pool_block(&map.slots()[first], stride, block_cells_, config_);
  return !same_for_neighbours(before, c) || before.returns != c.returns;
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
  Pending& p = pending_[pending_count_];
  p.prep = step_prepare(coarse_[s], nbrs, config_.rule, &batch_.dz[lanes_used_],
                        &batch_.sigma2[lanes_used_]);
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
  step_probability_batch(batch_, config_.dz_max_m);
  std::span<TravCell> cells = layer_.mutable_slots();
  for (std::size_t k = 0; k < pending_count_; ++k) {
    const Pending& p = pending_[k];
    cells[p.slot] = step_finish(p.prep, &batch_.dz[p.first_lane], &batch_.sigma2[p.first_lane],
                                &batch_.p_obstacle[p.first_lane], &batch_.p_flat[p.first_lane]);
  }
  pending_count_ = 0;
  lanes_used_ = 0;
}

namespace {

// Cells first .. first + count - 1 of a local row (all inside the window) into SoA arrays.
void copy_run(const CoarseCell* row, std::int32_t slot_x, std::int32_t nx, std::int32_t count,
              double* mean, double* sigma2, double* valid) noexcept {
  for (std::int32_t i = 0; i < count; ++i) {
    const CoarseCell& c = row[slot_x];
    const auto e = static_cast<std::size_t>(i);
    mean[e] = c.mean;
    sigma2[e] = c.sigma2;
    valid[e] = c.valid ? 1.0 : 0.0;
    slot_x = slot_x + 1 == nx ? 0 : slot_x + 1;
  }
}

void clear_run(std::size_t from, std::size_t to, double* valid) noexcept {
  for (std::size_t e = from; e < to; ++e) {
    valid[e] = 0.0;
  }
}

}  // namespace

// Copies cells lx0 - 1 .. lx0 + len of local row ly (the chunk and its west and east
// neighbours) and cells lx0 .. lx0 + len - 1 of the rows north and south into the chunk's
// arrays; cells outside the window and lanes past the chunk are marked without data.
void TravGrid::load_chunk(std::int32_t ly, std::int32_t lx0, std::int32_t len) noexcept {
  const RingWindow& w = layer_.window();
  const std::int32_t nx = w.nx();
  const auto row = [&](std::int32_t y) {
    return &coarse_[static_cast<std::size_t>(w.slot_xy(0, y).y) * static_cast<std::size_t>(nx)];
  };
  RowChunk& k = chunk_;
  const auto n = static_cast<std::size_t>(len);
  // Centre row: element e is cell lx0 + e - 1.
  const std::int32_t first = lx0 > 0 ? lx0 - 1 : 0;
  const std::int32_t last = lx0 + len < nx ? lx0 + len : nx - 1;  // inclusive
  const auto e0 = static_cast<std::size_t>(first - lx0 + 1);
  k.valid[0] = 0.0;
  copy_run(row(ly), w.slot_xy(first, ly).x, nx, last - first + 1, &k.mean[e0], &k.sigma2[e0],
           &k.valid[e0]);
  clear_run(static_cast<std::size_t>(last - lx0 + 2), kRowChunk + 2, k.valid.data());
  // North and south rows, or nothing at the window's edge.
  const bool has_north = ly + 1 < w.ny();
  const bool has_south = ly > 0;
  if (has_north) {
    copy_run(row(ly + 1), w.slot_xy(lx0, ly + 1).x, nx, len, k.north_mean.data(),
             k.north_sigma2.data(), k.north_valid.data());
  }
  clear_run(has_north ? n : 0, kRowChunk, k.north_valid.data());
  if (has_south) {
    copy_run(row(ly - 1), w.slot_xy(lx0, ly - 1).x, nx, len, k.south_mean.data(),
             k.south_sigma2.data(), k.south_valid.data());
  }
  clear_run(has_south ? n : 0, kRowChunk, k.south_valid.data());
}

// The full update under kMaxStep: stage 1 vectorised over chunks of a row, the chunk's
// steps straight into the kernel, then the same finish as the incremental path.
void TravGrid::compute_rows() noexcept {
  const RingWindow& w = layer_.window();
  std::span<TravCell> cells = layer_.mutable_slots();
  RowChunk& k = chunk_;
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx0 = 0; lx0 < w.nx(); lx0 += static_cast<std::int32_t>(kRowChunk)) {
      const std::int32_t len = std::min(static_cast<std::int32_t>(kRowChunk), w.nx() - lx0);
      load_chunk(ly, lx0, len);
      prepare_chunk_max_step(k);
      step_probability_batch(k.batch, config_.dz_max_m);
      const std::size_t row0 =
          static_cast<std::size_t>(w.slot_xy(0, ly).y) * static_cast<std::size_t>(w.nx());
      std::int32_t sx = w.slot_xy(lx0, ly).x;
      for (std::int32_t i = 0; i < len; ++i, sx = sx + 1 == w.nx() ? 0 : sx + 1) {
        const auto e = static_cast<std::size_t>(i);
        const std::size_t s = row0 + static_cast<std::size_t>(sx);
        const StepPrep p =
            prepared(coarse_[s], static_cast<std::uint8_t>(k.neighbours[e]), k.height[e], 1);
        cells[s] = p.lanes == 0 ? p.cell
                                : step_finish(p, &k.batch.dz[e], &k.batch.sigma2[e],
                                              &k.batch.p_obstacle[e], &k.batch.p_flat[e]);
      }
    }
  }
}

TravUpdateStats TravGrid::update(TerrainMap& map, TravSink* sink) noexcept {
  TravUpdateStats st;
  if (!matches(map)) {
    return st;
  }
  follow(map.block_window(), sink, st);
  const RingWindow& w = layer_.window();
  const CellIndex o = w.origin();
  map.drain_changed_blocks([&](CellIndex block) {
    const CellIndex sxy = w.slot_xy(block.x - o.x, block.y - o.y);
    const CoarseCell before = coarse_[index_of(w, sxy)];
    if (pool_slot(map, sxy)) {
      // Neighbours read only validity, mean and variance; the cell itself also its returns.
      if (same_for_neighbours(before, coarse_[index_of(w, sxy)])) {
        mark_slot(sxy);
      } else {
        mark_with_neighbours(sxy);
      }
    }
    ++st.blocks_changed;
  });
  for (std::size_t k = 0; k < dirty_count_; ++k) {
    dirty_[index_of(w, dirty_list_[k])] = 0;
    compute_slot(dirty_list_[k]);
  }
  flush();
  st.cells_computed = dirty_count_;
  dirty_count_ = 0;
  return st;
}

TravUpdateStats TravGrid::recompute_all(const TerrainMap& map, TravSink* sink) noexcept {
  TravUpdateStats st;
  if (!matches(map)) {
    return st;
  }
  follow(map.block_window(), sink, st);
  const RingWindow& w = layer_.window();
  // Storage order, so the fine and the coarse cells are read and written in memory order
  // (the same pool_block as the incremental path; block slots map to fine slots as there).
  const auto bc = static_cast<std::size_t>(block_cells_);
  const auto stride = static_cast<std::size_t>(map.window().nx());
  const auto nx = static_cast<std::size_t>(w.nx());
  for (std::size_t sy = 0; sy < static_cast<std::size_t>(w.ny()); ++sy) {
    const CellStats* fine = &map.slots()[sy * bc * stride];
    CoarseCell* coarse = &coarse_[sy * nx];
    for (std::size_t sx = 0; sx < nx; ++sx) {
      coarse[sx] = pool_block(fine + sx * bc, stride, block_cells_, config_);
    }
  }
  st.blocks_changed = w.cell_count();
  if (config_.rule == NeighbourRule::kMaxStep) {
    compute_rows();
  } else {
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
