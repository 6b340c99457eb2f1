// The kernel must vectorise. The build keeps GCC's defaults -ftrapping-math and
// -fmath-errno, under which GCC will not if-convert a select whose arm it has folded to a
// constant; nothing here reads FP exception flags or errno, and neither option changes a
// result. Scoped to this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math", "no-math-errno")
#endif
#include "core/trav/step_batch.hpp"

#include <cmath>
#include <limits>

#include "core/trav/normal_tail.hpp"

namespace terrastat {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();

// One lane, straight-line: every branch is a select so the loop over lanes vectorises.
// Writes P(O) and P(T) through the references (GCC does not vectorise the loop when this
// returns a struct).
inline void one_step(double dz_signed, double s2, double inv, double m, double& p_obstacle,
                     double& p_flat) noexcept {
  const double dz = std::fabs(dz_signed);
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
  const double from_tails = qa - qv;
  const double from_centre = cv - ca;
  double pt_far = a >= 1.0 ? from_tails : from_centre;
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
  p_obstacle = ok ? po : 1.0;
  p_flat = ok ? pt : 0.0;
}

}  // namespace

void step_probability_batch(StepBatch& b, double dz_max) noexcept {
  const bool m_ok = dz_max > 0.0 && dz_max <= kMax;
  const double m = m_ok ? dz_max : 1.0;
  // 1/σ in a loop of its own: GCC keeps an errno guard around sqrt even under the pragma,
  // and that branch would stop the main loop from vectorising. p_flat is its scratch.
  for (std::size_t i = 0; i < kStepBatch; ++i) {
    b.p_flat[i] = 1.0 / std::sqrt(std::fabs(b.sigma2[i]));  // s2 < 0 is refused in one_step
  }
  for (std::size_t i = 0; i < kStepBatch; ++i) {
    one_step(b.dz[i], b.sigma2[i], b.p_flat[i], m, b.p_obstacle[i], b.p_flat[i]);
  }
  if (!m_ok) {  // refused threshold: conservative
    b.p_obstacle.fill(1.0);
    b.p_flat.fill(0.0);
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
