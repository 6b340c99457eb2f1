// Vectorised like step_batch.cpp, for the same reason (selects that feed arithmetic).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#include "core/trav/step_chunk.hpp"

#include <cmath>

namespace terrastat {
namespace {

// A neighbour without data neither lowers `lowest` nor wins the step (its step is −2,
// below the start value −1 that any real step beats).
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

void prepare_chunk_max_step(CellChunk& k) noexcept {
  for (std::size_t i = 0; i < kChunk; ++i) {
    const double c = k.mean[i];
    const double s2c = k.sigma2[i];
    Best b;
    b.lowest = c;
    double count = 0.0;
    for (std::size_t d = 0; d < 4; ++d) {
      consider(k.nb_valid[d][i], c, s2c, k.nb_mean[d][i], k.nb_sigma2[d][i], b);
      count += k.nb_valid[d][i];
    }
    k.batch.dz[i] = b.dz;
    k.batch.sigma2[i] = b.sigma2;
    k.neighbours[i] = count;
    k.height[i] = 2.0 * (c - b.lowest);
  }
}

void prepare_run_max_step(CellChunk& k) noexcept {
  for (std::size_t i = 0; i < kChunk; ++i) {
    const double c = k.run_mean[i + 1];
    const double s2c = k.run_sigma2[i + 1];
    Best b;
    b.lowest = c;
    consider(k.run_valid[i + 2], c, s2c, k.run_mean[i + 2], k.run_sigma2[i + 2], b);
    consider(k.run_valid[i], c, s2c, k.run_mean[i], k.run_sigma2[i], b);
    consider(k.nb_valid[kNorth][i], c, s2c, k.nb_mean[kNorth][i], k.nb_sigma2[kNorth][i], b);
    consider(k.nb_valid[kSouth][i], c, s2c, k.nb_mean[kSouth][i], k.nb_sigma2[kSouth][i], b);
    k.batch.dz[i] = b.dz;
    k.batch.sigma2[i] = b.sigma2;
    // The same sum in the same order as prepare_chunk_max_step.
    double count = 0.0;
    count += k.run_valid[i + 2];
    count += k.run_valid[i];
    count += k.nb_valid[kNorth][i];
    count += k.nb_valid[kSouth][i];
    k.neighbours[i] = count;
    k.height[i] = 2.0 * (c - b.lowest);
  }
}

}  // namespace terrastat
