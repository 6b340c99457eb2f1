// End to end over loopback: the replayer sends MRPT's VLP-16 capture at 10x its recorded
// rate, the receiver takes it in, the assembler cuts it into scans. Everything sent must
// arrive (4 MiB of receive buffer for 0.4 MB of capture), MRPT's 4 scans must come out,
// and the replay must take no less than a tenth of the capture's duration.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>

#include "hal/velodyne/replayer.hpp"
#include "hal/velodyne/scan_assembler.hpp"
#include "hal/velodyne/udp_receiver.hpp"
#include "test/support/shared_data.hpp"
#include "test/support/test_thread.hpp"
#include "test/velodyne/test_sink.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct Feed final : PacketHandler {
  ScanAssembler* assembler = nullptr;
  std::size_t positions = 0;
  void on_data(std::span<const std::uint8_t> p, TimeNs t) noexcept override {
    assembler->push(p, t);
  }
  void on_position(std::span<const std::uint8_t>, TimeNs) noexcept override { ++positions; }
};

}  // namespace

TEST_CASE("a capture replayed at 10x over loopback is received and assembled", "[velodyne][data]") {
  ReceiverConfig rc;
  rc.bind_ip = 0x7F000001;
  rc.data_port = 0;
  rc.position_port = 0;
  rc.sensor_ip = 0x7F000001;
  UdpReceiver rx;
  std::string error;
  REQUIRE(rx.open(rc, &error));
  DecoderConfig dc;
  dc.model = Model::kVlp16;
  PacketDecoder dec;
  REQUIRE(dec.init(dc, *default_calibration(Model::kVlp16)));
  test::VectorSink sink(64);
  ScanAssembler assembler;
  REQUIRE(assembler.init(&dec, &sink, 8, 40'000));
  Feed feed;
  feed.assembler = &assembler;

  ReplayConfig cfg;
  cfg.capture_path = test::shared_data("velodyne/sample_velodyne_vlp16_gps.pcap").string();
  cfg.data_port = rx.bound_data_port();
  cfg.position_port = rx.bound_position_port();
  cfg.speed = 10.0;
  ReplayStats stats;
  std::atomic<bool> done{false};
  bool ok = false;
  // A caller-allocated stack: std::thread hangs under qemu-aarch64 7.2 (test_thread.hpp).
  terrastat::test::TestThread sender([&] {
    ok = replay_capture(cfg, &stats, &error);
    done = true;
  });
  for (int idle = 0; idle < 200;) {
    const std::size_t n = rx.poll(feed);
    idle = (n == 0 && done) ? idle + 1 : 0;
    if (n == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  sender.join();
  REQUIRE(ok);
  CHECK(stats.sent_data == 293);
  CHECK(stats.sent_position == 57);
  CHECK(rx.counters().data_accepted == 293);
  CHECK(rx.counters().position_accepted == 57);
  CHECK(feed.positions == 57);
  CHECK(sink.slots.size() == 4);
  // Pacing never sends early. How late it finishes depends on the machine (it ran 10x slower
  // under qemu-aarch64), so no upper bound here: replay speed belongs in a benchmark.
  CHECK(stats.wall_seconds >= stats.capture_seconds / 10.0 - 1e-3);
}
