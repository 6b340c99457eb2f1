// The CAN cost-cell output on a real kernel (bench VM): the transmitter sends on vcan0
// through SocketCAN, a second socket feeds the receiver library, which rebuilds the region;
// `terrastat can-record` records the bus and the log decodes to the same snapshots; a full
// device queue (vcan1 behind a 1 kbit/s token bucket) paces frames over later jobs without
// a block; bus-off from an injected error frame stops the output until the restart, and
// the status frame then reports it.
#include <linux/can.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hal/can/candump_log.hpp"
#include "hal/can/cost_transmitter.hpp"
#include "test/cancost/cancost_fixture.hpp"
#include "test/vm/can_record_process.hpp"
#include "test/vm/tbf_qdisc.hpp"
#include "test/vm/vm_support.hpp"

using namespace terrastat;                 // NOLINT(google-build-using-namespace)
using namespace terrastat::test::cancost;  // NOLINT(google-build-using-namespace)
using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;
using terrastat::hal::CanOpenStatus;
using terrastat::hal::CanSocket;
using terrastat::hal::CanSocketOptions;
using terrastat::test::vm::monotonic_now_ns;
using terrastat::test::vm::wait_readable;

namespace {

void open_or_fail(CanSocket& s, const char* ifname, const CanSocketOptions& o = {}) {
  const CanOpenStatus st = s.open(ifname, o);
  INFO("open " << ifname << ": " << to_string(st) << " (errno " << s.last_errno() << ")");
  REQUIRE(st == CanOpenStatus::ok);
}

// Feeds every frame waiting on rx to the receiver; returns how many commits published.
int pump(CanSocket& rx, rx::CostReceiver& r, std::uint32_t now_ms) {
  int committed = 0;
  CanFrame f;
  while (wait_readable(rx.native_handle(), 20)) {
    const CanIo io = rx.receive(f);
    if (io == CanIo::ok) {
      committed += r.on_frame(f.id, f.extended, f.fd, f.data.data(), f.len, now_ms) ==
                           rx::FrameResult::committed
                       ? 1
                       : 0;
    } else if (io == CanIo::would_block) {
      break;
    }
  }
  return committed;
}

void inject_error_frame(std::uint32_t classes) {
  CanSocket raw;
  CanSocketOptions o;
  o.fd = false;
  open_or_fail(raw, "vcan0", o);
  can_frame k{};
  k.can_id = CAN_ERR_FLAG | classes;
  k.len = CAN_ERR_DLC;
  REQUIRE(::write(raw.native_handle(), &k, sizeof(k)) == static_cast<ssize_t>(sizeof(k)));
}

struct Rig {
  std::mt19937 rng{17};
  CanOutputConfig cfg;
  TravLayer layer{random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4)};
  LayerSnapshot ls{layer, 0.8, 0.0, 0.0, 0.3, 0};
  std::uint32_t now_ms = 1000;

  void step(hal::CostTransmitter& tx, const OutputHealth& h = healthy()) {
    now_ms += 100;
    ls.snap.vehicle_x_m += 0.2;
    ls.snap.stamp_vehicle_ns = static_cast<TimeNs>(now_ms) * kNsPerMs;
    tx.job(&ls.snap, h, ls.snap.stamp_vehicle_ns, ls.snap.stamp_vehicle_ns);
  }
};

}  // namespace

TEST_CASE("transmitter on vcan0, receiver rebuilds the region", "[vm][cancost]") {
  Rig rig;
  CanSocket txs;
  CanSocket rxs;
  open_or_fail(txs, "vcan0");
  open_or_fail(rxs, "vcan0");
  hal::SocketTxPort port(txs);
  hal::CostTransmitter tx;
  REQUIRE(tx.init(rig.cfg, port) == nullptr);
  rx::CostReceiver r;
  r.init(receiver_config(rig.cfg));
  int committed = 0;
  for (int c = 0; c < 12; ++c) {
    rig.step(tx);
    committed += pump(rxs, r, rig.now_ms);
  }
  CHECK(committed == 12);
  CHECK(tx.counters().cycles_completed == 12);
  CHECK(r.counters().crc_errors == 0);
  CHECK(r.counters().lost_frames == 0);
  REQUIRE(r.has_snapshot());
  // After the refresh has gone through, the region equals the layer under it.
  if (r.header().pending_blocks == 0) {
    std::uint32_t mismatches = 0;
    for (std::uint32_t j = 0; j < r.header().ny; ++j) {
      for (std::uint32_t i = 0; i < r.header().nx; ++i) {
        mismatches += r.code(i, j) == expected_code(rig.layer, r.header(), i, j, 0.8) ? 0U : 1U;
      }
    }
    CHECK(mismatches == 0);
  }
  CHECK(r.usable(rig.now_ms));
}

TEST_CASE("the bus recorded and the log decodes to the same snapshots", "[vm][cancost]") {
  // `terrastat can-record` (no can-utils: the same in both guests) logs vcan0 as candump -L
  // would; the log read back through the receiver library must give every frame sent and
  // every cycle's commit.
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/cancost-record";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  test::vm::CanRecordProcess recorder;
  REQUIRE(recorder.start(TERRASTAT_BINARY, "vcan0", dir + "/bus.log", {}, dir + "/stderr.txt"));
  Rig rig;
  // Ten jobs per cycle, 15 ms apart: bursts of ~15 frames (a recorder under emulation reads
  // those before its socket buffer fills; a whole cycle's burst once lost frames there).
  rig.cfg.slices_per_period = 10;
  CanSocket txs;
  open_or_fail(txs, "vcan0");
  hal::SocketTxPort port(txs);
  hal::CostTransmitter tx;
  REQUIRE(tx.init(rig.cfg, port) == nullptr);
  for (int c = 0; c < 6; ++c) {
    rig.step(tx);
    for (int s = 1; s < 10; ++s) {
      ::usleep(15'000);
      tx.job(&rig.ls.snap, healthy(), rig.ls.snap.stamp_vehicle_ns, 0);
    }
  }
  const std::uint64_t sent = tx.counters().frames_sent;
  CHECK(recorder.stop() == 0);
  INFO(test::vm::read_text(dir + "/stderr.txt"));
  rx::CostReceiver r;
  r.init(receiver_config(rig.cfg));
  std::uint64_t lines = 0;
  int committed = 0;
  std::ifstream log(dir + "/bus.log");
  std::string line;
  while (std::getline(log, line)) {
    hal::CandumpRecord rec;
    REQUIRE(hal::parse_candump_line(line, rec));
    if (rec.frame.id == test::vm::kRecordMarkerId && !rec.frame.extended) {
      continue;  // the recorder's start-up markers
    }
    ++lines;
    committed += r.on_frame(rec.frame.id, rec.frame.extended, rec.frame.fd, rec.frame.data.data(),
                            rec.frame.len, rig.now_ms) == rx::FrameResult::committed
                     ? 1
                     : 0;
  }
  CHECK(lines == sent);
  CHECK(committed == 6);
  CHECK(r.counters().crc_errors == 0);
}

TEST_CASE("a full device queue paces the cycle over later jobs, never blocking", "[vm][cancost]") {
  // 125 B/s with a 1600-byte bucket: the first burst passes, then the qdisc refuses.
  REQUIRE(terrastat::test::vm::replace_root_tbf("vcan1", 125, 1600, 1000) == 0);
  Rig rig;
  CanSocket txs;
  open_or_fail(txs, "vcan1");
  hal::SocketTxPort port(txs);
  hal::CostTransmitter tx;
  REQUIRE(tx.init(rig.cfg, port) == nullptr);
  TimeNs longest = 0;
  std::uint64_t sent_after_refusal = 0;  // frames later jobs got out after a refusal
  for (int c = 0; c < 8; ++c) {
    const std::uint64_t refused = tx.counters().tx_no_buffer;
    const std::uint64_t sent = tx.counters().frames_sent;
    const TimeNs t0 = monotonic_now_ns();
    rig.step(tx);
    longest = std::max(longest, monotonic_now_ns() - t0);
    if (refused > 0) {
      sent_after_refusal += tx.counters().frames_sent - sent;
    }
    ::usleep(200'000);  // the bucket refills a little (25 B: one or two frames)
  }
  INFO("frames sent " << tx.counters().frames_sent << ", refused " << tx.counters().tx_no_buffer
                      << ", completed " << tx.counters().cycles_completed);
  CHECK(tx.counters().tx_no_buffer >= 2);      // refused, retried, refused again
  CHECK(tx.counters().cycles_deferred >= 1);   // a cycle still going out when the next was due
  CHECK(sent_after_refusal > 0);               // the refused frames went out later
  CHECK(tx.counters().cycles_abandoned == 0);  // nothing dropped
  // A job never waits for the queue. A send that blocked here would wait for the bucket:
  // 16 bytes at 125 B/s is 128 ms per frame, and dozens of frames of the cycle were
  // still queued behind it, so blocking would show as seconds. 2 s leaves room for a job's
  // own work (the region sampling) under emulation on a loaded host, which reached 80 ms.
  CHECK(longest < 2 * kNsPerS);
}

TEST_CASE("bus-off stops the output until the restart; the status reports it", "[vm][cancost]") {
  Rig rig;
  CanSocket txs;
  CanSocket rxs;
  open_or_fail(txs, "vcan0");
  open_or_fail(rxs, "vcan0");
  hal::SocketTxPort port(txs);
  hal::CostTransmitter tx;
  REQUIRE(tx.init(rig.cfg, port) == nullptr);
  rx::CostReceiver r;
  r.init(receiver_config(rig.cfg));
  rig.step(tx);
  pump(rxs, r, rig.now_ms);
  inject_error_frame(CAN_ERR_BUSOFF | CAN_ERR_CRTL);
  ::usleep(10'000);
  const std::uint64_t before = tx.counters().frames_sent;
  rig.step(tx);
  rig.step(tx);
  CHECK(tx.counters().jobs_in_bus_off == 2);
  CHECK(tx.counters().frames_sent == before);
  inject_error_frame(CAN_ERR_RESTARTED);
  ::usleep(10'000);
  rig.step(tx);
  pump(rxs, r, rig.now_ms);
  CHECK(tx.link().bus_off_events == 1);
  CHECK(r.status().bus_off_count == 1);
  CHECK((r.status().reasons & kReasonBusOffRecovered) != 0);
}
