// TravGrid under kMaxStep: cells go through a CellChunk (stage 1 vectorised, the kernel,
// a branch-free finish). The full update fills chunks from row runs, the incremental one
// gathers its marked cells; the per-cell values are the same either way.
#include <algorithm>

#include "core/trav/trav_grid.hpp"
#include "core/trav/trav_grid_detail.hpp"

namespace terrastat {
namespace {

using trav_detail::index_of;
using trav_detail::neighbour_xy;

void put(CellChunk::Lanes& mean, CellChunk::Lanes& sigma2, CellChunk::Lanes& valid, std::size_t e,
         const CoarseCell& c) noexcept {
  mean[e] = c.mean;
  sigma2[e] = c.sigma2;
  valid[e] = c.valid ? 1.0 : 0.0;
}

// What prepared() followed by step_finish() give (the per-cell path of step_hazard),
// written field by field into the layer: a TravCell built in a temporary and copied costs
// a store-forwarding stall per cell.
void finish_lane(const CoarseCell& c, const CellChunk& k, std::size_t e, TravCell& t) noexcept {
  const auto count = static_cast<std::uint8_t>(k.neighbours[e]);
  const bool known = c.valid && count != 0;
  t.p_obstacle = known ? static_cast<float>(k.batch.p_obstacle[e]) : 1.0F;
  t.p_flat = known ? static_cast<float>(k.batch.p_flat[e]) : 0.0F;
  t.dz_m = known ? static_cast<float>(k.batch.dz[e]) : 0.0F;
  t.sigma2_m2 = known ? static_cast<float>(k.batch.sigma2[e]) : 0.0F;
  t.mean_z_m = c.valid ? static_cast<float>(c.mean) : 0.0F;
  t.obstacle_height_m = known ? static_cast<float>(k.height[e]) : 0.0F;
  t.returns = c.returns;
  t.state = known ? TravState::kKnown : TravState::kUnknown;
  t.neighbours = c.valid ? count : std::uint8_t{0};
  t.reserved = 0;
}

// `count` cells of a local row from storage column slot_x on (wrapping), into lanes
// 0..count-1; lanes count..kChunk-1 are marked without data.
void copy_run(const CoarseCell* row, std::int32_t slot_x, std::int32_t nx, std::int32_t count,
              CellChunk::Lanes& mean, CellChunk::Lanes& sigma2, CellChunk::Lanes& valid) noexcept {
  for (std::size_t e = 0; e < kChunk; ++e) {
    valid[e] = 0.0;
  }
  for (std::int32_t i = 0; i < count; ++i) {
    put(mean, sigma2, valid, static_cast<std::size_t>(i), row[slot_x]);
    slot_x = slot_x + 1 == nx ? 0 : slot_x + 1;
  }
}

}  // namespace

void TravGrid::gather(CellIndex slot_xy) noexcept {
  const RingWindow& w = layer_.window();
  CellChunk& k = chunk_;
  const std::size_t e = k.count;
  const std::size_t s = index_of(w, slot_xy);
  put(k.mean, k.sigma2, k.valid, e, coarse_[s]);
  const std::array<CellIndex, 4> n = neighbour_xy(w, slot_xy);
  for (std::size_t d = 0; d < 4; ++d) {
    const CoarseCell& c = coarse_[n[d].x >= 0 ? index_of(w, n[d]) : w.cell_count()];
    put(k.nb_mean[d], k.nb_sigma2[d], k.nb_valid[d], e, c);
  }
  k.slot[e] = static_cast<std::uint32_t>(s);
  if (++k.count == kChunk) {
    run_chunk(false);
  }
}

void TravGrid::run_chunk(bool row_layout) noexcept {
  CellChunk& k = chunk_;
  if (k.count == 0) {
    return;
  }
  if (row_layout) {
    prepare_run_max_step(k);
  } else {
    prepare_chunk_max_step(k);
  }
  step_probability_batch(k.batch, config_.dz_max_m);
  std::span<TravCell> cells = layer_.mutable_slots();
  for (std::size_t e = 0; e < k.count; ++e) {
    finish_lane(coarse_[k.slot[e]], k, e, cells[k.slot[e]]);
  }
  k.count = 0;
}

// Cells lx0 .. lx0 + len - 1 of local row ly and their four neighbours, by row runs: the
// centre run once with one more cell on each side (none beyond the window's edge), in the
// chunk's row layout, and the same cells of the rows north and south.
void TravGrid::load_row_chunk(std::int32_t ly, std::int32_t lx0, std::int32_t len) noexcept {
  const RingWindow& w = layer_.window();
  const std::int32_t nx = w.nx();
  const auto row = [&](std::int32_t y) {
    return &coarse_[static_cast<std::size_t>(w.slot_xy(0, y).y) * static_cast<std::size_t>(nx)];
  };
  CellChunk& k = chunk_;
  // run[e] is cell lx0 - 1 + e.
  const std::int32_t first = lx0 > 0 ? lx0 - 1 : 0;
  const std::int32_t end = std::min(lx0 + len + 1, nx);
  const auto skip = static_cast<std::size_t>(first - (lx0 - 1));
  for (std::size_t e = 0; e < k.run_valid.size(); ++e) {
    k.run_valid[e] = 0.0;
  }
  std::int32_t sx = w.slot_xy(first, ly).x;
  const CoarseCell* centre = row(ly);
  for (std::int32_t i = 0; i < end - first; ++i, sx = sx + 1 == nx ? 0 : sx + 1) {
    const CoarseCell& c = centre[sx];
    const std::size_t e = skip + static_cast<std::size_t>(i);
    k.run_mean[e] = c.mean;
    k.run_sigma2[e] = c.sigma2;
    k.run_valid[e] = c.valid ? 1.0 : 0.0;
  }
  const bool north = ly + 1 < w.ny();
  const bool south = ly > 0;
  copy_run(row(north ? ly + 1 : ly), w.slot_xy(lx0, north ? ly + 1 : ly).x, nx, north ? len : 0,
           k.nb_mean[kNorth], k.nb_sigma2[kNorth], k.nb_valid[kNorth]);
  copy_run(row(south ? ly - 1 : ly), w.slot_xy(lx0, south ? ly - 1 : ly).x, nx, south ? len : 0,
           k.nb_mean[kSouth], k.nb_sigma2[kSouth], k.nb_valid[kSouth]);
  const std::size_t row0 =
      static_cast<std::size_t>(w.slot_xy(0, ly).y) * static_cast<std::size_t>(nx);
  sx = w.slot_xy(lx0, ly).x;
  for (std::int32_t i = 0; i < len; ++i, sx = sx + 1 == nx ? 0 : sx + 1) {
    k.slot[static_cast<std::size_t>(i)] =
        static_cast<std::uint32_t>(row0 + static_cast<std::size_t>(sx));
  }
  k.count = static_cast<std::size_t>(len);
}

// The full update: local row ly in chunks of up to kChunk cells.
void TravGrid::compute_row(std::int32_t ly) noexcept {
  const RingWindow& w = layer_.window();
  for (std::int32_t lx0 = 0; lx0 < w.nx(); lx0 += static_cast<std::int32_t>(kChunk)) {
    load_row_chunk(ly, lx0, std::min(static_cast<std::int32_t>(kChunk), w.nx() - lx0));
    run_chunk(true);
  }
}

}  // namespace terrastat
