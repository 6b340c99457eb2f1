#pragma once
// Floor division and non-negative modulo for signed integers (C++'s / and % truncate toward
// zero). One definition for every caller: map cell indices (int32, negative west/south of the
// origin) and clock arithmetic (int64 nanoseconds before an epoch or an hour boundary).
#include <concepts>

namespace terrastat {

// floor(a / b) for b != 0 (b == 0 is undefined, as for /). Exact: no floating point.
template <std::signed_integral T>
constexpr T floor_div(T a, T b) noexcept {
  const T q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? static_cast<T>(q - 1) : q;
}

// a - floor_div(a, b) * b: in [0, b) for b > 0 whatever the sign of a.
template <std::signed_integral T>
constexpr T floor_mod(T a, T b) noexcept {
  return static_cast<T>(a - floor_div(a, b) * b);
}

}  // namespace terrastat
