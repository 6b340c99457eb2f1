#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "sched/lockfree/spsc_ring.hpp"
#include "test/sched/stress_size.hpp"
#include "test/support/test_thread.hpp"

using terrastat::sched::SpscRing;

namespace {

// Payload derived from the sequence number: a torn copy (half old, half new) would not
// match its own sequence.
struct Item {
  std::uint64_t seq;
  std::array<std::uint64_t, 5> payload;
};

Item make_item(std::uint64_t seq) {
  Item it{seq, {}};
  for (std::size_t k = 0; k < it.payload.size(); ++k) {
    it.payload[k] = seq * 0x9E3779B97F4A7C15ULL + k;
  }
  return it;
}

bool consistent(const Item& it) {
  const Item want = make_item(it.seq);
  return it.payload == want.payload;
}

}  // namespace

TEST_CASE("SPSC ring: capacity, FIFO order, wrap-around and counted refusals", "[sched][spsc]") {
  auto ring = std::make_unique<SpscRing<int, 8>>();
  int out = 0;
  REQUIRE_FALSE(ring->pop(out));
  for (int round = 0; round < 5; ++round) {  // several laps over the 8 slots
    for (int i = 0; i < 8; ++i) {
      REQUIRE(ring->push(round * 100 + i));
    }
    REQUIRE(ring->size() == 8);
    REQUIRE_FALSE(ring->push(-1));  // full: refused, not overwritten
    for (int i = 0; i < 8; ++i) {
      REQUIRE(ring->pop(out));
      REQUIRE(out == round * 100 + i);
    }
    REQUIRE_FALSE(ring->pop(out));
  }
  REQUIRE(ring->refused() == 5);
}

TEST_CASE("SPSC ring layout keeps the two sides on separate cache lines", "[sched][spsc]") {
  using Ring = SpscRing<Item, 64>;
  static_assert(alignof(Ring) >= terrastat::sched::kCacheLine);
  static_assert(sizeof(Ring) % terrastat::sched::kCacheLine == 0);
  // Five index/cache lines and the slots.
  static_assert(sizeof(Ring) >= 5 * terrastat::sched::kCacheLine + 64 * sizeof(Item));
  SUCCEED("layout checked at compile time");
}

// Model check against the obvious sequential model: the consumer must see exactly
// 0, 1, 2, ... N-1 with no loss, no duplicate, no reordering, and every value whole.
TEST_CASE("SPSC ring under contention: no loss, no duplicate, no torn value", "[sched][spsc]") {
  constexpr std::uint64_t kItems = terrastat::test::kStressItems;
  auto ring = std::make_unique<SpscRing<Item, 256>>();
  std::uint64_t producer_retries = 0;
  terrastat::test::TestThread producer([&] {
    for (std::uint64_t s = 0; s < kItems; ++s) {
      const Item it = make_item(s);
      while (!ring->push(it)) {
        ++producer_retries;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t bad = 0;
  Item got{};
  while (expected < kItems) {
    if (!ring->pop(got)) {
      std::this_thread::yield();  // on a loaded 2-core box, let the producer have the CPU
      continue;
    }
    if (got.seq != expected || !consistent(got)) {
      ++bad;
    }
    expected = got.seq + 1;
  }
  producer.join();
  REQUIRE(bad == 0);
  REQUIRE(expected == kItems);
  REQUIRE_FALSE(ring->pop(got));  // nothing extra
  REQUIRE(ring->refused() == producer_retries);
}

// size()'s arithmetic: head - tail with tail read first, never negative, clamped to N.
TEST_CASE("SPSC ring: occupancy from a tail read before a head", "[sched][spsc]") {
  using Ring = SpscRing<int, 64>;
  REQUIRE(Ring::ring_occupancy(0, 0) == 0);
  REQUIRE(Ring::ring_occupancy(10, 15) == 5);
  REQUIRE(Ring::ring_occupancy(10, 74) == 64);
  // Pushes and pops between the two reads can make head - tail exceed N: clamped.
  REQUIRE(Ring::ring_occupancy(10, 200) == 64);
  // The old order (head read first, then tail) could see head 36 and then tail 100:
  // 36 - 100 in 64-bit unsigned is the 2^64 - 64 the review observed.
  REQUIRE(std::uint64_t{36} - std::uint64_t{100} == ~std::uint64_t{0} - 63);
  REQUIRE(Ring::ring_occupancy(100, 36) == 0);
}

// size() from the producer, the consumer and a third thread while both run: always in
// [0, N]. (The old read order failed about once in 10^8 calls from a third thread, too
// rarely for a test of this length to catch; the ordering argument in the header and the
// arithmetic test above carry the proof, this checks nothing else broke.)
TEST_CASE("SPSC ring: size() in range from any thread under contention", "[sched][spsc]") {
  constexpr std::size_t kN = 64;
  auto ring = std::make_unique<SpscRing<std::uint64_t, kN>>();
  // Fewer items than the other stress tests: three spinning threads share two cores here.
  const std::uint64_t items = terrastat::test::kStressItems / 10;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> out_of_range{0};
  auto check = [&](std::size_t s) {
    if (s > kN) {
      out_of_range.fetch_add(1, std::memory_order_relaxed);
    }
  };
  terrastat::test::TestThread observer([&] {
    while (!done.load(std::memory_order_relaxed)) {
      check(ring->size());
      std::this_thread::yield();  // let the two sides run on a loaded machine
    }
  });
  terrastat::test::TestThread producer([&] {
    for (std::uint64_t i = 0; i < items;) {
      if (ring->push(i)) {
        ++i;
      } else {
        std::this_thread::yield();  // full: with three threads on two cores, let one run
      }
      check(ring->size());
    }
  });
  std::uint64_t next = 0;
  std::uint64_t v = 0;
  std::uint64_t misordered = 0;
  while (next < items) {
    if (ring->pop(v)) {
      misordered += v == next ? 0U : 1U;
      ++next;
    } else {
      std::this_thread::yield();
    }
    check(ring->size());
  }
  REQUIRE(misordered == 0);
  producer.join();
  done.store(true);
  observer.join();
  REQUIRE(out_of_range.load() == 0);
  REQUIRE(ring->size() == 0);
}
