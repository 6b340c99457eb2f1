#include "core/trav/step/fine_step_grid.hpp"

#include <bit>
#include <stdexcept>

#include "core/trav/step/face_edge.hpp"

namespace terrastat {
namespace {

std::int32_t checked_block_cells(const TerrainMap& map, const TravConfig& c) {
  if (c.fine_margin_cells > map.config().block_cells) {
    throw std::invalid_argument(
        "traversability: fine_margin_cells must not exceed terrain_map.block_cells");
  }
  return map.config().block_cells;
}

}  // namespace

FineStepGrid::FineStepGrid(const TerrainMap& map, const TravConfig& config)
    : config_(config),
      block_cells_(checked_block_cells(map, config)),
      derived_(map.window().cell_count()),
      by_blocks_(config.fine_margin_cells == map.config().block_cells &&
                 map.config().block_cells <= kFineBlockMaxCells),
      summary_(by_blocks_ ? map.block_window().cell_count() : 0),
      changed_(map.block_window().nx(), map.block_window().ny()),
      dirty_(map.block_window().nx(), map.block_window().ny()),
      rise_(by_blocks_ ? map.block_window().cell_count() : 0) {
  const auto own = static_cast<std::size_t>(block_cells_) * static_cast<std::size_t>(block_cells_);
  const auto side = static_cast<std::size_t>(block_cells_) +
                    2 * static_cast<std::size_t>(config_.fine_margin_cells);
  const std::size_t patch = side * side;
  own_hi_.resize(own);
  own_var_.resize(own);
  own_at_.resize(own);
  own_d_.resize(own);
  patch_lo_.resize(patch);
  patch_var_.resize(patch);
  patch_at_.resize(patch);
  patch_d_.resize(patch);
  bound_.resize(patch);
  seed_v_.resize(own);
}

std::uint64_t FineStepGrid::bytes_for(const TerrainMapConfig& t, const TravConfig& c) noexcept {
  // As the constructor, on the map's fine window (cells_x × cells_y) and block window.
  const auto bc = static_cast<std::uint64_t>(t.block_cells > 0 ? t.block_cells : 1);
  const CellIndex bw = TerrainMap::block_window_size(t);
  const std::int32_t bnx = bw.x;
  const std::int32_t bny = bw.y;
  const std::uint64_t fine = static_cast<std::uint64_t>(t.cells_x > 0 ? t.cells_x : 0) *
                             static_cast<std::uint64_t>(t.cells_y > 0 ? t.cells_y : 0);
  const std::uint64_t blocks = static_cast<std::uint64_t>(bnx) * static_cast<std::uint64_t>(bny);
  const bool by_blocks =
      c.fine_margin_cells == t.block_cells && t.block_cells <= kFineBlockMaxCells;
  const std::uint64_t own = bc * bc;
  const std::uint64_t side =
      bc + 2 * static_cast<std::uint64_t>(c.fine_margin_cells > 0 ? c.fine_margin_cells : 0);
  const std::uint64_t patch = side * side;
  // own_hi_, own_var_, seed_v_, own_at_, own_d_; patch_lo_, patch_var_, bound_, patch_at_,
  // patch_d_ (the last of each: pointers to FineDerived, as wide as any object pointer).
  constexpr std::uint64_t kPointerBytes = sizeof(void*);
  const std::uint64_t scratch = own * (3 * sizeof(double) + sizeof(std::int32_t) + kPointerBytes) +
                                patch * (3 * sizeof(double) + sizeof(std::int32_t) + kPointerBytes);
  return sizeof(FineStepGrid) + fine * sizeof(FineDerived) +
         (by_blocks ? blocks * (sizeof(FineBlock) + sizeof(RiseMemo)) : 0) +
         2 * WindowBits::bytes_for(bnx, bny) + scratch;
}

FineScratch FineStepGrid::scratch() noexcept {
  return FineScratch{own_hi_,    own_var_,  own_at_,  own_d_, patch_lo_,
                     patch_var_, patch_at_, patch_d_, bound_, seed_v_};
}

void FineStepGrid::derive_block(const TerrainMap& map, CellIndex block) noexcept {
  const RingWindow& fw = map.window();
  const CellIndex first{block.x * block_cells_, block.y * block_cells_};
  if (!fw.contains(first)) {
    return;  // not a block of the window (the map reports only those)
  }
  // The window's size and origin are whole blocks, so the block's rows are runs of
  // block_cells consecutive storage slots (no wrap inside a block).
  const std::size_t s0 = fw.slot(first);
  const auto nx = static_cast<std::size_t>(fw.nx());
  const auto bc = static_cast<std::size_t>(block_cells_);
  for (std::size_t j = 0; j < bc; ++j) {
    for (std::size_t i = 0; i < bc; ++i) {
      const std::size_t s = s0 + i + j * nx;
      derive_one(map, s);
    }
  }
  if (by_blocks_) {
    summarise_block(fw, derived_.data(), block, block_cells_,
                    summary_[map.block_window().slot(block)]);
  }
}

void FineStepGrid::derive_one(const TerrainMap& map, std::size_t s) noexcept {
  const PassStats p = map.pass_stats(s);
  FineDerived& d = derived_[s];
  d = derive_fine(map.slots()[s], p, config_);
  d.far_edges = config_.claim_edge_faces && d.valid
                    ? static_cast<std::uint8_t>(sliver_edges(p, map.edge_ground_mm()))
                    : std::uint8_t{0};
}

TravCell FineStepGrid::cell(const TerrainMap& map, CellIndex block,
                            const FineScratch& scratch) const noexcept {
  return by_blocks_
             ? fine_step_cell_blocks(map.window(), derived_.data(), map.block_window(),
                                     summary_.data(), block, block_cells_, config_)
             : fine_step_cell(map.window(), derived_.data(), block, block_cells_, config_, scratch);
}

TravCell FineStepGrid::cell_reusing(const TerrainMap& map, CellIndex block, std::size_t slot,
                                    const TravCell& prev, const FineScratch& scratch) noexcept {
  if (!by_blocks_) {
    return cell(map, block, scratch);
  }
  FineDecision d = fine_step_decide_blocks(map.window(), derived_.data(), map.block_window(),
                                           summary_.data(), block, block_cells_, config_);
  RiseMemo& m = rise_[slot];
  if (!d.decided) {
    m.ok = false;
    return d.cell;
  }
  const auto e_bits = std::bit_cast<std::uint64_t>(d.e);
  const auto v_bits = std::bit_cast<std::uint64_t>(d.v);
  if (m.ok && prev.known() && m.e_bits == e_bits && m.v_bits == v_bits) {
    // rise_decision of the same two doubles, rounded to float as before.
    d.cell.p_obstacle = prev.p_obstacle;
    d.cell.p_flat = prev.p_flat;
    ++rises_reused_;
  } else {
    fine_step_finish(d, config_);
  }
  m = RiseMemo{e_bits, v_bits, true};
  return d.cell;
}

// Cells that scroll out are handed over and cleared. The cells that stay within one block
// of them lost part of their patch: they are on the border of the old and new windows'
// overlap, marked here (a perimeter, not the window). The fine cells that left were recycled
// by the terrain map, which reports their blocks as changed.
void FineStepGrid::follow(const RingWindow& blocks, TravLayer& layer, TravSink* sink,
                          TravUpdateStats& st) noexcept {
  const CellIndex o = blocks.origin();
  if (o == layer.window().origin()) {
    return;
  }
  RingWindow& w = layer.mutable_window();
  const CellIndex a = w.origin();
  const std::span<const TravCell> cells = layer.slots();
  const auto nx = static_cast<std::size_t>(w.nx());
  st.cells_recycled += w.move_to(o, [&](CellIndex g, std::size_t slot) {
    if (sink != nullptr && cells[slot].known()) {
      sink->absorb(g, cells[slot]);
      ++st.cells_handed_over;
    }
    layer.set(CellIndex{static_cast<std::int32_t>(slot % nx), static_cast<std::int32_t>(slot / nx)},
              TravCell{});
    if (!rise_.empty()) {
      rise_[slot].ok = false;
    }
  });
  const std::int32_t x0 = a.x > o.x ? a.x : o.x;
  const std::int32_t y0 = a.y > o.y ? a.y : o.y;
  const std::int32_t x1 = (a.x < o.x ? a.x : o.x) + w.nx();  // exclusive
  const std::int32_t y1 = (a.y < o.y ? a.y : o.y) + w.ny();
  if (x0 >= x1 || y0 >= y1) {
    return;  // no overlap: every cell is new and reported by the map
  }
  for (std::int32_t y = y0; y < y1; ++y) {
    const bool edge_row = y == y0 || y == y1 - 1;
    for (std::int32_t x = x0; x < x1; x = edge_row || x == x1 - 1 ? x + 1 : x1 - 1) {
      mark_one(w, CellIndex{x, y});
    }
  }
}

void FineStepGrid::mark_one(const RingWindow& w, CellIndex block) noexcept {
  dirty_.set(block.x - w.origin().x, block.y - w.origin().y);
}

void FineStepGrid::update(TerrainMap& map, TravLayer& layer, TravSink* sink,
                          TravUpdateStats& st) noexcept {
  follow(map.block_window(), layer, sink, st);
  const RingWindow& w = layer.window();
  const CellIndex o = w.origin();  // the map's block window's, after follow()
  std::size_t changed = 0;
  map.drain_changed_blocks([&](CellIndex block) {
    derive_block(map, block);
    changed_.set(block.x - o.x, block.y - o.y);
    ++changed;
  });
  st.blocks_changed = changed;
  // A cell reads the blocks at most one away: each changed block, and its eight neighbours.
  dirty_.add_dilated(changed_);
  const FineScratch scratch = this->scratch();
  st.cells_computed = dirty_.drain([&](std::int32_t lx, std::int32_t ly) {
    // stamped: the snapshot copies only what changed
    const CellIndex sxy = w.slot_xy(lx, ly);
    const std::size_t s = w.slot_of_xy(sxy);
    layer.set(sxy, cell_reusing(map, CellIndex{o.x + lx, o.y + ly}, s, layer.slots()[s], scratch));
  });
}

void FineStepGrid::recompute_all(const TerrainMap& map, TravLayer& layer, TravSink* sink,
                                 TravUpdateStats& st) noexcept {
  follow(map.block_window(), layer, sink, st);
  const std::span<const CellStats> fine = map.slots();
  for (std::size_t s = 0; s < fine.size(); ++s) {
    derive_one(map, s);
  }
  const RingWindow& bw = map.block_window();
  for (std::int32_t ly = 0; by_blocks_ && ly < bw.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < bw.nx(); ++lx) {
      const CellIndex b{bw.origin().x + lx, bw.origin().y + ly};
      summarise_block(map.window(), derived_.data(), b, block_cells_, summary_[bw.slot(b)]);
    }
  }
  const RingWindow& w = layer.window();
  std::span<TravCell> cells = layer.mutable_slots();
  const FineScratch scratch = this->scratch();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const CellIndex g{w.origin().x + lx, w.origin().y + ly};
      cells[w.slot(g)] = cell(map, g, scratch);
    }
  }
  changed_.clear();
  dirty_.clear();
  for (RiseMemo& m : rise_) {
    m.ok = false;  // the cells were written without it
  }
  st.blocks_changed = w.cell_count();
  st.cells_computed = w.cell_count();
}

}  // namespace terrastat
