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
  if (gap < 0 && -gap <= kReorderWindowNs) {
    ++counters_.out_of_order;
    return false;
  }
  if (gap < 0 || gap >= kSilenceNs) {
    return consider_jump(t, gap < 0);
  }
  jump_pending_ = false;  // the old timeline is alive: whatever was pending was strays
  const double period = period_ns();
  if (period > 0.0 && static_cast<double>(gap) > 1.5 * period) {
    counters_.lost_packets +=
        static_cast<std::uint64_t>(std::llround(static_cast<double>(gap) / period)) - 1U;
  }
  learn(gap);
  last_ = t;
  ++counters_.accepted;
  return true;
}

bool PacketOrderCheck::consider_jump(GpsNs t, bool back) noexcept {
  // The candidate timeline continues when this stamp follows its last one as a live stream
  // would (later, within the reorder window); anything else starts a new candidate.
  if (jump_pending_ && t > jump_last_ && t.ns - jump_last_.ns <= kReorderWindowNs) {
    jump_last_ = t;
    if (t.ns - jump_first_.ns >= kConfirmNs) {
      jump_pending_ = false;
      ++(back ? counters_.clock_jumps_back : counters_.silences);
      last_ = t;
      ++counters_.accepted;
      return true;
    }
  } else {
    jump_pending_ = true;
    jump_first_ = t;
    jump_last_ = t;
  }
  ++counters_.held_at_jump;
  return false;
}

}  // namespace terrastat::pipeline
