#include <catch2/catch.hpp>
#include <cmath>

#include "core/terrain/weight.hpp"

using terrastat::WeightMode;
using terrastat::WeightParams;

TEST_CASE("inverse-variance weight is 1 / (r²(dθ²+dφ²) + σr² + σp²)", "[weight]") {
  WeightParams p;
  p.mode = WeightMode::kInverseVariance;
  p.range_sigma_m = 0.03;
  p.position_sigma_m = 0.04;
  p.mount_sigma_rad = 0.001;
  p.timing_sigma_rad = 0.002;
  const double pitch = 0.01, roll = 0.02, r = 25.0;
  const auto t = terrastat::weight_terms(p, pitch, roll);
  // Hand-expanded: each axis carries mount and timing terms.
  const double dtheta2 = pitch * pitch + 0.001 * 0.001 + 0.002 * 0.002;
  const double dphi2 = roll * roll + 0.001 * 0.001 + 0.002 * 0.002;
  const double var = r * r * (dtheta2 + dphi2) + 0.03 * 0.03 + 0.04 * 0.04;
  CHECK(terrastat::point_weight(t, r * r) == Approx(1.0 / var).epsilon(1e-14));
}

TEST_CASE("paper eq. 5 weight is 1/δs with the same floor", "[weight]") {
  WeightParams p;
  p.mount_sigma_rad = 0.0;  // only the INS attitude term, as the closed form below
  p.timing_sigma_rad = 0.0;
  p.mode = WeightMode::kPaperEq5;
  p.range_sigma_m = 0.0;
  p.position_sigma_m = 0.01;
  const auto t = terrastat::weight_terms(p, 0.0175, 0.0);
  const double r = 10.0;
  const double ds = std::sqrt(r * r * 0.0175 * 0.0175 + 0.01 * 0.01);
  CHECK(terrastat::point_weight(t, r * r) == Approx(1.0 / ds).epsilon(1e-14));
}

TEST_CASE("uniform weight is one and weights stay finite at zero attitude error", "[weight]") {
  WeightParams p;
  p.mode = WeightMode::kUniform;
  CHECK(terrastat::point_weight(terrastat::weight_terms(p, 0.3, 0.3), 1e4) == 1.0);
  p.mode = WeightMode::kInverseVariance;
  const double w = terrastat::point_weight(terrastat::weight_terms(p, 0.0, 0.0), 0.0);
  CHECK(std::isfinite(w));
  // At zero range only the noise floor is left: σ_range² + σ_pos².
  CHECK(w ==
        Approx(1.0 / (p.range_sigma_m * p.range_sigma_m + p.position_sigma_m * p.position_sigma_m))
            .epsilon(1e-14));
}

TEST_CASE("weights fall with range and attitude error", "[weight]") {
  WeightParams p;
  const auto t1 = terrastat::weight_terms(p, 0.01, 0.01);
  const auto t2 = terrastat::weight_terms(p, 0.02, 0.01);
  CHECK(terrastat::point_weight(t1, 100.0) > terrastat::point_weight(t1, 400.0));
  CHECK(terrastat::point_weight(t1, 100.0) > terrastat::point_weight(t2, 100.0));
}

TEST_CASE("weight parameters without a noise floor are refused", "[weight]") {
  WeightParams p;
  p.range_sigma_m = 0.0;
  p.position_sigma_m = 0.0;
  CHECK_FALSE(terrastat::weight_params_valid(p));
  p.mode = WeightMode::kUniform;
  CHECK(terrastat::weight_params_valid(p));
  p.mode = WeightMode::kInverseVariance;
  p.range_sigma_m = std::nan("");
  CHECK_FALSE(terrastat::weight_params_valid(p));
  p.range_sigma_m = -0.1;
  CHECK_FALSE(terrastat::weight_params_valid(p));
}
