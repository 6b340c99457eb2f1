// The receiver under faults: dropped, duplicated and reordered frames, one flipped bit, a
// stuck alive counter, a frame from a previous snapshot, a stale snapshot. Each is detected
// and counted, and the faulty snapshot is never published (never shown as fresh): the
// published sequence stays the last good one and its age grows.
#include <catch2/catch.hpp>
#include <functional>

#include "test/cancost/cancost_fixture.hpp"

using namespace terrastat;                 // NOLINT(google-build-using-namespace)
using namespace terrastat::test::cancost;  // NOLINT(google-build-using-namespace)

namespace {

struct Bench {
  std::mt19937 rng{99};
  CanOutputConfig cfg;
  CostEncoder enc;
  rx::CostReceiver rxr;
  TravLayer layer;
  LayerSnapshot ls;
  std::uint32_t now_ms = 1000;

  explicit Bench(bool fd)
      : layer(random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4)),
        ls(layer, 0.8, 0.0, 0.0, 0.4, 0) {
    cfg.fd = fd;
    cfg.budget_fraction = 1.0;  // one 0.2 s cycle carries the whole region (469 frames)
    cfg.period_s = 0.2;
    cfg.refresh_period_s = 1.0;
    REQUIRE(enc.init(cfg) == nullptr);
    rxr.init(receiver_config(cfg));
  }

  std::vector<WireFrame> next_cycle(double dx) {
    now_ms += 100;
    ls.snap.vehicle_x_m += dx;
    ls.snap.stamp_vehicle_ns = static_cast<TimeNs>(now_ms) * kNsPerMs;
    const CyclePlan& p = enc.plan(&ls.snap, healthy(), LinkReport{}, ls.snap.stamp_vehicle_ns);
    return {p.frames.begin(), p.frames.end()};
  }

  // Feeds frames, returns the result of the last one (the commit).
  rx::FrameResult deliver(const std::vector<WireFrame>& frames) {
    rx::FrameResult r = rx::FrameResult::accepted;
    for (const WireFrame& f : frames) {
      feed(rxr, f, now_ms, &r);
    }
    return r;
  }

  // One good cycle so that a snapshot is published.
  std::uint8_t good_cycle() {
    const auto frames = next_cycle(0.37);
    REQUIRE(deliver(frames) == rx::FrameResult::committed);
    REQUIRE(rxr.usable(now_ms));
    return rxr.header().seq;
  }
};

// After a fault in cycle N the published snapshot must still be cycle N-1's, and it must
// not be usable once it is older than max_age.
void check_not_published(Bench& b, std::uint8_t good_seq) {
  CHECK(b.rxr.header().seq == good_seq);
  const std::uint32_t old_age = b.rxr.age_ms(0, 0, b.now_ms);
  CHECK(old_age >= 100);  // the cells are as old as the last good snapshot, not fresher
  CHECK_FALSE(b.rxr.usable(b.now_ms + 500));
}

std::size_t first_cells(const std::vector<WireFrame>& f) {
  std::size_t n = 0;
  while (n < f.size() && (f[n].id & 0xFU) % 8 != 2) {
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("faults are detected and never published", "[cancost][faults]") {
  for (const bool fd : {false, true}) {
    INFO("fd " << fd);
    SECTION("dropped cell frame") {
      Bench b(fd);
      const std::uint8_t good = b.good_cycle();
      auto f = b.next_cycle(2.0);
      f.erase(f.begin() + static_cast<std::ptrdiff_t>(first_cells(f)) + 1);
      CHECK(b.deliver(f) == rx::FrameResult::incomplete);
      CHECK(b.rxr.counters().lost_frames == 1);
      check_not_published(b, good);
      // The next cycles carry only their own changes, so the region CRC keeps refusing
      // until the periodic refresh has re-sent the lost block.
      bool recovered = false;
      for (int c = 0; c < 12 && !recovered; ++c) {
        recovered = b.deliver(b.next_cycle(0.0)) == rx::FrameResult::committed;
      }
      CHECK(recovered);
    }
    SECTION("duplicated frame") {
      Bench b(fd);
      const std::uint8_t good = b.good_cycle();
      auto f = b.next_cycle(2.0);
      const std::size_t k = first_cells(f) + 2;
      f.insert(f.begin() + static_cast<std::ptrdiff_t>(k), f[k]);
      CHECK(b.deliver(f) == rx::FrameResult::committed);  // the copy is refused, the rest is whole
      CHECK(b.rxr.counters().repeated == 1);
      CHECK(b.rxr.header().seq != good);
    }
    SECTION("reordered frames") {
      Bench b(fd);
      const std::uint8_t good = b.good_cycle();
      auto f = b.next_cycle(2.0);
      const std::size_t k = first_cells(f) + 3;
      std::swap(f[k], f[k + 1]);
      CHECK(b.deliver(f) == rx::FrameResult::incomplete);
      CHECK(b.rxr.counters().out_of_order == 1);
      CHECK(b.rxr.counters().lost_frames == 1);
      check_not_published(b, good);
    }
    SECTION("one bit flipped") {
      Bench b(fd);
      const std::uint8_t good = b.good_cycle();
      auto f = b.next_cycle(2.0);
      const std::size_t k = first_cells(f) + 4;
      f[k].data[f[k].len - 1] ^= 0x20;
      CHECK(b.deliver(f) == rx::FrameResult::incomplete);
      CHECK(b.rxr.counters().crc_errors == 1);
      check_not_published(b, good);
    }
    SECTION("counter stuck") {
      Bench b(fd);
      const std::uint8_t good = b.good_cycle();
      auto f = b.next_cycle(2.0);
      const std::size_t k0 = first_cells(f);
      const std::uint8_t stuck = fd ? f[k0].data[2] : p01_counter(f[k0].data);
      for (std::size_t k = k0; k < f.size() && f[k].id == f[k0].id; ++k) {
        if (fd) {
          p05_protect(f[k].data, f[k].len, data_id(MessageKind::cells), stuck);
        } else {
          p01_protect(f[k].data, f[k].len, data_id(MessageKind::cells), stuck);
        }
      }
      CHECK(b.deliver(f) == rx::FrameResult::incomplete);
      CHECK(b.rxr.counters().repeated > 0);
      check_not_published(b, good);
    }
    SECTION("a frame from the previous snapshot") {
      Bench b(fd);
      const auto old_frames = b.next_cycle(0.5);
      REQUIRE(b.deliver(old_frames) == rx::FrameResult::committed);
      const std::uint8_t good = b.rxr.header().seq;
      auto f = b.next_cycle(2.0);
      // Replace one cell frame by the previous cycle's frame of the same position, with the
      // alive counter (and CRC) the receiver expects now, so only the sequence gives it away.
      const std::size_t k = first_cells(f) + 1;
      WireFrame stale = old_frames[first_cells(old_frames) + 1];
      const std::uint8_t c = fd ? f[k].data[2] : p01_counter(f[k].data);
      if (fd) {
        p05_protect(stale.data, stale.len, data_id(MessageKind::cells), c);
      } else {
        p01_protect(stale.data, stale.len, data_id(MessageKind::cells), c);
      }
      f[k] = stale;
      CHECK(b.deliver(f) == rx::FrameResult::incomplete);
      CHECK(b.rxr.counters().wrong_snapshot == 1);
      check_not_published(b, good);
    }
    SECTION("a whole snapshot replayed later is stale") {
      Bench b(fd);
      const auto old_frames = b.next_cycle(0.5);
      b.now_ms += 600;  // delivered 600 ms late: older than max_age 500 ms
      CHECK(b.deliver(old_frames) == rx::FrameResult::stale);
      CHECK(b.rxr.counters().snapshots_stale == 1);
      CHECK_FALSE(b.rxr.has_snapshot());
    }
  }
}

TEST_CASE("status frames: inhibit and invalid health make the region unusable", "[cancost]") {
  Bench b(false);
  b.good_cycle();
  OutputHealth h = healthy();
  h.inhibit = true;
  b.now_ms += 100;
  b.ls.snap.stamp_vehicle_ns = static_cast<TimeNs>(b.now_ms) * kNsPerMs;
  const CyclePlan& p = b.enc.plan(&b.ls.snap, h, LinkReport{}, b.ls.snap.stamp_vehicle_ns);
  CHECK(p.state == OutputState::inhibited);
  CHECK((p.reasons & kReasonInhibit) != 0);
  for (const WireFrame& f : p.frames) {
    feed(b.rxr, f, b.now_ms);
  }
  CHECK(b.rxr.status().state == OutputState::inhibited);
  CHECK_FALSE(b.rxr.usable(b.now_ms));
  // A bus-off seen by the transmitter is reported once the bus is back.
  LinkReport link;
  link.bus_off_events = 1;
  const CyclePlan& p2 = b.enc.plan(&b.ls.snap, healthy(), link, b.ls.snap.stamp_vehicle_ns);
  CHECK((p2.reasons & kReasonBusOffRecovered) != 0);
  for (const WireFrame& f : p2.frames) {
    feed(b.rxr, f, b.now_ms);
  }
  CHECK(b.rxr.status().bus_off_count == 1);
}

TEST_CASE("a restarted transmitter is taken over after a few refused frames", "[cancost][faults]") {
  Bench b(false);
  b.good_cycle();
  b.good_cycle();
  // The firmware restarts: a fresh encoder whose alive counters and sequence begin again.
  b.enc = CostEncoder{};
  REQUIRE(b.enc.init(b.cfg) == nullptr);
  bool recovered = false;
  for (int c = 0; c < 4 && !recovered; ++c) {
    recovered = b.deliver(b.next_cycle(0.3)) == rx::FrameResult::committed;
  }
  CHECK(recovered);
  CHECK(b.rxr.counters().resyncs >= 1);
}
