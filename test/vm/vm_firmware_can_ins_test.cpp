// terrastatd's INS-over-CAN source against a real kernel (bench VM): INSPVACMP/INSPVASDCMP
// fast packets sent on vcan0 by another CAN_RAW socket reach LiveCanInsSource's own socket
// (opened from the [ins] keys as terrastatd opens it) with kernel receive stamps, and give
// the poses the serial path gives for the same trajectory (to the CMP logs' quantisation);
// no allocation per job. Negative control: with the source reading vcan2 (another bus)
// nothing arrives and no pose is made.
#include <catch2/catch.hpp>

#include <vector>

#include "firmware/live_can_ins.hpp"
#include "hal/can/socketcan.hpp"
#include "test/firmware/can_ins_script.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/vm/vm_support.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::test::can_ins;

// Sends the frames a message at a time (5 frames), each followed by one INS job: the
// source's socket buffer never holds more than a job's worth. Returns the allocations
// made by the jobs.
std::uint64_t send_and_poll(const std::vector<hal::CanFrame>& frames, hal::CanSocket& tx,
                            firmware::LiveCanInsSource& src, pipeline::Pipeline& p,
                            std::size_t& sent) {
  std::uint64_t allocations = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (tx.send(frames[i]) == hal::CanIo::ok) {
      ++sent;
    }
    if (i % 5 == 4 || i + 1 == frames.size()) {
      (void)test::vm::wait_readable(src.socket().native_handle(), 200);
      const test::AllocationScope scope;
      (void)src.poll(pipeline::GpsNs{0}, p);
      allocations += scope.count();
    }
  }
  const test::AllocationScope scope;
  (void)src.poll(pipeline::GpsNs{0}, p);  // anything late
  return allocations + scope.count();
}

void open_tx(hal::CanSocket& tx) {
  hal::CanSocketOptions o;
  o.fd = false;
  const hal::CanOpenStatus st = tx.open("vcan0", o);
  INFO("open vcan0: " << hal::to_string(st));
  REQUIRE(st == hal::CanOpenStatus::ok);
}

}  // namespace

TEST_CASE("INS over CAN on vcan0 gives the serial path's poses", "[vm][can][firmware]") {
  const auto traj = trajectory();
  auto serial = serial_run(traj);
  REQUIRE(serial->ins().counters().poses == kSolutions);
  const std::vector<hal::CanFrame> frames = can_frames(traj);

  config::LiveInputConfig c;
  c.ins_source = "can";
  c.ins_can_interface = "vcan0";
  firmware::LiveCanInsSource src;
  std::string error;
  REQUIRE(src.open(c, 18, &error));
  hal::CanSocket tx;
  open_tx(tx);
  auto can = make_pipeline();
  std::size_t sent = 0;
  CHECK(send_and_poll(frames, tx, src, *can, sent) == 0);
  CHECK(sent == frames.size());
  CHECK(src.counters().frames == frames.size());
  CHECK(src.counters().no_stamp == 0);  // the kernel stamped every frame
  CHECK(src.counters().receive_errors == 0);
  CHECK(src.counters().samples == kSolutions);
  CHECK(src.fast_packets().sequence_errors == 0);
  CHECK(can->ins().counters().poses == kSolutions);
  const PoseDiff d = compare(*serial, *can, traj);
  CHECK(d.looked_up == kSolutions);
  // As the host test: half the CMP steps (0.1 mm; 0.005 deg) bound the difference.
  CHECK(d.position_m <= 1e-4);
  CHECK(d.attitude_rad <= 0.005 * kDeg + 1e-9);
}

TEST_CASE("INS over CAN: a source on another bus sees nothing", "[vm][can][firmware]") {
  const auto traj = trajectory();
  const std::vector<hal::CanFrame> frames = can_frames(traj);
  config::LiveInputConfig c;
  c.ins_source = "can";
  c.ins_can_interface = "vcan2";
  firmware::LiveCanInsSource src;
  std::string error;
  REQUIRE(src.open(c, 18, &error));
  hal::CanSocket tx;
  open_tx(tx);
  auto p = make_pipeline();
  std::size_t sent = 0;
  (void)send_and_poll(std::vector<hal::CanFrame>(frames.begin(), frames.begin() + 50), tx, src, *p,
                      sent);
  CHECK(sent == 50);
  CHECK(src.counters().frames == 0);
  CHECK(p->ins().counters().poses == 0);
}
