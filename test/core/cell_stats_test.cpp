// Cell moments against a brute-force two-pass weighted mean/variance in long double.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "core/terrain/cell_stats.hpp"

namespace {

struct Sample {
  double z;
  double w;
};

struct TwoPass {
  long double sw = 0, mean = 0, var = 0, swz = 0, swz2 = 0;
};

TwoPass two_pass(const std::vector<Sample>& s) {
  TwoPass r;
  for (const auto& x : s) {
    r.sw += x.w;
    r.swz += static_cast<long double>(x.w) * x.z;
    r.swz2 += static_cast<long double>(x.w) * x.z * x.z;
  }
  r.mean = r.swz / r.sw;
  long double m2 = 0;
  for (const auto& x : s) {
    const long double d = x.z - r.mean;
    m2 += x.w * d * d;
  }
  r.var = m2 / r.sw;
  return r;
}

std::vector<Sample> random_samples(std::mt19937_64& rng, int n, double offset, double spread) {
  std::normal_distribution<double> z(offset, spread);
  std::uniform_real_distribution<double> w(0.1, 10.0);
  std::vector<Sample> s;
  s.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    s.push_back({z(rng), w(rng)});
  }
  return s;
}

terrastat::CellStats accumulate(const std::vector<Sample>& s) {
  terrastat::CellStats c;
  for (const auto& x : s) {
    c.add(x.z, x.w);
  }
  return c;
}

double rel(long double a, long double b) {
  return static_cast<double>(std::fabs(a - b) / std::fabs(b));
}

}  // namespace

TEST_CASE("cell mean and variance match a two-pass reference", "[cell]") {
  std::mt19937_64 rng(42);
  for (const double offset : {0.0, 3.5, -250.0, 1000.0, 4000.0}) {
    for (const double spread : {0.001, 0.01, 0.3}) {
      for (const int n : {2, 7, 100, 5000}) {
        const auto s = random_samples(rng, n, offset, spread);
        const auto c = accumulate(s);
        const auto ref = two_pass(s);
        INFO("offset " << offset << " spread " << spread << " n " << n);
        CHECK(c.n == static_cast<std::uint32_t>(n));
        CHECK(rel(c.sw, ref.sw) <= 1e-12);
        CHECK(std::fabs(c.mean() - static_cast<double>(ref.mean)) <=
              1e-12 * (1 + std::fabs(offset)));
        CHECK(rel(c.variance(), ref.var) <= 1e-6);
      }
    }
  }
}

TEST_CASE("1000 m elevations with 1 mm spread keep their variance", "[cell]") {
  std::mt19937_64 rng(7);
  const auto s = random_samples(rng, 20000, 1000.0, 0.001);
  const auto c = accumulate(s);
  const auto ref = two_pass(s);
  CHECK(rel(c.variance(), ref.var) <= 1e-6);
  // The paper's computing form in double misses the 1e-6 requirement (why the reference
  // form exists):
  const long double naive = (ref.sw * ref.swz2 - ref.swz * ref.swz) / (ref.sw * ref.sw);
  const double dsw = static_cast<double>(ref.sw), dswz = static_cast<double>(ref.swz),
               dswz2 = static_cast<double>(ref.swz2);
  const double naive_double = (dsw * dswz2 - dswz * dswz) / (dsw * dsw);
  CHECK(rel(naive, ref.var) <= 1e-3);
  CHECK(rel(naive_double, ref.var) > 1e-6);
}

TEST_CASE("the paper's sums are recovered from the reference form", "[cell]") {
  std::mt19937_64 rng(3);
  const auto s = random_samples(rng, 300, 12.0, 0.2);
  const auto raw = accumulate(s).raw();
  const auto ref = two_pass(s);
  CHECK(rel(raw.sw, ref.sw) <= 1e-13);
  CHECK(rel(raw.swz, ref.swz) <= 1e-13);
  CHECK(rel(raw.swz2, ref.swz2) <= 1e-13);
}

TEST_CASE("merge equals accumulating both batches in one cell", "[cell]") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const auto a = random_samples(rng, 1 + trial % 17, 1000.0 + trial * 0.01, 0.002);
    const auto b = random_samples(rng, 1 + trial % 5, 1000.05, 0.004);
    auto both = a;
    both.insert(both.end(), b.begin(), b.end());
    auto m = accumulate(a);
    m.merge(accumulate(b));
    const auto ref = two_pass(both);
    CHECK(m.n == both.size());
    CHECK(rel(m.sw, ref.sw) <= 1e-12);
    CHECK(std::fabs(m.mean() - static_cast<double>(ref.mean)) <= 1e-9);
    CHECK(rel(m.variance(), ref.var) <= 1e-6);
  }
}

TEST_CASE("merging with an empty cell is the identity", "[cell]") {
  terrastat::CellStats a;
  a.add(2.0, 1.5);
  a.add(2.2, 0.5);
  terrastat::CellStats e;
  auto x = a;
  x.merge(e);
  CHECK(x.sw == a.sw);
  CHECK(x.mean() == a.mean());
  e.merge(a);
  CHECK(e.variance() == a.variance());
}

TEST_CASE("a single return has zero spread and its own elevation", "[cell]") {
  terrastat::CellStats c;
  c.add(-12.345, 3.0);
  CHECK(c.mean() == Approx(-12.345).margin(1e-12));
  CHECK(c.variance() == 0.0);
}

// The count saturates instead of wrapping to 0 (which would read as an empty cell, and the
// next return would reset the reference height under the existing sums). A wrapping `++n`
// fails the second check.
TEST_CASE("the return count saturates at its maximum", "[cell]") {
  terrastat::CellStats c;
  c.add(1.0, 1.0);
  c.n = UINT32_MAX - 1;
  c.add(1.1, 1.0);
  CHECK(c.n == UINT32_MAX);
  c.add(1.2, 1.0);
  CHECK(c.n == UINT32_MAX);
  CHECK_FALSE(c.empty());
  CHECK(c.zref == 1.0F);  // the reference height stays the first return's
  CHECK(c.sw == 3.0);
}
