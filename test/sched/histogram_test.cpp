#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "sched/histogram.hpp"

using namespace terrastat::sched;
using terrastat::TimeNs;

TEST_CASE("Histogram bins tile the range without gaps and with bounded width", "[sched][hist]") {
  // Brute force over every bin: edges are contiguous and each bin's width is at most 1/16
  // of its lower edge (above the exact region).
  for (std::size_t b = 0; b + 1 < kHistBins; ++b) {
    REQUIRE(hist_bin_high(b) + 1 == hist_bin_low(b + 1));
    REQUIRE(hist_bin(hist_bin_low(b)) == b);
    REQUIRE(hist_bin(hist_bin_high(b)) == b);
    if (b >= 32) {
      const TimeNs width = hist_bin_high(b) - hist_bin_low(b) + 1;
      REQUIRE(width * 16 <= hist_bin_low(b));
    }
  }
  REQUIRE(hist_bin(-5) == 0);
  REQUIRE(hist_bin(TimeNs{1} << 50) == kHistBins - 1);
}

TEST_CASE("Histogram quantiles agree with the sorted data to within one bin", "[sched][hist]") {
  std::mt19937_64 rng(42);
  std::lognormal_distribution<double> dist(11.0, 1.0);  // ~60 us median, long tail
  auto h = std::make_unique<Histogram>();
  std::vector<TimeNs> values;
  for (int i = 0; i < 20'000; ++i) {
    const auto v = static_cast<TimeNs>(dist(rng));
    values.push_back(v);
    h->add(v);
  }
  std::sort(values.begin(), values.end());
  auto counts = std::make_unique<HistogramCounts>();
  h->snapshot(*counts);
  REQUIRE(counts->total() == values.size());
  for (const double q : {0.5, 0.9, 0.99, 0.999, 1.0}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    const TimeNs exact = values[rank - 1];
    const TimeNs est = counts->quantile(q);
    // Conservative: the estimate is the upper edge of the exact value's bin.
    REQUIRE(est == hist_bin_high(hist_bin(exact)));
    REQUIRE(est >= exact);
    REQUIRE(static_cast<double>(est) <= static_cast<double>(exact) * 1.0625 + 1.0);
  }
  HistogramCounts empty;
  REQUIRE(empty.quantile(0.99) == 0);
}
