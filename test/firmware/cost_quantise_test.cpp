// The published cost quantisation (pipeline/cost_snapshot.cpp: round(P(O) * 250), halves
// away from zero, P clamped to [0, 1]) against libm's lround, which it replaced on the
// snapshot's path: every float within 64 ulps of each rounding boundary (k + 0.5) / 250,
// a million evenly spaced probabilities, and the values outside [0, 1] (negative, above 1,
// infinities, NaN). Bit-identical: the snapshot hash constant of firmware_replay_test holds
// either way. Negative control: rounding halves to even (nearbyint) is seen as different.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "pipeline/cost_snapshot.hpp"

namespace {

using terrastat::TravCell;
using terrastat::TravState;

std::uint8_t reference(float p) {  // the code it replaced
  p = p < 0.0F ? 0.0F : (p > 1.0F ? 1.0F : p);
  return static_cast<std::uint8_t>(std::lround(p * 250.0F));
}

std::uint8_t quantised(float p) {
  TravCell c;
  c.state = TravState::kKnown;
  c.p_obstacle = p;
  return terrastat::pipeline::quantise_cost(c);
}

}  // namespace

TEST_CASE("the snapshot's cost quantisation equals lround bit for bit", "[firmware]") {
  std::size_t checked = 0;
  std::size_t differ = 0;
  std::size_t half_even_differs = 0;
  const auto check = [&](float p) {
    ++checked;
    differ += quantised(p) != reference(p) ? 1U : 0U;
    const float x = (p < 0.0F ? 0.0F : (p > 1.0F ? 1.0F : p)) * 250.0F;
    half_even_differs += static_cast<std::uint8_t>(std::nearbyint(x)) != reference(p) ? 1U : 0U;
  };
  for (int k = 0; k < 250; ++k) {
    float p = static_cast<float>((k + 0.5) / 250.0);
    for (int i = 0; i < 64; ++i) {
      p = std::nextafter(p, 0.0F);
    }
    for (int i = 0; i < 129; ++i) {
      check(p);
      p = std::nextafter(p, 2.0F);
    }
  }
  for (int i = 0; i <= 1 << 20; ++i) {
    check(static_cast<float>(i) / static_cast<float>(1 << 20));
  }
  for (const float p :
       {-0.0F, -1e-30F, -1.0F, 1.0F, 1.0000001F, 7.0F, std::numeric_limits<float>::infinity(),
        -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::denorm_min()}) {
    check(p);
  }
  CHECK(differ == 0);
  CHECK(checked > 1'000'000);
  // Control: a rounding that differs only at the halves is caught by these inputs.
  CHECK(half_even_differs > 0);
  // NaN (never a known cell's P(O), but not undefined either): no cost, as lround gave 0.
  CHECK(quantised(std::numeric_limits<float>::quiet_NaN()) == 0);
  TravCell unknown;
  CHECK(terrastat::pipeline::quantise_cost(unknown) == terrastat::pipeline::kCostUnknown);
}
