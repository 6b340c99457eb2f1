// The fast normal tail and the batch step probability against long-double references
// (glibc erfcl/erfl, 64-bit mantissa) that share no code with the implementation. The
// stated bound is kNormalTailRelError = 1e-10 relative, over both tails.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/trav/step/normal_tail.hpp"
#include "core/trav/step/obstacle_probability.hpp"
#include "core/trav/step/step_batch.hpp"

using namespace terrastat;

namespace {

constexpr long double kInvSqrt2 = 0.707106781186547524400844362104849039L;
long double q_ld(long double t) { return 0.5L * std::erfc(t * kInvSqrt2); }
long double c_ld(long double t) { return 0.5L * std::erf(t * kInvSqrt2); }

double rel(double got, long double want) {
  return static_cast<double>(std::fabs((static_cast<long double>(got) - want) / want));
}

}  // namespace

TEST_CASE("Q(t) and C(t) within 1e-10 relative on [0, 37]", "[trav][normal]") {
  double worst_q = 0.0;
  double worst_c = 0.0;
  const int n = 2'000'000;  // step 1.85e-5: far below the scale on which the error varies
  for (int i = 0; i <= n; ++i) {
    const double t = kNormalTailMaxT * i / n;
    const double q = normal_upper_tail(t);
    worst_q = std::max(worst_q, rel(q, q_ld(t)));
    if (t > 0.0) {
      worst_c = std::max(worst_c, rel(normal_centre(t, q), c_ld(t)));
    }
  }
  INFO("worst relative error: Q " << worst_q << ", C " << worst_c);
  CHECK(worst_q < kNormalTailRelError);
  CHECK(worst_c < kNormalTailRelError);
  CHECK(worst_q > 1e-13);  // the approximation is not secretly the library call
}

TEST_CASE("C(t) keeps its relative accuracy as t -> 0, Q(t) tends to one half", "[trav][normal]") {
  for (double t = 1e-300; t < 1.0; t *= 1.7) {
    const double q = normal_upper_tail(t);
    INFO("t " << t);
    CHECK(rel(normal_centre(t, q), c_ld(t)) < kNormalTailRelError);
    CHECK(rel(q, q_ld(t)) < kNormalTailRelError);
  }
  CHECK(rel(normal_upper_tail(0.0), 0.5L) < kNormalTailRelError);
  CHECK(normal_centre(0.0, normal_upper_tail(0.0)) == 0.0);
}

TEST_CASE("beyond the range the tail is tiny, finite and never NaN", "[trav][normal]") {
  const double inf = std::numeric_limits<double>::infinity();
  for (double t : {37.0, 37.6, 38.0, 40.0, 1e3, 1e10, 1e154, 1e200, 1e308, inf}) {
    const double q = normal_upper_tail(t);
    INFO("t " << t);
    CHECK(std::isfinite(q));
    CHECK(q >= 0.0);
    CHECK(q < 1e-298);
    CHECK(std::fabs(static_cast<long double>(q) - q_ld(t)) < 1e-310L);
    CHECK(static_cast<float>(q) == 0.0F);
    CHECK(normal_centre(t, q) == 0.5);
  }
}

namespace {

struct Ref {
  long double po;
  long double pt;
  long double amplification;  // (A + B)/(A − B) of the terms P(T) is a difference of
  bool near;                  // the mean is inside the threshold: sums only
};

// P(|N(dz, s2)| > m) and its complement, each from non-cancelling long-double terms.
Ref reference(double dz, double s2, double m) {
  const long double s = std::sqrt(static_cast<long double>(s2));
  const long double d = std::fabs(static_cast<long double>(dz));
  const long double u = (m - d) / s;
  const long double v = (m + d) / s;
  if (u >= 0.0L) {
    return Ref{q_ld(u) + q_ld(v), c_ld(u) + c_ld(v), 1.0L, true};
  }
  const long double a = -u;
  const long double x = a >= 1.0L ? q_ld(a) : c_ld(v);
  const long double y = a >= 1.0L ? q_ld(v) : c_ld(a);
  return Ref{1.0L - (x - y), x - y, (x + y) / (x - y), false};
}

}  // namespace

TEST_CASE("batch step probability: both tails within the stated bound", "[trav][probability]") {
  const double eps = kNormalTailRelError;
  double worst_near = 0.0;
  double worst_far = 0.0;
  for (double m : {0.05, 0.35, 1.0}) {
    for (double sigma = 1e-3; sigma < 30.0; sigma *= 1.05) {
      for (double dz = -4.0; dz <= 4.0; dz += 0.0173) {
        const StepProbability p = step_probability_fast(dz, sigma * sigma, m);
        const Ref r = reference(dz, sigma * sigma, m);
        INFO("dz " << dz << " sigma " << sigma << " m " << m);
        if (r.po < 1e-299L || r.pt < 1e-299L) {
          continue;  // beyond the double range of the tail (checked separately)
        }
        const bool near = r.near;
        const double bound = 2.0 * eps * static_cast<double>(r.amplification) + 1e-15;
        const double e_pt = rel(p.p_flat, r.pt);
        const double e_po = rel(p.p_obstacle, r.po);
        CHECK(e_pt < bound);
        CHECK(e_po < (near ? 2.0 * eps : bound));
        (near ? worst_near : worst_far) = std::max(near ? worst_near : worst_far, e_pt);
      }
    }
  }
  INFO("worst P(T) relative error: mean inside the threshold " << worst_near << ", beyond "
                                                               << worst_far);
  CHECK(worst_near < 2.0 * eps);
}

TEST_CASE("stored as float, the fast and the exact probability differ by at most one ulp",
          "[trav][probability]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> dz(-2.0, 2.0);
  std::uniform_real_distribution<double> lsig(-3.0, 1.0);
  std::size_t differ = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = dz(rng);
    const double s2 = std::pow(10.0, 2.0 * lsig(rng));
    const StepProbability f = step_probability_fast(z, s2, 0.35);
    const StepProbability e = step_probability(z, s2, 0.35);
    for (auto [a, b] : {std::pair{f.p_obstacle, e.p_obstacle}, {f.p_flat, e.p_flat}}) {
      const auto fa = static_cast<float>(a);
      const auto fb = static_cast<float>(b);
      differ += fa != fb ? 1U : 0U;
      if (fa != fb && std::nextafter(fa, fb) != fb) {
        FAIL("dz " << z << " s2 " << s2 << ": " << fa << " vs " << fb);
      }
    }
  }
  CHECK(differ < static_cast<std::size_t>(n) / 100);
}

TEST_CASE("batch step probability: closed forms and limits", "[trav][probability]") {
  const double m = 0.35;
  // Flat ground, P(O) = 1 − erf(m/(σ√2)) (erfc form where it would cancel).
  for (double sigma : {0.01, 0.03, 0.1, 0.35, 2.0, 10.0}) {
    const long double want = std::erfc(static_cast<long double>(m) / sigma * kInvSqrt2);
    CHECK(rel(step_probability_fast(0.0, sigma * sigma, m).p_obstacle, want) < 1e-10);
  }
  CHECK(step_probability_fast(0.2, 0.0, m).p_obstacle == 0.0);
  CHECK(step_probability_fast(0.5, 0.0, m).p_obstacle == 1.0);
  CHECK(step_probability_fast(m, 0.0, m).p_obstacle == 0.5);
  CHECK(step_probability_fast(0.5, 1e-300, m).p_flat == 0.0);
  const StepProbability up = step_probability_fast(0.4, 0.01, m);
  const StepProbability down = step_probability_fast(-0.4, 0.01, m);
  CHECK(up.p_obstacle == down.p_obstacle);
  CHECK(up.p_flat == down.p_flat);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(step_probability_fast(nan, 0.01, m).p_obstacle == 1.0);
  CHECK(step_probability_fast(0.1, inf, m).p_obstacle == 1.0);
  CHECK(step_probability_fast(0.1, -1.0, m).p_obstacle == 1.0);
  CHECK(step_probability_fast(0.1, 0.01, nan).p_obstacle == 1.0);
}

TEST_CASE("batch step probability: no NaN or Inf for any finite input", "[trav][probability]") {
  const double big = std::numeric_limits<double>::max();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double vals[] = {0.0, tiny, 1e-300, 1e-10, 0.35, 1.0, 1e10, 1e300, big};
  auto ok = [](const StepProbability& p) {
    return std::isfinite(p.p_obstacle) && std::isfinite(p.p_flat) && p.p_obstacle >= 0.0 &&
           p.p_obstacle <= 1.0 && p.p_flat >= 0.0 && p.p_flat <= 1.0 &&
           std::fabs(p.p_obstacle + p.p_flat - 1.0) < 1e-9;
  };
  for (double dz : vals) {
    for (double s2 : vals) {
      for (double m : vals) {
        INFO("dz " << dz << " s2 " << s2 << " m " << m);
        CHECK(ok(step_probability_fast(dz, s2, m)));
        CHECK(ok(step_probability_fast(-dz, s2, m)));
      }
    }
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> e(-300.0, 300.0);
  std::uniform_int_distribution<int> sign(0, 1);
  StepBatch b;
  for (int i = 0; i < 200000 / static_cast<int>(kStepBatch); ++i) {
    for (std::size_t k = 0; k < kStepBatch; ++k) {
      b.dz[k] = (sign(rng) != 0 ? 1.0 : -1.0) * std::pow(10.0, e(rng));
      b.sigma2[k] = std::pow(10.0, e(rng));
    }
    const double m = std::pow(10.0, e(rng) / 10.0);
    step_probability_batch(b, m);
    for (std::size_t k = 0; k < kStepBatch; ++k) {
      if (!ok(StepProbability{b.p_obstacle[k], b.p_flat[k]})) {
        FAIL("dz " << b.dz[k] << " s2 " << b.sigma2[k] << " m " << m);
      }
    }
  }
}
