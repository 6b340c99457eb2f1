#include "pipeline/packet_order.hpp"

#include <cmath>

namespace terrastat::pipeline {

void PacketOrderCheck::learn(TimeNs gap) noexcept {
  // A gap well under the smallest so far means the earlier "smallest" spanned lost packets:
  // what was averaged is dropped and learning restarts from this one.
  if (min_gap_ns_ == 0 || 3 * gap < 2 * min_gap_ns_) {
    min_gap_ns_ = gap;
    period_sum_ns_ = gap;
    period_count_ = 1;
    return;
  }
  if (gap < min_gap_ns_) {
    min_gap_ns_ = gap;
  }
  if (2 * gap <= 3 * min_gap_ns_) {
    period_sum_ns_ += gap;
    ++period_count_;
    // Halved (the mean kept) long before the sum could overflow: 2^20 gaps of up to 1 s.
    if (period_count_ >= (std::int64_t{1} << 20)) {
      period_sum_ns_ /= 2;
      period_count_ /= 2;
    }
  }
}

bool PacketOrderCheck::admit(GpsNs t) noexcept {
  if (!have_last_) {
    have_last_ = true;
    last_ = t;
    ++counters_.accepted;
    return true;
  }
  const TimeNs gap = t.ns - last_.ns;
  if (gap == 0) {
    ++counters_.duplicates;
    return false;
  }
  if (gap < 0) {
    if (-gap <= kReorderWindowNs) {
      ++counters_.out_of_order;
      return false;
    }
    ++counters_.clock_jumps_back;
    last_ = t;
    ++counters_.accepted;
    return true;
  }
  if (gap >= kSilenceNs) {
    ++counters_.silences;
  } else {
    const double period = period_ns();
    if (period > 0.0 && static_cast<double>(gap) > 1.5 * period) {
      counters_.lost_packets +=
          static_cast<std::uint64_t>(std::llround(static_cast<double>(gap) / period)) - 1U;
    }
    learn(gap);
  }
  last_ = t;
  ++counters_.accepted;
  return true;
}

}  // namespace terrastat::pipeline
