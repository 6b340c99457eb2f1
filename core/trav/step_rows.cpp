// Vectorised like step_batch.cpp, for the same reason (selects that feed arithmetic).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#include "core/trav/step_rows.hpp"

#include <cmath>

namespace terrastat {
namespace {

// One neighbour, in the fixed order: a neighbour without data neither lowers `lowest` nor
// wins the step (its step is −2, below the start value −1 that any real step beats).
struct Best {
  double dz = -1.0;
  double sigma2 = 0.0;
  double lowest = 0.0;
};

inline void consider(double valid, double c, double s2c, double m, double s2, Best& b) noexcept {
  const bool has = valid != 0.0;
  const double d = has ? std::fabs(c - m) : -2.0;
  const double sum = s2c + s2;
  const double m_eff = has ? m : c;
  b.lowest = m_eff < b.lowest ? m_eff : b.lowest;
  const bool take = d > b.dz;  // strict: the first of equal steps wins
  b.dz = take ? d : b.dz;
  b.sigma2 = take ? sum : b.sigma2;
}

}  // namespace

void prepare_chunk_max_step(RowChunk& k) noexcept {
  for (std::size_t i = 0; i < kRowChunk; ++i) {
    const double c = k.mean[i + 1];
    const double s2c = k.sigma2[i + 1];
    Best b;
    b.lowest = c;
    // East, west, north, south: the order of step_prepare.
    consider(k.valid[i + 2], c, s2c, k.mean[i + 2], k.sigma2[i + 2], b);
    consider(k.valid[i], c, s2c, k.mean[i], k.sigma2[i], b);
    consider(k.north_valid[i], c, s2c, k.north_mean[i], k.north_sigma2[i], b);
    consider(k.south_valid[i], c, s2c, k.south_mean[i], k.south_sigma2[i], b);
    k.batch.dz[i] = b.dz;
    k.batch.sigma2[i] = b.sigma2;
    k.neighbours[i] = k.valid[i + 2] + k.valid[i] + k.north_valid[i] + k.south_valid[i];
    k.height[i] = 2.0 * (c - b.lowest);
  }
}

}  // namespace terrastat
