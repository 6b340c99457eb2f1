// The kernel must vectorise. Under GCC's defaults -ftrapping-math and -fmath-errno it will
// not if-convert a select whose arm it has folded to a constant, so core/CMakeLists.txt
// builds this file (and step_chunk.cpp) with -fno-trapping-math -fno-math-errno; nothing here
// reads FP exception flags or errno, and neither option changes a result.
#include "core/trav/step/step_batch.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/trav/step/normal_tail.hpp"

namespace terrastat {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();

// 1/√x for x > 0 by Newton's iteration from the exponent-halving guess (relative error
// <= 3.5e-2, then 1.8e-3, 4.7e-6, 3.3e-11, below 2⁻⁵² after four steps); x outside
// [2⁻¹⁰⁰⁰, 2¹⁰⁰⁰] is scaled by 2^∓200 first so the guess is a normal number. x == 0 gives
// +inf. std::sqrt would not vectorise here: GCC guards it for errno even with -fno-math-errno.
double inv_sqrt(double x) noexcept {
  constexpr double kLow = 9.3326361850321887899e-302;   // 2^-1000
  constexpr double kHigh = 1.0715086071862673209e+301;  // 2^1000
  const bool low = x < kLow;
  const bool high = x > kHigh;
  const double scale_in =
      low ? 1.6069380442589902755e+60 : (high ? 6.2230152778611417071e-61 : 1.0);
  const double scale_out =
      low ? 1.2676506002282294015e+30 : (high ? 7.8886090522101180541e-31 : 1.0);
  const double xs = x * scale_in;  // 2^200, 2^-200; out: 2^100, 2^-100
  const double h = 0.5 * xs;
  double y =
      std::bit_cast<double>(0x5FE6EB50C7B537A9ULL - (std::bit_cast<std::uint64_t>(xs) >> 1U));
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  const double inf = std::numeric_limits<double>::infinity();
  return x > 0.0 ? y * scale_out : inf;
}

// Separate passes keep each loop's dependency chain short, so the core overlaps
// iterations instead of waiting on one long chain per lane.
void z_scores(StepBatch& b, double m) noexcept {
  for (std::size_t i = 0; i < kStepBatch; ++i) {
    const double inv = inv_sqrt(std::fabs(b.sigma2[i]));  // s2 < 0 is refused in combine
    const double dz = std::fabs(b.dz[i]);
    const double u = (m - dz) * inv;
    b.work_u[i] = u;
    b.work_t[i] = std::fabs(u);
    b.work_t[kStepBatch + i] = (m + dz) * inv;
  }
}

// C(t) takes the series only below t = 1; when no lane is there (flat, well-measured
// ground: every z-score large) the batch skips it. Either loop gives each lane the value
// normal_centre would, so results do not depend on the neighbours in the batch.
void tails(StepBatch& w) noexcept {
  std::int64_t small = 0;
  for (std::size_t i = 0; i < 2 * kStepBatch; ++i) {
    w.work_q[i] = normal_upper_tail(w.work_t[i]);
    small += w.work_t[i] < 1.0 ? 1 : 0;
  }
  if (small != 0) {
    for (std::size_t i = 0; i < 2 * kStepBatch; ++i) {
      w.work_c[i] = normal_centre(w.work_t[i], w.work_q[i]);
    }
  } else {
    for (std::size_t i = 0; i < 2 * kStepBatch; ++i) {
      w.work_c[i] = 0.5 - w.work_q[i];
    }
  }
}

// One lane, straight-line: every branch is a select so the loop over lanes vectorises.
void combine(StepBatch& b, double m) noexcept {
  for (std::size_t i = 0; i < kStepBatch; ++i) {
    const double dz = std::fabs(b.dz[i]);
    const double s2 = b.sigma2[i];
    const double a = b.work_t[i];
    const double v = b.work_t[kStepBatch + i];
    const double qa = b.work_q[i];
    const double qv = b.work_q[kStepBatch + i];
    const double ca = b.work_c[i];
    const double cv = b.work_c[kStepBatch + i];
    // Threshold beyond the mean: two tails (P(O) small on flat, well-measured ground).
    double po = qa + qv;
    double pt = ca + cv;
    po = po < 1.0 ? po : 1.0;
    pt = pt < 1.0 ? pt : 1.0;
    // Mean beyond the threshold: P(T) is the mass between |u| and v, from whichever pair
    // of terms cancels less.
    double pt_far = a >= 1.0 ? qa - qv : cv - ca;
    pt_far = pt_far > 0.0 ? pt_far : 0.0;
    const bool far = b.work_u[i] < 0.0;
    po = far ? 1.0 - pt_far : po;
    pt = far ? pt_far : pt;
    // σ == 0 (or so small that the z-scores overflow): the deterministic limit.
    const bool finite_z = a <= kMax && v <= kMax;
    const double lim_po = dz < m ? 0.0 : (dz > m ? 1.0 : 0.5);
    po = finite_z ? po : lim_po;
    pt = finite_z ? pt : 1.0 - lim_po;
    // Non-finite or negative input: conservative.
    const bool ok = dz <= kMax && s2 >= 0.0 && s2 <= kMax;
    b.p_obstacle[i] = ok ? po : 1.0;
    b.p_flat[i] = ok ? pt : 0.0;
  }
}

}  // namespace

void step_probability_batch(StepBatch& b, double dz_max) noexcept {
  const bool m_ok = dz_max > 0.0 && dz_max <= kMax;
  const double m = m_ok ? dz_max : 1.0;
  z_scores(b, m);
  tails(b);
  combine(b, m);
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
