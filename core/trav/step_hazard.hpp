#pragma once
// The per-cell step hazard (paper §3.4.2–3.4.3, eq. 13–18; paper-notes §4), shared by the
// full and the incremental update so the two agree bit for bit.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/terrain/cell_stats.hpp"
#include "core/trav/trav_cell.hpp"
#include "core/trav/trav_config.hpp"

namespace terrastat {

// What the hazard needs of a coarse cell, derived once from its pooled moments.
struct CoarseCell {
  double mean = 0.0;    // z̄, m
  double sigma2 = 0.0;  // floored variance, m²
  std::uint32_t returns = 0;
  bool valid = false;  // at least min_returns returns
};

// The exact moment pool of a bc × bc block of fine cells (paper-notes §3, the same shift
// algebra as CellStats::merge, all cells taken to the first non-empty cell's reference, in a
// fixed order), then its mean and floored variance (the floor keeps single-return cells from
// a variance of zero, paper-notes §4). `first` is the block's lower-left fine slot and
// `stride` the fine window's row length: a block never wraps inside the ring because the
// window origin is block-aligned and nx is a multiple of bc.
inline CoarseCell pool_block(const CellStats* first, std::size_t stride, std::int32_t bc,
                             const TravConfig& config) noexcept {
  double sw = 0.0;
  double swd = 0.0;
  double swd2 = 0.0;
  double ref = 0.0;
  std::uint64_t n = 0;
  for (std::int32_t j = 0; j < bc; ++j) {
    const CellStats* row = first + static_cast<std::size_t>(j) * stride;
    for (std::int32_t i = 0; i < bc; ++i) {
      const CellStats& c = row[i];
      if (c.n == 0) {
        continue;
      }
      ref = n == 0 ? static_cast<double>(c.zref) : ref;
      const double d = static_cast<double>(c.zref) - ref;
      sw += c.sw;
      swd += c.swd + d * c.sw;
      swd2 += c.swd2 + d * (2.0 * c.swd + d * c.sw);
      n += c.n;
    }
  }
  CoarseCell out;
  out.returns = n > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(n);
  if (n == 0 || out.returns < config.min_returns || !(sw > 0.0)) {
    return out;
  }
  const double inv = 1.0 / sw;
  const double m = swd * inv;
  double v = swd2 * inv - m * m;
  v = v > 0.0 ? v : 0.0;
  v = config.floor_from_sw && inv > v ? inv : v;
  out.sigma2 = v > config.min_sigma2_m2 ? v : config.min_sigma2_m2;
  out.mean = ref + m;
  out.valid = std::isfinite(out.mean) && std::isfinite(out.sigma2);
  return out;
}

// Step hazard of `centre` against its four neighbours (nullptr: outside the window, or no
// data). Unknown when the centre or all neighbours lack data.
TravCell step_hazard(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                     const TravConfig& config) noexcept;

}  // namespace terrastat
