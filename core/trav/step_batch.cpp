#include "core/trav/step_batch.hpp"

#include <cmath>
#include <limits>

#include "core/trav/normal_tail.hpp"

namespace terrastat {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();

struct Pair {
  double po;
  double pt;
};

// Straight-line code on one lane; every branch is a select so the loop vectorises.
Pair one_step(double dz_signed, double s2, double m) noexcept {
  const double dz = std::fabs(dz_signed);
  const double inv = 1.0 / std::sqrt(s2);
  const double u = (m - dz) * inv;
  const double v = (m + dz) * inv;
  const double a = std::fabs(u);
  const double qa = normal_upper_tail(a);
  const double qv = normal_upper_tail(v);
  const double ca = normal_centre(a, qa);
  const double cv = normal_centre(v, qv);
  // Threshold beyond the mean: two tails (P(O) small on flat, well-measured ground).
  double po = qa + qv;
  double pt = ca + cv;
  po = po < 1.0 ? po : 1.0;
  pt = pt < 1.0 ? pt : 1.0;
  // Mean beyond the threshold: P(T) is the mass between |u| and v, from whichever pair
  // of terms cancels less.
  double pt_far = a >= 1.0 ? qa - qv : cv - ca;
  pt_far = pt_far > 0.0 ? pt_far : 0.0;
  const bool far = u < 0.0;
  po = far ? 1.0 - pt_far : po;
  pt = far ? pt_far : pt;
  // σ == 0 (or so small that the z-scores overflow): the deterministic limit.
  const bool finite_z = a <= kMax && v <= kMax;
  const double lim_po = dz < m ? 0.0 : (dz > m ? 1.0 : 0.5);
  po = finite_z ? po : lim_po;
  pt = finite_z ? pt : 1.0 - lim_po;
  // Non-finite or negative input: conservative.
  const bool ok = dz <= kMax && s2 >= 0.0 && s2 <= kMax;
  return Pair{ok ? po : 1.0, ok ? pt : 0.0};
}

}  // namespace

void step_probability_batch(StepBatch& b, double dz_max) noexcept {
  const bool m_ok = dz_max > 0.0 && dz_max <= kMax;
  const double m = m_ok ? dz_max : 1.0;
  for (std::size_t i = 0; i < kStepBatch; ++i) {
    const Pair p = one_step(b.dz[i], b.sigma2[i], m);
    b.p_obstacle[i] = m_ok ? p.po : 1.0;
    b.p_flat[i] = m_ok ? p.pt : 0.0;
  }
}

StepProbability step_probability_fast(double dz, double sigma2, double dz_max) noexcept {
  StepBatch b;
  b.dz.fill(dz);
  b.sigma2.fill(sigma2);
  step_probability_batch(b, dz_max);
  return StepProbability{b.p_obstacle[0], b.p_flat[0]};
}

}  // namespace terrastat
