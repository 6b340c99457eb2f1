// CostTransmitter on a scripted port: frames go out within each slice's share of the
// budget; ENOBUFS and EAGAIN pace the rest over later jobs (same frame retried, nothing
// lost, never a block); bus-off and interface down abandon the cycle, are counted, and the
// status frame reports them when the bus is back; job() allocates nothing.
#include <catch2/catch.hpp>
#include <vector>

#include "hal/can/candump_log.hpp"
#include "hal/can/cost_transmitter.hpp"
#include "test/cancost/cancost_fixture.hpp"
#include "test/support/alloc_counter.hpp"

using namespace terrastat;                 // NOLINT(google-build-using-namespace)
using namespace terrastat::test::cancost;  // NOLINT(google-build-using-namespace)
using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;

namespace {

// Refuses with `refusal` every frame whose running index is in [refuse_from, refuse_to).
class ScriptedPort final : public hal::CanTxPort {
 public:
  void begin_job(TimeNs /*t*/) noexcept override { ++jobs; }
  CanIo send(const CanFrame& f) noexcept override {
    const std::uint64_t n = attempts++;
    if (n >= refuse_from && n < refuse_to) {
      return refusal;
    }
    sent.push_back(f);  // capacity reserved by the test: no allocation
    return CanIo::ok;
  }
  [[nodiscard]] bool bus_off() const noexcept override { return bus_off_now; }

  std::vector<CanFrame> sent;
  std::uint64_t attempts = 0;
  std::uint64_t refuse_from = ~0ULL;
  std::uint64_t refuse_to = ~0ULL;
  CanIo refusal = CanIo::no_buffer;
  bool bus_off_now = false;
  int jobs = 0;
};

struct Rig {
  std::mt19937 rng{8};
  CanOutputConfig cfg;
  ScriptedPort port;
  hal::CostTransmitter tx;
  TravLayer layer{random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4)};
  LayerSnapshot ls{layer, 0.8, 0.0, 0.0, 0.0, 0};
  TimeNs now = 0;

  explicit Rig(std::uint32_t slices = 1) {
    cfg.slices_per_period = slices;
    REQUIRE(tx.init(cfg, port) == nullptr);
    port.sent.reserve(100000);
  }
  hal::CostTxState job() {
    now += static_cast<TimeNs>(cfg.period_s * 1e9) / cfg.slices_per_period;
    ls.snap.stamp_vehicle_ns = now;
    return tx.job(&ls.snap, healthy(), now, now);
  }
  [[nodiscard]] std::uint16_t last_status_reasons() const {
    for (auto it = port.sent.rbegin(); it != port.sent.rend(); ++it) {
      if (it->id == cfg.base_id) {
        return static_cast<std::uint16_t>(
            get_bits(it->data.data(), status::kReasons.start, status::kReasons.len));
      }
    }
    return 0;
  }
};

std::int64_t bus_time(const std::vector<CanFrame>& frames, std::size_t from, std::size_t to) {
  std::int64_t t = 0;
  for (std::size_t i = from; i < to; ++i) {
    WireFrame w;
    w.fd = frames[i].fd;
    w.extended = frames[i].extended;
    w.len = frames[i].len;
    t += worst_time_ns(w, BusRates{});
  }
  return t;
}

}  // namespace

TEST_CASE("each slice stays within its share of the budget", "[cancost][tx]") {
  Rig r(4);
  std::size_t before = 0;
  for (int j = 0; j < 40; ++j) {
    r.job();
    const std::int64_t t = bus_time(r.port.sent, before, r.port.sent.size());
    REQUIRE(t <= static_cast<std::int64_t>(0.4 * 0.1e9 / 4));
    before = r.port.sent.size();
  }
  CHECK(r.tx.counters().cycles_completed == 10);
  CHECK(r.tx.counters().cycles_deferred == 0);
}

TEST_CASE("ENOBUFS paces the cycle over later jobs and loses nothing", "[cancost][tx]") {
  Rig r;
  r.port.refuse_from = 20;
  r.port.refuse_to = 21;  // the 21st attempt is refused once
  CHECK(r.job() == hal::CostTxState::paced);
  CHECK(r.port.sent.size() == 20);
  CHECK(r.tx.counters().tx_no_buffer == 1);
  const std::size_t planned = r.tx.last_plan().frames.size();
  // Next job is a new cycle's slot: the old cycle continues first (deferred, not dropped).
  r.job();
  CHECK(r.tx.counters().cycles_deferred == 1);
  CHECK(r.port.sent.size() == planned);
  for (std::size_t i = 0; i < planned; ++i) {
    INFO(i);
    CHECK(std::equal(r.port.sent[i].data.begin(), r.port.sent[i].data.end(),
                     r.tx.last_plan().frames[i].data));
  }
  r.job();
  CHECK((r.last_status_reasons() & kReasonTxDropped) != 0);
  // EAGAIN is paced the same way.
  r.port.refusal = CanIo::would_block;
  r.port.refuse_from = r.port.attempts + 1;
  r.port.refuse_to = r.port.attempts + 2;
  CHECK(r.job() == hal::CostTxState::paced);
  CHECK(r.tx.counters().tx_would_block == 1);
}

TEST_CASE("bus-off abandons the cycle and is reported when the bus returns", "[cancost][tx]") {
  Rig r;
  r.job();
  r.port.bus_off_now = true;
  CHECK(r.job() == hal::CostTxState::bus_off);
  CHECK(r.job() == hal::CostTxState::bus_off);
  CHECK(r.tx.counters().jobs_in_bus_off == 2);
  CHECK(r.tx.link().bus_off_events == 0);  // counted when it clears
  r.port.bus_off_now = false;
  r.job();
  CHECK(r.tx.link().bus_off_events == 1);
  CHECK((r.last_status_reasons() & kReasonBusOffRecovered) != 0);
  CHECK(r.tx.encoder().counters().mirror_resets >= 1);
  // The cycle after recovery starts a full re-send: nearest blocks first, all dirty.
  CHECK(r.tx.last_plan().truncated);
}

TEST_CASE("interface down is counted and reported when it is up again", "[cancost][tx]") {
  Rig r;
  r.port.refusal = CanIo::link_down;
  r.port.refuse_from = 0;
  r.port.refuse_to = 3;
  CHECK(r.job() == hal::CostTxState::link_down);
  CHECK(r.job() == hal::CostTxState::link_down);
  CHECK(r.job() == hal::CostTxState::link_down);
  CHECK(r.tx.counters().cycles_abandoned == 3);
  r.job();
  CHECK(r.tx.link().link_down_events == 1);
  r.job();
  CHECK((r.last_status_reasons() & kReasonLinkDownRecovered) != 0);
}

TEST_CASE("job() allocates nothing", "[cancost][tx][alloc]") {
  Rig r(2);
  r.job();
  terrastat::test::AllocationScope scope;
  for (int j = 0; j < 30; ++j) {
    r.ls.snap.vehicle_x_m += 0.1;
    r.job();
  }
  CHECK(scope.count() == 0);
}

TEST_CASE("candump -L lines format and parse as can-utils writes them", "[cancost][candump]") {
  CanFrame c;
  c.id = 0x1ABCDEF;
  c.extended = true;
  c.len = 3;
  c.data[0] = 0xDE;
  c.data[1] = 0xAD;
  c.data[2] = 0x01;
  char line[hal::kCandumpLineMax];
  std::size_t n = hal::format_candump_line(1436509052249713000LL, "vcan0", c, line);
  // The same text vm_canutils_tests sees candump print for this frame.
  CHECK(std::string(line, n) == "(1436509052.249713) vcan0 01ABCDEF#DEAD01\n");
  CanFrame f;
  f.id = 0x42;
  f.fd = true;
  f.brs = true;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(0x11 * i);
  }
  n = hal::format_candump_line(0, "vcan0", f, line);
  CHECK(std::string(line, n) == "(0.000000) vcan0 042##50011223344556677\n");
  hal::CandumpRecord rec;
  REQUIRE(hal::parse_candump_line(std::string_view(line, n), rec));
  CHECK(rec.frame.fd);
  CHECK(rec.frame.brs);
  CHECK(rec.frame.id == 0x42);
  CHECK(rec.frame.len == 8);
  CHECK(rec.frame.data[7] == 0x77);
  CHECK(std::string(rec.ifname) == "vcan0");
  REQUIRE(hal::parse_candump_line("(1.5) can0 7FF#R", rec));
  CHECK(rec.frame.rtr);
  CHECK(rec.realtime_ns == 1'500'000'000);
  // Refused: bad id width, id out of range, odd hex, too long, FD length that is no DLC.
  CHECK_FALSE(hal::parse_candump_line("(1.0) can0 12#00", rec));
  CHECK_FALSE(hal::parse_candump_line("(1.0) can0 800#00", rec));
  CHECK_FALSE(hal::parse_candump_line("(1.0) can0 123#0", rec));
  CHECK_FALSE(hal::parse_candump_line("(1.0) can0 123#000000000000000000", rec));
  CHECK_FALSE(hal::parse_candump_line("(1.0) can0 123##1000000000000000000", rec));
  CHECK_FALSE(hal::parse_candump_line("garbage", rec));
  CHECK_FALSE(hal::parse_candump_line("(x.1) can0 123#00", rec));
}
