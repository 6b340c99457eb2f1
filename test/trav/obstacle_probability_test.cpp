// Closed forms for P(O) and P(T) (paper eq. 16–18), against long-double references that
// share no code with the implementation.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/trav/step/obstacle_probability.hpp"

using terrastat::step_probability;

namespace {

long double upper_tail_ld(long double x) { return 0.5L * std::erfc(x / std::sqrt(2.0L)); }
long double phi_ld(long double x) { return 1.0L - upper_tail_ld(x); }

double rel_err(double got, long double want) {
  return static_cast<double>(std::fabs((static_cast<long double>(got) - want) / want));
}

}  // namespace

TEST_CASE("flat ground: P(O) = 1 - erf(dz_max / (sigma sqrt 2))", "[trav][probability]") {
  const double m = 0.35;
  for (double sigma : {0.01, 0.03, 0.1, 0.2, 0.35, 0.7, 2.0, 10.0}) {
    const auto p = step_probability(0.0, sigma * sigma, m);
    const long double want =
        1.0L - std::erf(static_cast<long double>(m) / (sigma * std::sqrt(2.0L)));
    // 1 − erf is only a fair reference where it does not cancel; the erfc form elsewhere.
    const long double ref =
        want > 1e-6L ? want : std::erfc(static_cast<long double>(m) / (sigma * std::sqrt(2.0L)));
    CHECK(rel_err(p.p_obstacle, ref) < 1e-12);
    CHECK(rel_err(p.p_flat, 1.0L - ref) < 1e-12);
  }
}

TEST_CASE("the paper's printed form P(T) = Phi(z+) - Phi(z-) holds", "[trav][probability]") {
  const double m = 0.35;
  for (double dz : {0.0, 0.1, 0.3, 0.35, 0.4, 0.7, 1.5}) {
    for (double sigma : {0.05, 0.1, 0.3, 1.0}) {
      const auto p = step_probability(dz, sigma * sigma, m);
      const long double pt = phi_ld((static_cast<long double>(dz) + m) / sigma) -
                             phi_ld((static_cast<long double>(dz) - m) / sigma);
      INFO("dz " << dz << " sigma " << sigma);
      CHECK(std::fabs(static_cast<long double>(p.p_flat) - pt) < 1e-14L);
      CHECK(std::fabs(static_cast<long double>(p.p_obstacle) - (1.0L - pt)) < 1e-14L);
    }
  }
}

TEST_CASE("a step at the threshold is an even bet plus the far tail", "[trav][probability]") {
  const double m = 0.35;
  const double sigma = 0.2;
  const auto p = step_probability(m, sigma * sigma, m);
  const long double want = 0.5L + upper_tail_ld(2.0L * m / sigma);
  CHECK(rel_err(p.p_obstacle, want) < 1e-14);
}

TEST_CASE("positive and negative steps are the same hazard", "[trav][probability]") {
  for (double dz : {0.05, 0.3, 0.35, 0.9}) {
    const auto up = step_probability(dz, 0.01, 0.35);
    const auto down = step_probability(-dz, 0.01, 0.35);
    CHECK(up.p_obstacle == down.p_obstacle);
    CHECK(up.p_flat == down.p_flat);
  }
}

TEST_CASE("both tails stay resolved", "[trav][probability]") {
  const double m = 0.35;
  SECTION("well-measured flat ground: P(O) tiny but exact") {
    const double sigma = m / 10.0;  // 10 sigma to the edge
    const auto p = step_probability(0.0, sigma * sigma, m);
    CHECK(p.p_obstacle > 0.0);
    CHECK(rel_err(p.p_obstacle, 2.0L * upper_tail_ld(10.0L)) < 1e-12);
  }
  SECTION("well-measured wall: P(T) tiny but exact") {
    const double sigma = 0.02;
    const double dz = m + 10.0 * sigma;
    const auto p = step_probability(dz, sigma * sigma, m);
    const long double want = upper_tail_ld(10.0L) - upper_tail_ld((dz + m) / sigma);
    CHECK(p.p_flat > 0.0);
    CHECK(rel_err(p.p_flat, want) < 1e-10);
  }
  SECTION("sigma -> 0 gives the deterministic answer") {
    CHECK(step_probability(0.2, 0.0, m).p_obstacle == 0.0);
    CHECK(step_probability(0.5, 0.0, m).p_obstacle == 1.0);
    CHECK(step_probability(m, 0.0, m).p_obstacle == 0.5);
    CHECK(step_probability(0.2, 1e-300, m).p_obstacle == 0.0);
    CHECK(step_probability(0.5, 1e-300, m).p_flat == 0.0);
  }
  SECTION("sigma large: P(T) -> 2 m phi(0) / sigma, P(O) -> 1") {
    const double sigma = 1e4;
    const auto p = step_probability(0.0, sigma * sigma, m);
    const long double want = 2.0L * m / (sigma * std::sqrt(2.0L * 3.14159265358979323846L));
    CHECK(rel_err(p.p_flat, want) < 1e-6);
    CHECK(p.p_obstacle < 1.0);
    CHECK(p.p_obstacle > 0.9999);
  }
}

TEST_CASE("no NaN or Inf for any finite input", "[trav][probability]") {
  const double big = std::numeric_limits<double>::max();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double vals[] = {0.0, tiny, 1e-300, 1e-10, 0.35, 1.0, 1e10, 1e300, big};
  auto ok = [](const terrastat::StepProbability& p) {
    return std::isfinite(p.p_obstacle) && std::isfinite(p.p_flat) && p.p_obstacle >= 0.0 &&
           p.p_obstacle <= 1.0 && p.p_flat >= 0.0 && p.p_flat <= 1.0 &&
           std::fabs(p.p_obstacle + p.p_flat - 1.0) < 1e-12;
  };
  for (double dz : vals) {
    for (double s2 : vals) {
      for (double m : vals) {
        INFO("dz " << dz << " s2 " << s2 << " m " << m);
        CHECK(ok(step_probability(dz, s2, m)));
        CHECK(ok(step_probability(-dz, s2, m)));
      }
    }
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> e(-300.0, 300.0);
  std::uniform_int_distribution<int> sign(0, 1);
  for (int i = 0; i < 200000; ++i) {
    const double dz = (sign(rng) != 0 ? 1.0 : -1.0) * std::pow(10.0, e(rng));
    const double s2 = std::pow(10.0, e(rng));
    const double m = std::pow(10.0, e(rng) / 10.0);
    const auto p = step_probability(dz, s2, m);
    if (!ok(p)) {
      FAIL("dz " << dz << " s2 " << s2 << " m " << m);
    }
  }
  // Non-finite input is refused conservatively, not propagated.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(step_probability(nan, 0.01, 0.35).p_obstacle == 1.0);
  CHECK(step_probability(0.1, inf, 0.35).p_obstacle == 1.0);
  CHECK(step_probability(0.1, -1.0, 0.35).p_obstacle == 1.0);
}
