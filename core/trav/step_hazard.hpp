#pragma once
// The per-cell step hazard (paper §3.4.2–3.4.3, eq. 13–18; paper-notes §4), shared by the
// full and the incremental update so the two agree bit for bit.
#include <array>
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

// Pooled moments -> mean and floored variance (the floor keeps single-return cells from a
// variance of zero, paper-notes §4).
CoarseCell derive_coarse(const CellStats& pooled, const TravConfig& config) noexcept;

// Step hazard of `centre` against its four neighbours (nullptr: outside the window, or no
// data). Unknown when the centre or all neighbours lack data.
TravCell step_hazard(const CoarseCell& centre, const std::array<const CoarseCell*, 4>& nbrs,
                     const TravConfig& config) noexcept;

}  // namespace terrastat
