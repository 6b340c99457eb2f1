#pragma once
// Fast standard-normal tail Q(t) = P(Z > t) and centre mass C(t) = P(0 < Z < t), t >= 0,
// each with relative error below kNormalTailRelError, in straight-line code (no table, no
// library call, no branch) so a loop over cells vectorises. The traversability grid calls
// them twice per cell where glibc erfc costs 16–19 ns per call (docs/traversability.md).
//
// Q(t) = s · exp(−t²/2 + g(s)), s = 1/(1 + t/3) ∈ (0, 1]. g(s) = ln(Q(t)/s) + t²/2 is smooth
// on [0, 1] (g(0) = −ln(3√(2π)), the Mills-ratio limit), so a degree-15 polynomial fits it
// in absolute error, which is relative error in Q. The coefficients are a Chebyshev fit
// made with mpmath at 40 digits (mpmath.chebyfit on [0, 1]); its maximum error is
// 5.62e-11, checked on 2001 points at 40 digits. Error budget of Q, relative:
//   fit 5.7e-11 + exp (Taylor remainder, below) 4.4e-13 + rounding of −t²/2 (≤ 2⁻⁵³·t²/2,
//   8e-14 at t = 37) + Horner rounding (Σ|c| = 41, ~1e-14)  < 1e-10.
// C(t) for t < 1 is the alternating Maclaurin series of ½erf(t/√2) to t¹⁹: the first omitted
// term, relative to C(t) >= (5/6)·t·φ(0), is below 1.6e-11. For t >= 1, C = ½ − Q with
// Q <= 0.159 < C, so its relative error is below half that of Q.
// Range: the bound holds for 0 <= t <= 37 (Q(37) = 5.7e-300, still a normal double).
// Beyond, Q is below 6e-300 and falls through the subnormals to 0 with an absolute error
// below 1e-310 (0 once stored as float, as the exact value would be), never NaN; t = +inf
// gives Q = 0 and C = ½. For the float outputs only t < 14 matters (Q(14) = 7.8e-45).
#include <bit>
#include <cmath>
#include <cstdint>

namespace terrastat {

inline constexpr double kNormalTailRelError = 1e-10;
inline constexpr double kNormalTailMaxT = 37.0;  // the relative bound holds up to here

namespace normal_detail {

// e^r to r¹⁰ (1/k!), by Estrin's scheme: the same terms as Horner with a dependency
// chain of 4 multiply-adds instead of 10, which is what bounds a vectorised loop.
inline double taylor_exp(double r) noexcept {
  const double e00 = 1.0 + 1.0 * r;
  const double e01 = 0.5 + 1.66666666666666666667e-1 * r;
  const double e02 = 4.16666666666666666667e-2 + 8.33333333333333333333e-3 * r;
  const double e03 = 1.38888888888888888889e-3 + 1.98412698412698412698e-4 * r;
  const double e04 = 2.48015873015873015873e-5 + 2.75573192239858906526e-6 * r;
  const double e05 = 2.75573192239858906526e-7;
  const double r2 = r * r;
  const double e10 = e00 + e01 * r2;
  const double e11 = e02 + e03 * r2;
  const double e12 = e04 + e05 * r2;
  const double r4 = r2 * r2;
  const double e20 = e10 + e11 * r4;
  const double r8 = r4 * r4;
  const double e30 = e20 + e12 * r8;
  return e30;
}

// exp(x) for x <= 0: x = k·ln2 + r, |r| <= ln2/2, 2^k from the exponent bits, e^r by its
// Taylor polynomial to r¹⁰. Remainder relative to e^r: e^(2|r|)·|r|¹¹/11! < 4.4e-13. Below
// k = −1000 the scale is built as 2^(k+64)·2^−64, so results in the subnormal range are
// rounded once (absolute error below 1e-323) instead of being held at a clamp value.
inline double exp_neg(double x) noexcept {
  constexpr double kLog2e = 1.44269504088896340736;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 bits: k·kLn2Hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 6755399441055744.0;         // 1.5·2^52: adding it rounds to integer
  constexpr double kTwoM64 = 5.42101086242752217004e-20;  // 2^−64
  x = x > -745.0 ? x : -745.0;  // e^−745 is below half the smallest subnormal
  double shifted = x * kLog2e + kShifter;
  const double k = shifted - kShifter;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  const double p = taylor_exp(r);
  const bool deep = k < -1000.0;
  shifted += deep ? 64.0 : 0.0;
  // The low bits of `shifted` hold k (two's complement); shifting k + 1023 into the
  // exponent field drops the shifter's own bits. k (+64 when deep) is in [−1011, 0].
  const std::uint64_t bits = (std::bit_cast<std::uint64_t>(shifted) + 1023U) << 52U;
  return p * std::bit_cast<double>(bits) * (deep ? kTwoM64 : 1.0);
}

// g(s) = Σ c_k s^k, k = 0..15 (mpmath.chebyfit, max error 5.62e-11 on [0, 1]), by Estrin's
// scheme (a chain of 4 multiply-adds after the powers of s).
inline double tail_log_ratio(double s) noexcept {
  const double g00 = -2.0175508218559824462 + 0.99999999130572194431 * s;
  const double g01 = 0.38888966739925927656 + 0.11108255216239772077 * s;
  const double g02 = -0.051903689040828356922 - 0.12788255485658589025 * s;
  const double g03 = -0.041446185175766783182 - 0.31957622006428798715 * s;
  const double g04 = 1.3202140287811521309 - 3.3884593313682167434 * s;
  const double g05 = 7.0822946450229072204 - 9.9414471653478937224 * s;
  const double g06 = 8.7822085901901147901 - 4.7409348058289637052 * s;
  const double g07 = 1.4420534037747080831 - 0.19068928571389417824 * s;
  const double s2 = s * s;
  const double g10 = g00 + g01 * s2;
  const double g11 = g02 + g03 * s2;
  const double g12 = g04 + g05 * s2;
  const double g13 = g06 + g07 * s2;
  const double s4 = s2 * s2;
  const double g20 = g10 + g11 * s4;
  const double g21 = g12 + g13 * s4;
  const double s8 = s4 * s4;
  const double g30 = g20 + g21 * s8;
  return g30;
}

// Σ_k φ(0)(−1)^k y^k / (2^k k! (2k+1)), k = 0..9, Estrin's scheme.
inline double centre_poly(double y) noexcept {
  const double c00 = 0.39894228040143267794 - 6.64903800669054463233e-2 * y;
  const double c01 = 9.9735570100358169485e-3 - 1.18732821548045439863e-3 * y;
  const double c02 = 1.15434687616155288756e-4 - 9.44465625950361453456e-6 * y;
  const double c03 = 6.65969351631665127437e-7 - 4.12266741486268888413e-8 * y;
  const double c04 = 2.27352982437280636993e-9 - 1.13011716416192129499e-10 * y;
  const double y2 = y * y;
  const double c10 = c00 + c01 * y2;
  const double c11 = c02 + c03 * y2;
  const double y4 = y2 * y2;
  const double c20 = c10 + c11 * y4;
  const double y8 = y4 * y4;
  const double c30 = c20 + c04 * y8;
  return c30;
}

// ½erf(t/√2) = φ(0)·Σ (−1)^k t^(2k+1) / (2^k k! (2k+1)), k = 0..9, for 0 <= t < 1.
inline double centre_series(double t) noexcept {
  const double y = t * t;
  return t * centre_poly(y);
}

}  // namespace normal_detail

// Q(t) = P(Z > t) for t >= 0 (NaN in, unspecified finite or NaN out: callers filter).
inline double normal_upper_tail(double t) noexcept {
  const double s = 1.0 / (1.0 + t * (1.0 / 3.0));
  const double x = normal_detail::tail_log_ratio(s) - 0.5 * (t * t);
  return s * normal_detail::exp_neg(x);
}

// C(t) = P(0 < Z < t) = ½erf(t/√2) for t >= 0, given q = normal_upper_tail(t).
// Both sides are computed and one is selected: GCC does not if-convert (vectorise) a
// floating-point operation that only one branch would execute (-ftrapping-math).
inline double normal_centre(double t, double q) noexcept {
  const double series = normal_detail::centre_series(t);
  const double rest = 0.5 - q;
  return t < 1.0 ? series : rest;
}

}  // namespace terrastat
