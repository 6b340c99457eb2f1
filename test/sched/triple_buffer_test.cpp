#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "core/common/pose.hpp"
#include "sched/lockfree/latest_value.hpp"
#include "sched/lockfree/triple_buffer.hpp"
#include "test/sched/stress_size.hpp"
#include "test/support/test_thread.hpp"

using terrastat::Pose;
using terrastat::sched::LatestValue;
using terrastat::sched::TripleBuffer;

namespace {

// A "map" large enough that copying it takes many cache lines.
struct Snapshot {
  std::uint64_t seq = 0;
  std::array<std::uint32_t, 1024> cells{};
};

void fill(Snapshot& s, std::uint64_t seq) {
  s.seq = seq;
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    s.cells[i] = static_cast<std::uint32_t>(seq * 2654435761U + i);
  }
}

bool whole(const Snapshot& s) {
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    if (s.cells[i] != static_cast<std::uint32_t>(s.seq * 2654435761U + i)) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("Triple buffer: the reader gets the newest complete snapshot", "[sched][triple]") {
  auto tb = std::make_unique<TripleBuffer<Snapshot>>();
  REQUIRE_FALSE(tb->update());
  REQUIRE(tb->front().seq == 0);
  fill(tb->back(), 1);
  tb->publish();
  fill(tb->back(), 2);
  tb->publish();  // overwrites 1, which the reader never looked at
  REQUIRE(tb->update());
  REQUIRE(tb->front().seq == 2);
  REQUIRE(whole(tb->front()));
  REQUIRE_FALSE(tb->update());  // nothing new: keeps the same one
  REQUIRE(tb->front().seq == 2);
  fill(tb->back(), 3);
  tb->publish();
  REQUIRE(tb->update());
  REQUIRE(tb->front().seq == 3);
  REQUIRE(tb->published() == 3);
}

TEST_CASE("Triple buffer under contention: never torn, never older, ends at the last",
          "[sched][triple]") {
  const std::uint64_t kWrites = terrastat::test::kStressItems / 20;
  auto tb = std::make_unique<TripleBuffer<Snapshot>>();
  std::atomic<bool> done{false};
  // Announced after each publish: a reader that has seen the announcement and then updates
  // must get that snapshot or a newer one ("always the latest complete one").
  std::atomic<std::uint64_t> announced{0};
  terrastat::test::TestThread writer([&] {
    for (std::uint64_t s = 1; s <= kWrites; ++s) {
      fill(tb->back(), s);  // the writer never waits for the reader
      tb->publish();
      announced.store(s, std::memory_order_release);
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t stale = 0;
  std::uint64_t distinct = 0;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    const std::uint64_t floor = announced.load(std::memory_order_acquire);
    if (tb->update()) {
      const Snapshot& s = tb->front();
      torn += whole(s) ? 0U : 1U;
      backwards += s.seq <= last ? 1U : 0U;
      last = s.seq;
      ++distinct;
    }
    stale += tb->front().seq < floor ? 1U : 0U;
    if (finished) {
      tb->update();
      break;
    }
  }
  writer.join();
  REQUIRE(torn == 0);
  REQUIRE(backwards == 0);
  REQUIRE(stale == 0);
  REQUIRE(tb->front().seq == kWrites);  // after the writer stops, the reader has the last one
  REQUIRE(distinct >= 1);
}

TEST_CASE("LatestValue publishes whole poses with sequence numbers", "[sched][latest]") {
  const std::uint64_t kPoses = terrastat::test::kStressItems / 4;
  auto pub = std::make_unique<LatestValue<Pose>>();
  REQUIRE(pub->latest().sequence == 0);
  terrastat::test::TestThread writer([&] {
    for (std::uint64_t s = 1; s <= kPoses; ++s) {
      Pose p;
      const double v = static_cast<double>(s);
      p.t_ns = static_cast<terrastat::TimeNs>(s);
      p.x = v;
      p.y = 2.0 * v;
      p.z = -v;
      p.yaw = v * 1e-6;
      p.sigma.east = v + 0.5;
      pub->publish(p);
    }
  });
  std::uint64_t last = 0;
  std::uint64_t bad = 0;
  while (last < kPoses) {
    const auto got = pub->latest();
    if (got.sequence == 0) {
      continue;
    }
    const double v = static_cast<double>(got.sequence);
    const Pose& p = got.value;
    const bool ok = p.t_ns == static_cast<terrastat::TimeNs>(got.sequence) && p.x == v &&
                    p.y == 2.0 * v && p.z == -v && p.yaw == v * 1e-6 && p.sigma.east == v + 0.5;
    bad += (ok && got.sequence >= last) ? 0U : 1U;
    last = got.sequence;
  }
  writer.join();
  REQUIRE(bad == 0);
  REQUIRE(last == kPoses);
}

// The review found latest() returning a reference into the reader's front slot, which the
// reader's next call hands back to the writer. Now it returns a copy; the static_assert
// is the check that fails against the old signature.
TEST_CASE("LatestValue::latest() returns a value the next calls cannot change", "[sched][latest]") {
  auto pub = std::make_unique<LatestValue<Pose>>();
  static_assert(!std::is_reference_v<decltype(pub->latest())>);
  Pose p;
  p.x = 1.0;
  pub->publish(p);
  const auto first = pub->latest();
  // Enough publish/read rounds to cycle every slot through the writer's hands.
  for (int k = 2; k <= 6; ++k) {
    p.x = k;
    pub->publish(p);
    REQUIRE(pub->latest().value.x == k);
  }
  REQUIRE(first.sequence == 1);
  REQUIRE(first.value.x == 1.0);
}
