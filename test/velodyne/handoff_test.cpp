// The hand-off the firmware will wire: ScanAssembler publishing slot indices into the
// executive's SPSC ring (sched/lockfree/spsc_ring.hpp), a consumer thread reading each scan
// and releasing its slot. Every scan must arrive whole and in order; back-pressure must be
// counted, never lost silently. (Run it under the tsan preset for the memory-order proof.)
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <thread>

#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/scan_assembler.hpp"
#include "sched/lockfree/spsc_ring.hpp"
#include "test/support/test_thread.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

class RingSink final : public ScanSink {
 public:
  explicit RingSink(sched::SpscRing<std::uint32_t, 4>& ring) : ring_(ring) {}
  bool try_publish(std::uint32_t slot) noexcept override { return ring_.push(slot); }

 private:
  sched::SpscRing<std::uint32_t, 4>& ring_;
};

}  // namespace

TEST_CASE("scans cross threads through the SPSC ring whole and in order", "[velodyne]") {
  const Calibration cal = *default_calibration(Model::kHdl32e);
  PacketEncoder enc;
  REQUIRE(enc.init(Model::kHdl32e, cal, ReturnMode::kStrongest, 10.0, 0.5, 0));
  DecoderConfig cfg;
  cfg.model = Model::kHdl32e;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, cal));
  sched::SpscRing<std::uint32_t, 4> ring;
  RingSink sink(ring);
  ScanAssembler assembler;
  REQUIRE(assembler.init(&dec, &sink, 6, 70'000));  // 180.8 packets x 384 per turn
  std::atomic<bool> done{false};
  std::uint64_t consumed = 0;
  std::uint64_t bad = 0;
  std::uint64_t last_sequence = 0;
  // A caller-allocated stack: std::thread hangs under qemu-aarch64 7.2 (test_thread.hpp).
  terrastat::test::TestThread consumer([&] {
    std::uint32_t slot = 0;
    for (;;) {
      if (!ring.pop(slot)) {
        if (done.load(std::memory_order_acquire) && !ring.pop(slot)) {
          break;
        }
        std::this_thread::yield();
        continue;
      }
      const Scan& s = assembler.scan(slot);
      for (const LidarPoint& p : s.points) {
        bad += std::abs(std::hypot(p.x, p.y, p.z) - 10.0F) > 0.002F ? 1U : 0U;
      }
      bad += consumed > 0 && s.sequence <= last_sequence ? 1U : 0U;
      last_sequence = s.sequence;
      ++consumed;
      assembler.release(slot);
    }
  });
  for (int k = 0; k < 181 * 30; ++k) {  // 30 revolutions
    const TimeNs t = enc.next_packet_time_ns();
    assembler.push(enc.next_packet([](std::uint8_t, double, double) {
      return SceneReturn{10.0, 7};
    }),
                   t);
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  const AssemblerCounters& c = assembler.counters();
  CHECK(bad == 0);
  CHECK(consumed == c.scans_published);
  // Whatever was not consumed was refused by the ring or had no slot, and was counted.
  CHECK(c.scans_published + c.scans_rejected + (c.no_free_slot > 0 ? 1U : 0U) >= 29);
  CHECK(c.points_lost == 0);
}
