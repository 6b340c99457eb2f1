// End to end over loopback: the replayer sends MRPT's VLP-16 capture at 10x its recorded
// rate, the receiver takes it in, the assembler cuts it into scans. Everything sent must
// arrive (4 MiB of receive buffer for 0.4 MB of capture), MRPT's 4 scans must come out,
// and the replay must take no less than a tenth of the capture's duration. Then the
// replayer's network faults and source address, seen from the receiving end.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <span>
#include <thread>
#include <vector>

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

// Replays MRPT's VLP-16 capture at 10x with cfg's faults and source to a fresh loopback
// receiver accepting only sensor_ip, polling it into `handler` until the sender is done and
// the sockets have been idle 200 polls; the receiver's counters into *rx_counters.
ReplayStats replay_into(ReplayConfig cfg, std::uint32_t sensor_ip, PacketHandler& handler,
                        ReceiverCounters* rx_counters = nullptr) {
  ReceiverConfig rc;
  rc.bind_ip = 0x7F000001;
  rc.data_port = 0;
  rc.position_port = 0;
  rc.sensor_ip = sensor_ip;
  UdpReceiver rx;
  std::string error;
  REQUIRE(rx.open(rc, &error));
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
    const std::size_t n = rx.poll(handler);
    idle = (n == 0 && done) ? idle + 1 : 0;
    if (n == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  sender.join();
  INFO(error);
  REQUIRE(ok);
  if (rx_counters != nullptr) {
    *rx_counters = rx.counters();
  }
  return stats;
}

}  // namespace

TEST_CASE("a capture replayed at 10x over loopback is received and assembled", "[velodyne][data]") {
  DecoderConfig dc;
  dc.model = Model::kVlp16;
  PacketDecoder dec;
  REQUIRE(dec.init(dc, *default_calibration(Model::kVlp16)));
  test::VectorSink sink(64);
  ScanAssembler assembler;
  REQUIRE(assembler.init(&dec, &sink, 8, 40'000));
  Feed feed;
  feed.assembler = &assembler;
  ReceiverCounters rx{};
  const ReplayStats stats = replay_into(ReplayConfig{}, 0x7F000001, feed, &rx);
  CHECK(stats.sent_data == 293);
  CHECK(stats.sent_position == 57);
  CHECK(rx.data_accepted == 293);
  CHECK(rx.position_accepted == 57);
  CHECK(feed.positions == 57);
  CHECK(sink.slots.size() == 4);
  // Pacing never sends early. How late it finishes depends on the machine (it ran 10x slower
  // under qemu-aarch64), so no upper bound here: replay speed belongs in a benchmark.
  CHECK(stats.wall_seconds >= stats.capture_seconds / 10.0 - 1e-3);
}

namespace {

// What arrived, in order: each data packet's top-of-hour stamp (bytes 1200..1203).
struct Stamps final : PacketHandler {
  std::vector<std::uint32_t> data;
  void on_data(std::span<const std::uint8_t> p, TimeNs) noexcept override {
    data.push_back(static_cast<std::uint32_t>(p[1200]) |
                   (static_cast<std::uint32_t>(p[1201]) << 8U) |
                   (static_cast<std::uint32_t>(p[1202]) << 16U) |
                   (static_cast<std::uint32_t>(p[1203]) << 24U));
  }
  void on_position(std::span<const std::uint8_t>, TimeNs) noexcept override {}
};

}  // namespace

TEST_CASE("the replayer's network faults: lost, reordered and repeated as it reports",
          "[velodyne][data]") {
  ReplayConfig cfg;
  cfg.loss = 0.05;
  cfg.reorder = 0.05;
  cfg.duplicate = 0.05;
  cfg.fault_seed = 7;
  Stamps got;
  const ReplayStats st = replay_into(cfg, 0x7F000001, got);
  // The capture's 293 data packets, less the lost, plus the repeats (every one arrives: a
  // 4 MiB receive buffer for 0.35 MB).
  REQUIRE(st.send_errors == 0);
  CHECK(st.sent_data == 293 - st.lost + st.duplicated);
  CHECK(got.data.size() == st.sent_data);
  // Seen from the receiving end, independently of the replayer's counts: the capture's
  // stamps increase, so a repeat shows as an equal neighbour and a held-back packet as a
  // step back.
  std::uint64_t equal = 0;
  std::uint64_t back = 0;
  for (std::size_t i = 1; i < got.data.size(); ++i) {
    equal += got.data[i] == got.data[i - 1] ? 1U : 0U;
    back += got.data[i] < got.data[i - 1] ? 1U : 0U;
  }
  CHECK(equal == st.duplicated);
  CHECK(back == st.reordered);
  // Control: at these rates over 293 datagrams each fault happens (fixed seed), and with no
  // faults asked none does.
  CHECK(st.lost > 0);
  CHECK(st.reordered > 0);
  CHECK(st.duplicated > 0);
  Stamps all;
  const ReplayStats clean = replay_into(ReplayConfig{}, 0x7F000001, all);
  CHECK(all.data.size() == 293);
  CHECK(clean.lost + clean.reordered + clean.duplicated == 0);
}

TEST_CASE("the replayer sends from another address when asked; the filter drops it",
          "[velodyne][data]") {
  ReplayConfig cfg;
  cfg.source_ip = 0x7F000002;  // 127.0.0.2: another host on loopback
  Stamps got;
  ReceiverCounters rx{};
  const ReplayStats st = replay_into(cfg, 0x7F000001, got, &rx);
  CHECK(got.data.empty());
  CHECK(rx.wrong_source == st.sent_data + st.sent_position);
  CHECK(st.sent_data == 293);
}

TEST_CASE("the replayer refuses impossible fault probabilities", "[velodyne]") {
  ReplayConfig cfg;
  cfg.capture_path = "/nonexistent.pcap";
  ReplayStats st;
  std::string error;
  cfg.loss = 0.6;
  cfg.duplicate = 0.6;
  CHECK_FALSE(replay_capture(cfg, &st, &error));
  CHECK(error.find("sum to at most 1") != std::string::npos);
  cfg = ReplayConfig{};
  cfg.capture_path = "/nonexistent.pcap";
  cfg.reorder = -0.1;
  CHECK_FALSE(replay_capture(cfg, &st, &error));
  CHECK(error.find("in [0, 1]") != std::string::npos);
}
