// TravGrid under kMaxStep: cells go through a CellChunk (stage 1 vectorised, the kernel,
// a branch-free finish). The full update fills chunks from row runs, the incremental one
// gathers its marked cells; the per-cell values are the same either way.
#include <algorithm>

#include "core/trav/grid/trav_grid.hpp"
#include "core/trav/grid/trav_grid_detail.hpp"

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

}  // namespace

void TravGrid::gather(CellIndex slot_xy) noexcept {
  const RingWindow& w = layer_.window();
  CellChunk& k = work_.front().chunk;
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
    run_chunk();
  }
}

void TravGrid::run_chunk() noexcept {
  CellChunk& k = work_.front().chunk;
  if (k.count == 0) {
    return;
  }
  prepare_chunk_max_step(k);
  finish_chunk();
}

void TravGrid::finish_chunk() noexcept {
  CellChunk& k = work_.front().chunk;
  step_probability_batch(k.batch, config_.dz_max_m);
  std::span<TravCell> cells = layer_.mutable_slots();
  for (std::size_t e = 0; e < k.count; ++e) {
    finish_lane(coarse_[k.slot[e]], k, e, cells[k.slot[e]]);
  }
  k.count = 0;
}

CoarseRow TravGrid::row_view(std::size_t r) const noexcept {
  const std::size_t n = row_buf_.size() / 12;
  const double* base = &row_buf_[3 * r * n];
  return CoarseRow{base, base + n, base + 2 * n};
}

// The full update: local row ly into the chunk, which is run whenever it fills (the caller
// runs the last, partial one), read in place from the row buffers that pool_row filled
// (rows ly − 1, ly, ly + 1; the empty row outside).
void TravGrid::compute_row(std::int32_t ly) noexcept {
  const RingWindow& w = layer_.window();
  const std::int32_t nx = w.nx();
  const auto r = [](std::int32_t y) { return static_cast<std::size_t>(y % 3); };
  const CoarseRow row = row_view(r(ly));
  const CoarseRow north = row_view(ly + 1 < w.ny() ? r(ly + 1) : 3);
  const CoarseRow south = row_view(ly > 0 ? r(ly - 1) : 3);
  const std::size_t row0 =
      static_cast<std::size_t>(w.slot_xy(0, ly).y) * static_cast<std::size_t>(nx);
  CellChunk& k = work_.front().chunk;
  std::int32_t sx = w.slot_xy(0, ly).x;
  for (std::int32_t lx0 = 0; lx0 < nx;) {
    const auto room = static_cast<std::int32_t>(kChunk - k.count);
    const std::int32_t len = std::min(room, nx - lx0);
    prepare_rows_max_step(row, north, south, static_cast<std::size_t>(lx0),
                          static_cast<std::size_t>(len), k);
    for (std::int32_t i = 0; i < len; ++i, sx = sx + 1 == nx ? 0 : sx + 1) {
      k.slot[k.count++] = static_cast<std::uint32_t>(row0 + static_cast<std::size_t>(sx));
    }
    lx0 += len;
    if (k.count == kChunk) {
      finish_chunk();
    }
  }
}

}  // namespace terrastat
