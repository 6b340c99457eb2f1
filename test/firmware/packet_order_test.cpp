// pipeline/packet_order: the lidar packet order check against streams built here with known
// faults, each count worked out from the construction (not from the code under test).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "pipeline/packet_order.hpp"

namespace {

using terrastat::pipeline::GpsNs;
using terrastat::pipeline::PacketOrderCheck;

// A VLP-16's stamps: 1327.2 µs apart, as the sensor writes them, rounded to its 1 µs field.
constexpr double kPeriodUs = 1327.2;
constexpr terrastat::TimeNs kStartNs = 1'000'000'000'000;

GpsNs stamp(int k) {
  const std::int64_t us = std::llround(static_cast<double>(k) * kPeriodUs);
  return GpsNs{kStartNs + us * 1000};
}

// Packets from `from` on that a confirming check holds: those stamped less than kConfirmNs
// after the first of them (the construction's own stamps, counted here).
std::uint64_t held_from(int from) {
  std::uint64_t n = 0;
  while (stamp(from + static_cast<int>(n)).ns - stamp(from).ns < PacketOrderCheck::kConfirmNs) {
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("a clean stream passes whole and the period is learned", "[packet_order]") {
  PacketOrderCheck c;
  constexpr int kN = 2000;
  for (int k = 0; k < kN; ++k) {
    REQUIRE(c.admit(stamp(k)));
  }
  const auto& n = c.counters();
  CHECK(n.accepted == kN);
  CHECK(n.duplicates == 0);
  CHECK(n.out_of_order == 0);
  CHECK(n.lost_packets == 0);
  CHECK(n.silences == 0);
  CHECK(n.clock_jumps_back == 0);
  // The mean of gaps between stamps rounded to 1 µs: the rounding telescopes, so the mean is
  // the true period within 1 µs / (kN - 1), i.e. under 1 ns.
  CHECK(c.period_ns() == Approx(kPeriodUs * 1000.0).margin(1.0));
}

TEST_CASE("losses, repeats and overtaken packets, each counted as built", "[packet_order]") {
  // Over 1000 packets, every 20th (not a multiple of 100) is lost, the 7th of each hundred is
  // sent twice, and the 50th and 51st of each hundred are swapped. The patterns never touch
  // the same packet or a neighbour of another's, so each fault's effect is its own:
  //   lost k in a row: the next gap spans k+1 periods → k lost;
  //   a repeat: one duplicate;
  //   a swap (51 before 50): 51 arrives a period late → 1 counted lost (it cannot be told
  //   from a loss until 50 comes), then 50 arrives behind 51 → one overtaken, dropped.
  PacketOrderCheck c;
  std::uint64_t lost = 0;
  std::uint64_t repeats = 0;
  std::uint64_t swaps = 0;
  std::uint64_t sent_fresh = 0;
  for (int k = 0; k < 1000; ++k) {
    const int r = k % 100;
    if (r == 50) {
      REQUIRE(c.admit(stamp(k + 1)));
      CHECK_FALSE(c.admit(stamp(k)));
      ++swaps;
      ++sent_fresh;  // 51 is accepted; 50 is not
      ++k;           // 51 done
      continue;
    }
    if (k % 20 == 0 && r != 0) {
      ++lost;
      continue;
    }
    REQUIRE(c.admit(stamp(k)));
    ++sent_fresh;
    if (r == 7) {
      CHECK_FALSE(c.admit(stamp(k)));
      ++repeats;
    }
  }
  const auto& n = c.counters();
  CHECK(n.accepted == sent_fresh);
  CHECK(n.duplicates == repeats);
  CHECK(n.out_of_order == swaps);
  CHECK(n.lost_packets == lost + swaps);
  CHECK(n.silences == 0);
  CHECK(n.clock_jumps_back == 0);
  // Control: the counts are those of this construction, which is not all-zero.
  CHECK(lost == 40);
  CHECK(repeats == 10);
  CHECK(swaps == 10);
}

TEST_CASE("a long gap is a silence, a large step back a clock jump, both confirmed",
          "[packet_order]") {
  PacketOrderCheck c;
  int k = 0;
  for (; k < 100; ++k) {
    REQUIRE(c.admit(stamp(k)));
  }
  // 2 s of nothing (the sensor unplugged): a silence, not 1500 lost packets; the first
  // kConfirmNs of the resumed stream are held until it is seen to be a stream.
  const int after = k + 1507;
  const std::uint64_t held = held_from(after);
  REQUIRE(held == 38);  // 38 × 1.3272 ms < 50 ms (the construction, not the code)
  std::uint64_t accepted = 0;
  for (int j = 0; j < 100; ++j) {
    accepted += c.admit(stamp(after + j)) ? 1U : 0U;
  }
  CHECK(accepted == 100 - held);
  CHECK(c.counters().silences == 1);
  CHECK(c.counters().lost_packets == 0);
  CHECK(c.counters().held_at_jump == held);
  // The sensor restarts and its stamps begin again 3 s earlier: the same.
  accepted = 0;
  for (int j = 0; j < 100; ++j) {
    accepted += c.admit(stamp(j)) ? 1U : 0U;
  }
  CHECK(accepted == 100 - held_from(0));
  CHECK(c.counters().clock_jumps_back == 1);
  CHECK(c.counters().out_of_order == 0);
  CHECK(c.counters().accepted == 100 + 2 * (100 - held));
  // A step back inside the reorder window is an overtaken packet, not a jump.
  CHECK_FALSE(c.admit(stamp(50)));
  CHECK(c.counters().out_of_order == 1);
  CHECK(c.counters().clock_jumps_back == 1);
}

TEST_CASE("strays and a stale flood cannot move the check's clock", "[packet_order]") {
  PacketOrderCheck c;
  int k = 0;
  for (; k < 100; ++k) {
    REQUIRE(c.admit(stamp(k)));
  }
  // One datagram stamped an hour ahead, then the live stream: nothing of it is lost.
  CHECK_FALSE(c.admit(GpsNs{stamp(k).ns + 3600 * terrastat::kNsPerS}));
  for (; k < 200; ++k) {
    REQUIRE(c.admit(stamp(k)));
  }
  CHECK(c.counters().held_at_jump == 1);
  CHECK(c.counters().silences == 0);
  // Ten stale copies (stamps 10 s old, themselves in order) after every live packet, for
  // 0.5 s of stream: each live packet restarts the confirmation, so none is taken.
  const int stale0 = 0;
  int stale = stale0;
  for (; k < 577; ++k) {
    REQUIRE(c.admit(stamp(k)));
    for (int j = 0; j < 10; ++j) {
      CHECK_FALSE(c.admit(GpsNs{stamp(stale++).ns - 10 * terrastat::kNsPerS}));
    }
  }
  CHECK(c.counters().clock_jumps_back == 0);
  CHECK(c.counters().held_at_jump == 1 + 10 * (577 - 200));
  // Control: the same stale stream once the live one has stopped is a restart, and taken.
  bool taken = false;
  for (int j = 0; j < 100 && !taken; ++j) {
    taken = c.admit(GpsNs{stamp(stale++).ns - 10 * terrastat::kNsPerS});
  }
  CHECK(taken);
  CHECK(c.counters().clock_jumps_back == 1);
}

TEST_CASE("a stream that starts with a loss learns the true period", "[packet_order]") {
  // Packets 0, 2, 3, 4, ...: the first gap spans two periods. Until a single period is seen
  // the check cannot tell, so that first loss is not counted; later losses are, exactly.
  PacketOrderCheck c;
  REQUIRE(c.admit(stamp(0)));
  for (int k = 2; k < 200; ++k) {
    if (k == 100 || k == 101 || k == 102) {
      continue;  // three in a row lost
    }
    REQUIRE(c.admit(stamp(k)));
  }
  CHECK(c.counters().lost_packets == 3);
  // Two runs of gaps around the loss, each telescoping: within 2 µs / 193 gaps, about 10 ns.
  CHECK(c.period_ns() == Approx(kPeriodUs * 1000.0).margin(20.0));
}
