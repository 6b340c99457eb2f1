#pragma once
// Fixed-size log-linear histogram of non-negative nanosecond durations (execution time,
// response time, release jitter). Values below 32 ns get exact bins; above, each power of
// two is split into 16 bins, so a bin's width is at most 1/16 of its lower edge and a
// percentile read from it overstates the true value by less than 6.25 %. 592 bins cover
// 0 .. 2^40 ns (18 minutes); larger values land in the top bin and are counted as clamped.
//
// One writer (the task's own thread) updates it with relaxed load+store increments; any
// thread may read it. A reader may see a bin count and the total from slightly different
// moments: each number is exact, the set is not a single instant, which is what an audit
// read while the system runs can honestly promise.
#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "core/common/time.hpp"

namespace terrastat::sched {

inline constexpr std::size_t kHistSubBits = 4;
inline constexpr std::size_t kHistSub = std::size_t{1} << kHistSubBits;  // bins per octave
inline constexpr std::size_t kHistMaxBits = 40;
inline constexpr std::size_t kHistBins = (kHistMaxBits - kHistSubBits + 1) * kHistSub;

// Bin of a value (negative values, which only a broken clock produces, go to bin 0 and are
// counted separately by the caller).
constexpr std::size_t hist_bin(TimeNs value) noexcept {
  if (value < static_cast<TimeNs>(kHistSub)) {
    return value < 0 ? 0 : static_cast<std::size_t>(value);
  }
  const auto v = static_cast<std::uint64_t>(value);
  const auto msb = static_cast<std::size_t>(std::bit_width(v)) - 1;
  if (msb >= kHistMaxBits) {
    return kHistBins - 1;
  }
  const std::size_t sub = static_cast<std::size_t>(v >> (msb - kHistSubBits)) & (kHistSub - 1);
  return (msb - kHistSubBits + 1) * kHistSub + sub;
}

// Smallest value that falls in `bin`.
constexpr TimeNs hist_bin_low(std::size_t bin) noexcept {
  if (bin < kHistSub) {
    return static_cast<TimeNs>(bin);
  }
  const std::size_t msb = bin / kHistSub + kHistSubBits - 1;
  const std::size_t sub = bin % kHistSub;
  return static_cast<TimeNs>((kHistSub + sub) << (msb - kHistSubBits));
}

// Largest value that falls in `bin` (the top bin also holds everything clamped into it).
constexpr TimeNs hist_bin_high(std::size_t bin) noexcept {
  return bin + 1 < kHistBins ? hist_bin_low(bin + 1) - 1 : hist_bin_low(bin);
}

static_assert(hist_bin(31) == 31 && hist_bin(32) == 32 && hist_bin(33) == 32);
static_assert(hist_bin_low(hist_bin(1'000'000)) <= 1'000'000);
static_assert(hist_bin_high(hist_bin(1'000'000)) >= 1'000'000);

// Plain counts, as read out of the live histogram or from the audit log.
struct HistogramCounts {
  std::array<std::uint32_t, kHistBins> bins{};

  [[nodiscard]] std::uint64_t total() const noexcept;
  // Upper edge of the bin holding the q-quantile (0 < q <= 1): a conservative percentile.
  // 0 when empty.
  [[nodiscard]] TimeNs quantile(double q) const noexcept;
};

class Histogram {
 public:
  void add(TimeNs value) noexcept {
    std::atomic<std::uint32_t>& bin = bins_[hist_bin(value)];
    const std::uint32_t n = bin.load(std::memory_order_relaxed);
    if (n != UINT32_MAX) {  // saturate rather than wrap; 4e9 jobs is 50 days at 1 kHz
      bin.store(n + 1, std::memory_order_relaxed);
    }
  }

  void snapshot(HistogramCounts& out) const noexcept {
    for (std::size_t i = 0; i < kHistBins; ++i) {
      out.bins[i] = bins_[i].load(std::memory_order_relaxed);
    }
  }

  void clear() noexcept {
    for (auto& b : bins_) {
      b.store(0, std::memory_order_relaxed);
    }
  }

 private:
  std::array<std::atomic<std::uint32_t>, kHistBins> bins_{};
};

}  // namespace terrastat::sched
