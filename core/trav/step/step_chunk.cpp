// Vectorised like step_batch.cpp, for the same reason (selects that feed arithmetic).
#include "core/trav/step/step_chunk.hpp"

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

namespace {

// Restrict-qualified parameters: the row buffers and the chunk never overlap, and without
// the promise GCC would need more run-time alias checks than it is willing to emit.
void rows_kernel(const double* __restrict cm, const double* __restrict cs,
                 const double* __restrict cv, const double* __restrict nm,
                 const double* __restrict ns, const double* __restrict nv,
                 const double* __restrict sm, const double* __restrict ss,
                 const double* __restrict sv, double* __restrict dz, double* __restrict s2,
                 double* __restrict neighbours, double* __restrict height, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    // Cell i is element i + 1; east i + 2, west i.
    const double c = cm[i + 1];
    const double s2c = cs[i + 1];
    Best b;
    b.lowest = c;
    consider(cv[i + 2], c, s2c, cm[i + 2], cs[i + 2], b);
    consider(cv[i], c, s2c, cm[i], cs[i], b);
    consider(nv[i + 1], c, s2c, nm[i + 1], ns[i + 1], b);
    consider(sv[i + 1], c, s2c, sm[i + 1], ss[i + 1], b);
    dz[i] = b.dz;
    s2[i] = b.sigma2;
    // The same sum in the same order as prepare_chunk_max_step.
    double count = 0.0;
    count += cv[i + 2];
    count += cv[i];
    count += nv[i + 1];
    count += sv[i + 1];
    neighbours[i] = count;
    height[i] = 2.0 * (c - b.lowest);
  }
}

}  // namespace

void prepare_rows_max_step(const CoarseRow& row, const CoarseRow& north, const CoarseRow& south,
                           std::size_t lx0, std::size_t n, CellChunk& k) noexcept {
  const std::size_t l = k.count;
  rows_kernel(row.mean + lx0, row.sigma2 + lx0, row.valid + lx0, north.mean + lx0,
              north.sigma2 + lx0, north.valid + lx0, south.mean + lx0, south.sigma2 + lx0,
              south.valid + lx0, k.batch.dz.data() + l, k.batch.sigma2.data() + l,
              k.neighbours.data() + l, k.height.data() + l, n);
}

}  // namespace terrastat
