// The one floor division (core/common/floor_div.hpp) against floating-point floor, which is
// exact for the small operands used here.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "core/common/floor_div.hpp"
#include "core/common/time.hpp"

using terrastat::floor_div;
using terrastat::floor_mod;
using terrastat::kNsPerS;
using terrastat::TimeNs;

TEST_CASE("floor_div and floor_mod agree with floating-point floor", "[time]") {
  // |a|, |b| < 2^20: exact in double, so std::floor of the quotient is an exact reference.
  for (std::int32_t a = -300; a <= 300; a += 7) {
    for (const std::int32_t b : {-13, -4, -1, 1, 3, 8, 150}) {
      const auto q = static_cast<std::int32_t>(std::floor(static_cast<double>(a) / b));
      CHECK(floor_div(a, b) == q);
      CHECK(floor_mod(a, b) == a - q * b);
      const TimeNs a64 = TimeNs{a} * kNsPerS;
      CHECK(floor_div(a64, TimeNs{b} * kNsPerS) == q);
    }
  }
  // A window of 150 cells: every index lands in [0, 150), also west/south of the origin.
  CHECK(floor_mod(-1, 150) == 149);
  CHECK(floor_mod(-150, 150) == 0);
  CHECK(floor_div(-1, 150) == -1);
  static_assert(floor_div(-7, 2) == -4 && floor_div(7, -2) == -4 && floor_div(-7, -2) == 3);
  // Negative control: truncating division is what the helper exists to avoid.
  CHECK(-7 / 2 != floor_div(-7, 2));
}
