#include "sched/histogram.hpp"

#include <cmath>

namespace terrastat::sched {

std::uint64_t HistogramCounts::total() const noexcept {
  std::uint64_t sum = 0;
  for (const std::uint32_t n : bins) {
    sum += n;
  }
  return sum;
}

TimeNs HistogramCounts::quantile(double q) const noexcept {
  const std::uint64_t n = total();
  if (n == 0) {
    return 0;
  }
  // Rank of the q-quantile, 1-based, rounded up: the smallest value with at least q*n
  // observations at or below it.
  const double want = std::ceil(q * static_cast<double>(n));
  const auto rank = want < 1.0 ? std::uint64_t{1} : static_cast<std::uint64_t>(want);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kHistBins; ++i) {
    seen += bins[i];
    if (seen >= rank) {
      return hist_bin_high(i);
    }
  }
  return hist_bin_high(kHistBins - 1);
}

}  // namespace terrastat::sched
