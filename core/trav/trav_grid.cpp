#include "core/trav/trav_grid.hpp"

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

}  // namespace

TravGrid::TravGrid(const TerrainMap& map, const TravConfig& config)
    : config_(checked(config)),
      layer_(map.block_window().nx(), map.block_window().ny(), map.block_window().origin(),
             map.resolution() * map.config().block_cells),
      block_cells_(map.config().block_cells),
      coarse_(layer_.window().cell_count()),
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

// The fine window's origin is the block window's times block_cells (they scroll in
// lockstep), so local block (lx, ly) starts at local fine cell (lx, ly) * block_cells.
void TravGrid::pool_local(const TerrainMap& map, std::int32_t lx, std::int32_t ly) noexcept {
  const RingWindow& fine = map.window();
  const std::size_t first = fine.slot_local(lx * block_cells_, ly * block_cells_);
  coarse_[layer_.window().slot_local(lx, ly)] =
      pool_block(&map.slots()[first], static_cast<std::size_t>(fine.nx()), block_cells_, config_);
}

// By the ring rule alone, so it also holds for a cell of the window being scrolled to.
void TravGrid::mark(CellIndex block) noexcept {
  const RingWindow& w = layer_.window();
  mark_slot(
      static_cast<std::size_t>(floor_mod(block.y, w.ny())) * static_cast<std::size_t>(w.nx()) +
          static_cast<std::size_t>(floor_mod(block.x, w.nx())),
      block);
}

void TravGrid::mark_slot(std::size_t slot, CellIndex block) noexcept {
  if (dirty_[slot] == 0) {
    dirty_[slot] = 1;
    dirty_list_[dirty_count_++] = block;
  }
}

// On the drain path the block is in the current window: local coordinates give the slots
// without the divisions of the ring rule.
void TravGrid::mark_with_neighbours(CellIndex block) noexcept {
  const RingWindow& w = layer_.window();
  const std::int32_t lx = block.x - w.origin().x;
  const std::int32_t ly = block.y - w.origin().y;
  mark_slot(w.slot_local(lx, ly), block);
  if (lx + 1 < w.nx()) {
    mark_slot(w.slot_local(lx + 1, ly), CellIndex{block.x + 1, block.y});
  }
  if (lx > 0) {
    mark_slot(w.slot_local(lx - 1, ly), CellIndex{block.x - 1, block.y});
  }
  if (ly + 1 < w.ny()) {
    mark_slot(w.slot_local(lx, ly + 1), CellIndex{block.x, block.y + 1});
  }
  if (ly > 0) {
    mark_slot(w.slot_local(lx, ly - 1), CellIndex{block.x, block.y - 1});
  }
}

void TravGrid::compute_local(std::int32_t lx, std::int32_t ly) noexcept {
  const RingWindow& w = layer_.window();
  const auto valid = [&](std::int32_t x, std::int32_t y) -> const CoarseCell* {
    const CoarseCell& c = coarse_[w.slot_local(x, y)];
    return c.valid ? &c : nullptr;
  };
  // Same order as kSteps: east, west, north, south.
  const std::array<const CoarseCell*, 4> nbrs{
      lx + 1 < w.nx() ? valid(lx + 1, ly) : nullptr, lx > 0 ? valid(lx - 1, ly) : nullptr,
      ly + 1 < w.ny() ? valid(lx, ly + 1) : nullptr, ly > 0 ? valid(lx, ly - 1) : nullptr};
  const std::size_t s = w.slot_local(lx, ly);
  layer_.mutable_slots()[s] = step_hazard(coarse_[s], nbrs, config_);
}

TravUpdateStats TravGrid::update(TerrainMap& map, TravSink* sink) noexcept {
  TravUpdateStats st;
  if (!matches(map)) {
    return st;
  }
  follow(map.block_window(), sink, st);
  const CellIndex o = layer_.window().origin();
  map.drain_changed_blocks([&](CellIndex block) {
    pool_local(map, block.x - o.x, block.y - o.y);
    mark_with_neighbours(block);
    ++st.blocks_changed;
  });
  for (std::size_t k = 0; k < dirty_count_; ++k) {
    const CellIndex b = dirty_list_[k];
    dirty_[layer_.window().slot(b)] = 0;
    compute_local(b.x - o.x, b.y - o.y);
  }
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
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      pool_local(map, lx, ly);
    }
  }
  st.blocks_changed = w.cell_count();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      compute_local(lx, ly);
    }
  }
  st.cells_computed = w.cell_count();
  for (std::size_t k = 0; k < dirty_count_; ++k) {
    dirty_[w.slot(dirty_list_[k])] = 0;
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
