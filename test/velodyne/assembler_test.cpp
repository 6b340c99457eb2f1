// Scan assembly on encoder-made packets: whole revolutions with every return exactly once,
// only the straddling packet's tail copied, sectors, back-pressure counted, no allocation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/scan_assembler.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/velodyne/test_sink.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct Rig {
  PacketEncoder enc;
  PacketDecoder dec;
  test::VectorSink sink{256};
  ScanAssembler assembler;
  std::size_t returns = 0;

  explicit Rig(std::uint32_t sectors, std::uint32_t slots = 4) {
    const Calibration cal = *default_calibration(Model::kVlp16);
    REQUIRE(enc.init(Model::kVlp16, cal, ReturnMode::kStrongest, 10.0, 123.0, 0));
    DecoderConfig cfg;
    cfg.model = Model::kVlp16;
    cfg.sectors_per_revolution = sectors;
    REQUIRE(dec.init(cfg, cal));
    REQUIRE(assembler.init(&dec, &sink, slots, 40'000));  // 75.4 packets x 384 per turn
  }
  void run(int packets) {
    for (int k = 0; k < packets; ++k) {
      const TimeNs t = enc.next_packet_time_ns();
      const DataPacket p = enc.next_packet([this](std::uint8_t, double, double) {
        ++returns;
        return SceneReturn{10.0, 1};
      });
      assembler.push(p, t);
    }
  }
};

}  // namespace

TEST_CASE("revolutions are assembled with every return exactly once", "[velodyne]") {
  Rig rig(1);
  rig.sink.slots.reserve(256);
  test::AllocationScope scope;
  rig.run(230);  // 3.05 revolutions at 10 Hz (754 packets/s)
  CHECK(scope.count() == 0);
  rig.assembler.flush();
  REQUIRE(rig.sink.slots.size() == 4);
  std::size_t total = 0;
  for (std::size_t i = 0; i < rig.sink.slots.size(); ++i) {
    const Scan& s = rig.assembler.scan(rig.sink.slots[i]);
    total += s.points.size();
    CHECK(s.complete == (i > 0));
    CHECK(s.sequence == i);
    if (i > 0 && i < 3) {
      // A whole turn: azimuths cover [0, 360) and times span 100 ms. (The last firings of
      // the block before the wrap are interpolated past 360 deg and so read just above 0.)
      float lo = 10.0F;
      float hi = 0.0F;
      for (const LidarPoint& q : s.points) {
        lo = std::min(lo, q.azimuth_rad);
        hi = std::max(hi, q.azimuth_rad);
      }
      CHECK(lo < 0.001F);
      CHECK(hi > 2 * std::numbers::pi - 0.008);
      CHECK(to_seconds(s.t_last_ns - s.t_first_ns) == Approx(0.1).margin(0.0015));
    }
    rig.assembler.release(rig.sink.slots[i]);
  }
  CHECK(total == rig.returns);
  CHECK(rig.assembler.counters().points_lost == 0);
  CHECK(rig.assembler.counters().points_copied < 3 * kMaxPointsPerPacket);
}

TEST_CASE("sectors split each revolution; a full sink is counted", "[velodyne]") {
  Rig rig(4, 3);
  rig.run(760);
  // Nobody releases: two slots get published, then the pool runs dry.
  CHECK(rig.assembler.counters().scans_published >= 2);
  CHECK(rig.assembler.counters().no_free_slot > 0);
  for (std::uint32_t s : rig.sink.slots) {
    rig.assembler.release(s);
  }
  const std::size_t before = rig.sink.slots.size();
  rig.sink.slots.clear();
  rig.run(760);
  CHECK(rig.sink.slots.size() >= 3);
  const Scan& s = rig.assembler.scan(rig.sink.slots.back());
  const double span =
      std::remainder(s.points[s.points.size() - 40].azimuth_rad - s.points.front().azimuth_rad,
                     2 * std::numbers::pi);
  CHECK(span == Approx(std::numbers::pi / 2).margin(0.01));
  CHECK(before >= 2);
}
