#pragma once
// The per-cell step hazard (paper §3.4.2–3.4.3, eq. 13–18; docs/traversability.md), shared by the
// full and the incremental update so the two agree bit for bit. A cell is evaluated in two
// stages around the batch probability kernel (step_batch.hpp): step_prepare picks the
// neighbour(s) and fills every output but the probabilities, the kernel evaluates the
// steps of many cells at once, step_finish keeps the deciding step.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/terrain/cell_stats.hpp"
#include "core/trav/grid/trav_cell.hpp"
#include "core/trav/grid/trav_config.hpp"

namespace terrastat {

// What the hazard needs of a coarse cell, derived once from its pooled moments.
struct CoarseCell {
  double mean = 0.0;    // z̄, m
  double sigma2 = 0.0;  // floored variance, m²
  std::uint32_t returns = 0;
  bool valid = false;  // at least min_returns returns
};

namespace pool_detail {

struct Sums {
  double sw = 0.0;
  double swd = 0.0;
  double swd2 = 0.0;
  double ref = 0.0;
  std::uint64_t n = 0;
};

// One fine cell into the pool, shifted to the pool's reference (the first non-empty
// cell's). Selects instead of a skip: an empty cell adds exact zeros.
inline void add(Sums& s, const CellStats& c) noexcept {
  const bool has = c.n != 0;
  s.ref = s.n == 0 && has ? static_cast<double>(c.zref) : s.ref;
  const double d = static_cast<double>(c.zref) - s.ref;
  const double sw = has ? c.sw : 0.0;
  const double swd = has ? c.swd : 0.0;
  const double swd2 = has ? c.swd2 : 0.0;
  s.sw += sw;
  s.swd += swd + d * sw;
  s.swd2 += swd2 + d * (2.0 * swd + d * sw);
  s.n += c.n;
}

inline CoarseCell finish(const Sums& s, const TravConfig& config) noexcept {
  CoarseCell out;
  out.returns = s.n > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(s.n);
  if (s.n == 0 || out.returns < config.min_returns || !(s.sw > 0.0)) {
    return out;
  }
  const double inv = 1.0 / s.sw;
  const double m = s.swd * inv;
  double v = s.swd2 * inv - m * m;
  v = v > 0.0 ? v : 0.0;
  v = config.floor_from_sw && inv > v ? inv : v;
  out.sigma2 = v > config.min_sigma2_m2 ? v : config.min_sigma2_m2;
  out.mean = s.ref + m;
  out.valid = std::isfinite(out.mean) && std::isfinite(out.sigma2);
  return out;
}

}  // namespace pool_detail

// The exact moment pool of a bc × bc block of fine cells (docs/paper-departures.md eq. 11;
// the same shift algebra as CellStats::merge, all cells taken to the first non-empty cell's
// reference, in a fixed order), then its mean and floored variance (the floor keeps single-return
// cells from a variance of zero, docs/traversability.md). `first` is the block's lower-left fine
// slot and `stride` the fine window's row length: a block never wraps inside the ring because the
// window origin is block-aligned and nx is a multiple of bc. The default 2 × 2 block has an
// unrolled path; both give the same sums in the same order.
inline CoarseCell pool_block(const CellStats* first, std::size_t stride, std::int32_t bc,
                             const TravConfig& config) noexcept {
  pool_detail::Sums s;
  if (bc == 2) {
    pool_detail::add(s, first[0]);
    pool_detail::add(s, first[1]);
    pool_detail::add(s, first[stride]);
    pool_detail::add(s, first[stride + 1]);
    return pool_detail::finish(s, config);
  }
  for (std::int32_t j = 0; j < bc; ++j) {
    const CellStats* row = first + static_cast<std::size_t>(j) * stride;
    for (std::int32_t i = 0; i < bc; ++i) {
      pool_detail::add(s, row[i]);
    }
  }
  return pool_detail::finish(s, config);
}

// Stage 1 of a cell: `cell` holds every output except the probabilities (and, under
// kMaxProbability, the deciding step); `lanes` steps were written to dz[0..lanes) and
// sigma2[0..lanes) for the kernel: 0 when the cell is unknown (then `cell` is final), 1 for
// kMaxStep (the largest |z̄_c − z̄_i|, the first of equal steps in the fixed order east,
// west, north, south), one per neighbour with data for kMaxProbability.
struct StepPrep {
  TravCell cell;
  std::uint8_t lanes = 0;
};
// The stage-1 result from the neighbour count and 2·(z̄ − lowest neighbour mean), with
// `lanes` steps to come. Written field by field: a TravCell built in a temporary and copied
// costs a store-forwarding stall per cell.
inline void prepared(StepPrep& out, const CoarseCell& centre, std::uint8_t neighbours,
                     double height, std::uint8_t lanes) noexcept {
  const bool known = centre.valid && neighbours != 0;
  TravCell& c = out.cell;
  c.p_obstacle = 1.0F;
  c.p_flat = 0.0F;
  c.dz_m = 0.0F;
  c.sigma2_m2 = 0.0F;
  c.mean_z_m = centre.valid ? static_cast<float>(centre.mean) : 0.0F;
  c.obstacle_height_m = known ? static_cast<float>(height) : 0.0F;
  c.returns = centre.returns;
  c.state = known ? TravState::kKnown : TravState::kUnknown;
  c.neighbours = centre.valid ? neighbours : std::uint8_t{0};
  c.reserved = 0;
  out.lanes = known ? lanes : std::uint8_t{0};
}

// nbrs: nullptr, or a cell with valid == false, where there is no neighbour with data.
void step_prepare(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                  NeighbourRule rule, double* dz, double* sigma2, StepPrep& out) noexcept;

// Stage 2: the lane with the smallest P(T) decides (the first on ties), given the kernel's
// p_obstacle and p_flat for the prepared lanes. Precondition: prep.lanes > 0.
inline void step_finish(const StepPrep& prep, const double* dz, const double* sigma2,
                        const double* p_obstacle, const double* p_flat, TravCell& out) noexcept {
  std::uint8_t best = 0;
  for (std::uint8_t k = 1; k < prep.lanes; ++k) {
    best = p_flat[k] < p_flat[best] ? k : best;
  }
  out = prep.cell;
  out.dz_m = static_cast<float>(dz[best]);
  out.sigma2_m2 = static_cast<float>(sigma2[best]);
  out.p_obstacle = static_cast<float>(p_obstacle[best]);
  out.p_flat = static_cast<float>(p_flat[best]);
}

// Step hazard of `centre` against its four neighbours (nullptr: outside the window, or no
// data). Unknown when the centre or all neighbours lack data. One cell through the same two
// stages and kernel as the grid (for tools and tests; the grid batches).
TravCell step_hazard(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                     const TravConfig& config) noexcept;

}  // namespace terrastat
