// The rise posterior under the two-part prior (core/trav/step/rise_prior.hpp): a hand-worked
// case, the posterior against a direct numerical integration of prior × likelihood (an
// independent reference: std::exp integrand, no normal tail), the flat-prior limit, the
// extremes, and a mutated formula the comparison must catch (negative control).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/trav/grid/trav_config.hpp"
#include "core/trav/step/rise_prior.hpp"

using namespace terrastat;

namespace {

// P(O) by integrating prior × likelihood over the true rise s on a fine grid (Simpson, step
// h): flat part w·N(s; 0, τ²), the rest (1 − w)/S per metre for s ≥ 0 (the improper tail cut
// where the likelihood is below e^−50). `tau_in_flat` = false is the mutant: the flat part's
// likelihood taken as N(e; 0, v) (τ forgotten), which the real formula must not match.
double integrated_p_obstacle(double e, double v, double dz, const RisePrior& p) {
  const double sigma = std::sqrt(v);
  const double lo = std::min(-12.0 * p.flat_sigma_m, e - 12.0 * sigma);
  const double hi = std::max(dz, e) + 12.0 * sigma;
  const int n = 200000;  // even
  const double h = (hi - lo) / n;
  double num = 0.0;
  double den = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double s = lo + k * h;
    const double wgt = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    const double like = std::exp(-0.5 * (e - s) * (e - s) / v);  // ∝ N(e; s, v)
    const double flat = p.flat_weight / (std::sqrt(2.0 * M_PI) * p.flat_sigma_m) *
                        std::exp(-0.5 * s * s / (p.flat_sigma_m * p.flat_sigma_m));
    const double spread = s >= 0.0 ? (1.0 - p.flat_weight) / p.span_m : 0.0;
    // The flat part is traversable (its mass above Δz_max, 3.5 τ at the default, is
    // ~2e-4 of it: counted as traversable by the formula, so here too).
    num += wgt * like * (s >= dz ? spread : 0.0);
    den += wgt * like * (flat + spread);
  }
  return num / den;
}

// The mutant: τ dropped from the flat part's likelihood.
double mutant_p_obstacle(double e, double v, double dz, const RisePrior& p) {
  const double sigma = std::sqrt(v);
  const double phi_a = 0.5 * std::erfc(-(e - dz) / sigma / std::sqrt(2.0));
  const double phi_b = 0.5 * std::erfc(-e / sigma / std::sqrt(2.0));
  const double c = (1.0 - p.flat_weight) / p.span_m;
  const double f = p.flat_weight / std::sqrt(2.0 * M_PI * v) * std::exp(-0.5 * e * e / v);
  return c * phi_a / (f + c * phi_b);
}

}  // namespace

TEST_CASE("rise posterior: a hand-worked far flat cell", "[trav][prior]") {
  // The diagnosed case (docs/reproduction.md §6): two single-return cells 30 m out, seen by
  // different poses, measured rise 0.58 m with σ 0.272 m. Flat prior: P(O) = Q(−0.846) =
  // 0.8011. With w = 0.95, τ = 0.1, S = 3: c = 0.05/3; Φ(a) = 0.801109, Φ(b) = Φ(2.1324);
  // F = 0.95·N(0.58; 0, 0.083984) = 0.17650; P(O) = c·Φ(a)/(F + c·Φ(b)) = 0.069219 (by hand
  // with Python's math.erfc; 1e-6: five digits of the hand value).
  const RisePrior p{0.95, 0.10, 3.0};
  const StepTail t = rise_posterior(0.58, 0.272 * 0.272, 0.35, p);
  CHECK(t.p_obstacle == Approx(0.0692189).margin(1e-6));
  CHECK(t.p_flat == Approx(0.9307811).margin(1e-6));
  CHECK(rise_probability(0.58, 0.272 * 0.272, 0.35).p_obstacle == Approx(0.8011088).margin(1e-6));
}

TEST_CASE("rise posterior equals prior × likelihood integrated, and catches a mutant",
          "[trav][prior]") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ue(-0.3, 1.5);
  std::uniform_real_distribution<double> us(0.01, 0.35);
  std::uniform_real_distribution<double> uw(0.5, 0.99);
  int mutant_caught = 0;
  const int cases = 200;
  for (int k = 0; k < cases; ++k) {
    const double e = ue(rng);
    const double sigma = us(rng);
    const RisePrior p{uw(rng), 0.05 + 0.1 * (k % 3), k % 2 == 0 ? 3.0 : 1.0};
    const double ref = integrated_p_obstacle(e, sigma * sigma, 0.35, p);
    const StepTail t = rise_posterior(e, sigma * sigma, 0.35, p);
    INFO("e " << e << " sigma " << sigma << " w " << p.flat_weight << " ref " << ref);
    // 2e-4 absolute: the formula counts the flat part's mass above Δz_max as traversable,
    // as the reference does; what is left is Simpson's error (< 1e-8 at this step) and the
    // tail's 1e-10: 2e-4 leaves room only for a wrong term, which moves P(O) by 1e-2 or more.
    CHECK(t.p_obstacle == Approx(ref).margin(2e-4));
    CHECK(t.p_obstacle + t.p_flat == Approx(1.0).margin(1e-12));
    mutant_caught += std::fabs(mutant_p_obstacle(e, sigma * sigma, 0.35, p) - ref) > 2e-4 ? 1 : 0;
  }
  // The negative control: the same comparison rejects the mutant on most cases (it agrees
  // only where the flat part does not matter: e far from 0 or σ ≫ τ).
  CHECK(mutant_caught > cases / 2);
}

TEST_CASE("rise posterior: limits and extremes", "[trav][prior]") {
  const RisePrior p{0.95, 0.10, 3.0};
  // Precise data: a 1 m wall is an obstacle, flat ground is free, both resolved near 0.
  const StepTail wall = rise_posterior(1.0, 0.02 * 0.02, 0.35, p);
  CHECK(wall.p_obstacle > 1.0 - 1e-12);
  CHECK(wall.p_flat > 0.0);
  CHECK(wall.p_flat < 1e-12);
  const StepTail ground = rise_posterior(0.01, 0.02 * 0.02, 0.35, p);
  CHECK(ground.p_obstacle < 1e-12);
  CHECK(ground.p_obstacle > 0.0);
  // Far below 0 every term underflows: flat, never NaN.
  const StepTail fall = rise_posterior(-50.0, 1e-4, 0.35, p);
  CHECK(fall.p_obstacle == 0.0);
  CHECK(fall.p_flat == 1.0);
  // Non-finite input is an obstacle; v = 0 is rise_probability's limit.
  CHECK(rise_posterior(NAN, 0.01, 0.35, p).p_obstacle == 1.0);
  CHECK(rise_posterior(0.5, INFINITY, 0.35, p).p_obstacle == 1.0);
  CHECK(rise_posterior(0.5, 0.0, 0.35, p).p_obstacle == 1.0);
  // A flat weight of 0 with a span far above the rise is the flat prior on s ≥ 0:
  // Q(u)/Φ(e/σ), which for e ≫ σ is rise_probability.
  const RisePrior none{0.0, 0.10, 100.0};
  CHECK(rise_posterior(0.6, 0.01, 0.35, none).p_obstacle ==
        Approx(rise_probability(0.6, 0.01, 0.35).p_obstacle /
               (1.0 - 0.5 * std::erfc(6.0 / std::sqrt(2.0))))
            .margin(1e-9));
  // A noisy rise above Δz_max: the flat prior keeps it above ½ however noisy it is; with the
  // prior, a rise the noise explains stays flat, and a precise one is still an obstacle.
  const double sure = rise_posterior(0.6, 0.05 * 0.05, 0.35, p).p_obstacle;
  const double unsure = rise_posterior(0.6, 0.25 * 0.25, 0.35, p).p_obstacle;
  CHECK(sure > 0.99);
  CHECK(unsure < 0.5);
  CHECK(rise_probability(0.6, 0.25 * 0.25, 0.35).p_obstacle > 0.5);
}

TEST_CASE("rise prior: the configuration is checked", "[trav][prior]") {
  TravConfig c;
  CHECK(check_config(c) == nullptr);  // the shipped default (0.95, 0.05 m, 3 m)
  c.rise_prior_flat_weight = 0.0;     // the flat prior: allowed
  CHECK(check_config(c) == nullptr);
  c.rise_prior_flat_weight = 1.0;  // no mass left for any rise: refused
  CHECK(check_config(c) != nullptr);
  c = TravConfig{};
  c.rise_prior_flat_sigma_m = 0.0;
  CHECK(check_config(c) != nullptr);
  c = TravConfig{};
  c.rise_prior_span_m = -1.0;
  CHECK(check_config(c) != nullptr);
  c = TravConfig{};
  c.rise_prior_flat_weight = NAN;
  CHECK(check_config(c) != nullptr);
}
