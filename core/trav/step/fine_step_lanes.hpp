#pragma once
// The fine-step pair search's bounds (fine_step_bounds.hpp), four at a time: the bounds of
// a block's (up to) four valid fine cells, or of one patch cell's pairs with the (up to)
// four own cells. Each lane does the scalar function's operations in the same order on the
// same doubles (IEEE arithmetic is lane-wise the same), so every bound is the scalar one bit
// for bit except, possibly, the sign of a zero, which no comparison sees. GCC/Clang vector
// extensions: AVX2 on x86-64-v3, pairs of NEON registers on aarch64. Inline, used by
// fine_step_blocks.cpp only; no vector crosses a call (hence the -Wpsabi silence, scoped to
// this header as in core/terrain/locate_simd.hpp).
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace terrastat::fine_lanes {

using v4d = double __attribute__((vector_size(32)));
using v4l = std::int64_t __attribute__((vector_size(32)));

inline v4d load4(const double* p) noexcept {
  v4d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline v4d splat(double x) noexcept { return v4d{x, x, x, x}; }

// |x| by clearing the sign bit, as std::fabs does.
inline v4d abs4(v4d x) noexcept {
  return std::bit_cast<v4d>(std::bit_cast<v4l>(x) & std::numeric_limits<std::int64_t>::max());
}

// Bit k set where lane k of the mask is true (-1), for k < n.
inline unsigned bits4(v4l m, std::uint32_t n) noexcept {
  unsigned out = 0;
  for (std::uint32_t k = 0; k < 4; ++k) {
    out |= (m[k] != 0 && k < n) ? 1U << k : 0U;
  }
  return out;
}

// fine_bounds::patch_bound for four patch cells (bottoms lo, variances vg).
inline v4d patch_bound4(double own_hi, double own_var, v4d lo, v4d vg, double dz_max,
                        double floor) noexcept {
  const v4d gap = (splat(own_hi) - lo) - dz_max;
  const v4d sum = splat(own_var) + vg;
  const v4d den = sum > floor ? sum : splat(floor);
  const v4d b = gap * abs4(gap) / den;
  return gap < 0.0 ? b : splat(std::numeric_limits<double>::infinity());
}

// fine_bounds::pair_bound for the pairs of one patch cell (bottom lo, variance vg, patch
// offset at) with four own cells (tops hi, variances var, patch offsets own_at).
inline v4d pair_bound4(v4d hi, v4d var, v4l own_at, double lo, double vg, std::int64_t at,
                       double dz_max, double floor) noexcept {
  const v4d gap = (hi - lo) - dz_max;
  const v4d g2 = gap * abs4(gap);
  const v4d sum = var + vg;
  const v4d other = g2 >= 0.0 ? splat(floor) : (sum > floor ? sum : splat(floor));
  return g2 / (own_at == at ? var : other);
}

}  // namespace terrastat::fine_lanes

#if defined(__clang__)
#pragma clang diagnostic pop
#elif defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
