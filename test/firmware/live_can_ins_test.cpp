// terrastatd's INS-over-CAN source (firmware/live_can_ins.hpp) through a scripted CAN port:
// one trajectory sent as NovAtel INSPVAX bytes (the serial path) into one pipeline and as
// INSPVACMP + INSPVASDCMP NMEA 2000 fast packets (the CAN path) into another must give the
// same poses in the pose history, to the CMP logs' quantisation; every frame is read, the
// job bound and each failure cause is counted; nothing is allocated per job. Negative
// control: one fast-packet frame lost loses exactly that solution (counted): one pose fewer.
#include <catch2/catch.hpp>

#include <vector>

#include "firmware/live_can_ins.hpp"
#include "test/firmware/can_ins_script.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::test::can_ins;

// A CAN port that hands out a script of frames, `per_job` of them until the test releases
// more (as frames arrive between jobs); error frames and link-down entries on request.
class ScriptedPort final : public hal::CanRxPort {
 public:
  struct Entry {
    hal::CanIo io = hal::CanIo::ok;
    hal::CanFrame frame;
  };
  std::vector<Entry> script;  // filled before the run: reads never allocate
  std::size_t next = 0;
  std::size_t released = 0;  // entries readable so far
  TimeNs stamp_realtime_ns = 0;
  hal::CanIo receive(hal::CanFrame& frame, TimeNs& rx_realtime_ns) noexcept override {
    if (next >= released || next >= script.size()) {
      return hal::CanIo::would_block;
    }
    const Entry& e = script[next++];
    frame = e.frame;
    rx_realtime_ns = stamp_realtime_ns;
    return e.io;
  }
};

void script_can(const std::vector<Solution>& traj, ScriptedPort& port) {
  for (const hal::CanFrame& f : can_frames(traj)) {
    port.script.push_back({hal::CanIo::ok, f});
  }
}

// Polls job by job, releasing `per_job` more frames before each; returns the allocations
// made by the polls.
std::uint64_t run_jobs(firmware::LiveCanInsSource& src, ScriptedPort& port, pipeline::Pipeline& p,
                       std::size_t per_job) {
  test::AllocationScope scope;
  while (port.next < port.script.size()) {
    port.released = std::min(port.script.size(), port.released + per_job);
    (void)src.poll(pipeline::GpsNs{0}, p);
  }
  (void)src.poll(pipeline::GpsNs{0}, p);  // nothing left: returns at once
  return scope.count();
}

}  // namespace

TEST_CASE("INS over CAN gives the serial path's poses, every frame counted", "[firmware][can]") {
  const auto traj = trajectory();
  auto serial = serial_run(traj);
  REQUIRE(serial->ins().counters().poses == kSolutions);

  auto can = make_pipeline();
  ScriptedPort port;
  script_can(traj, port);
  port.stamp_realtime_ns = 1'767'000'000LL * kNsPerS;
  firmware::LiveCanInsSource src;
  src.open_port(port, 18);
  CHECK(run_jobs(src, port, *can, 7) == 0);  // ~1.4 k frames/s in 5 ms jobs

  const auto& k = src.counters();
  CHECK(k.frames == port.script.size());
  CHECK(k.samples == kSolutions);
  CHECK(k.error_frames == 0);
  CHECK(k.no_stamp == 0);
  CHECK(k.frame_limit == 0);
  CHECK(src.fast_packets().completed == kSolutions + kSolutions / 20);
  CHECK(src.fast_packets().sequence_errors == 0);
  CHECK(can->ins().counters().poses == kSolutions);
  CHECK(can->ins().gate().accepted == kSolutions);
  // Clock evidence: every accepted pose observed.
  CHECK(src.clock().observations == kSolutions);
  CHECK(src.gps_minus_mono(pipeline::MonoNs{0}).has_value());

  const PoseDiff d = compare(*serial, *can, traj);
  CHECK(d.looked_up == kSolutions);
  // The CMP log's steps: latitude/longitude 180/2^39 deg (0.04 mm), height 0.1 mm; so half
  // of those plus the local frame's arithmetic, 0.1 mm. Attitude 0.01 deg: half a step
  // (8.7e-5 rad) plus the frame conversion's rounding.
  CHECK(d.position_m <= 1e-4);
  CHECK(d.attitude_rad <= 0.005 * kDeg + 1e-9);
  CHECK(d.attitude_rad > 0.0);  // the quantisation is real: not the same stream twice
}

TEST_CASE("a lost fast-packet frame loses its solution, counted", "[firmware][can]") {
  const auto traj = trajectory();
  auto serial = serial_run(traj);
  auto can = make_pipeline();
  ScriptedPort port;
  script_can(traj, port);
  // The third frame of solution 100's INSPVACMP (after 100 CMP and 6 SDCMP messages of 5
  // frames each) goes missing.
  const std::size_t lost = (100 + 6) * 5 + 2;
  port.script.erase(port.script.begin() + static_cast<std::ptrdiff_t>(lost));
  port.stamp_realtime_ns = 1'767'000'000LL * kNsPerS;
  firmware::LiveCanInsSource src;
  src.open_port(port, 18);
  CHECK(run_jobs(src, port, *can, 7) == 0);
  CHECK(src.counters().samples == kSolutions - 1);
  CHECK(src.fast_packets().sequence_errors + src.fast_packets().orphan >= 1);
  CHECK(can->ins().counters().poses == kSolutions - 1);
  const PoseDiff d = compare(*serial, *can, traj);
  CHECK(d.looked_up == kSolutions);  // the gap is one solution: interpolated over
  CHECK(can->map().poses().size() + 1 == serial->map().poses().size());
}

TEST_CASE("the CAN INS job is bounded and counts each read failure", "[firmware][can]") {
  auto p = make_pipeline();
  ScriptedPort port;
  hal::CanFrame f;
  f.extended = false;  // an 11-bit frame: not NMEA 2000, the decoder counts it
  f.id = 0x123;
  f.len = 8;
  for (int i = 0; i < 300; ++i) {
    port.script.push_back({hal::CanIo::ok, f});
  }
  port.script[10].io = hal::CanIo::error_frame;
  port.released = port.script.size();
  port.stamp_realtime_ns = 0;  // no kernel stamp: the read time is used, counted
  firmware::LiveCanInsSource src;
  src.open_port(port, 18);
  {
    test::AllocationScope scope;
    CHECK(src.poll(pipeline::GpsNs{0}, *p) == 255);  // 256 reads, one an error frame
    CHECK(scope.count() == 0);
  }
  CHECK(src.counters().frame_limit == 1);
  CHECK(src.counters().error_frames == 1);
  CHECK(src.counters().no_stamp == 255);
  CHECK(src.decoder().ignored_pgn == 255);
  CHECK(src.poll(pipeline::GpsNs{0}, *p) == 44);  // the rest, then would_block
  CHECK(src.counters().frame_limit == 1);
  port.script.push_back({hal::CanIo::link_down, f});
  port.script.push_back({hal::CanIo::ok, f});
  port.released = port.script.size();
  CHECK(src.poll(pipeline::GpsNs{0}, *p) == 0);  // the interface went down: job ends
  CHECK(src.counters().link_down == 1);
  CHECK(src.poll(pipeline::GpsNs{0}, *p) == 1);
  CHECK(src.counters().samples == 0);
  CHECK(p->ins().counters().poses == 0);
}

TEST_CASE("[ins] source and can_interface are validated", "[firmware][can][config]") {
  config::LiveInputConfig c;
  CHECK(config::check_live_ins(c) == nullptr);
  c.ins_source = "can";
  CHECK(config::check_live_ins(c) == nullptr);
  c.ins_source = "usb";
  CHECK(config::check_live_ins(c) != nullptr);
  c.ins_source = "can";
  for (const char* bad : {"", "can/0", "a:b", "with space", "0123456789abcdef"}) {
    c.ins_can_interface = bad;
    CHECK(config::check_live_ins(c) != nullptr);
  }
  // A missing interface is refused when the socket opens, with the interface named.
  c.ins_can_interface = "nosuchcan9";
  firmware::LiveCanInsSource src;
  std::string error;
  CHECK_FALSE(src.open(c, 18, &error));
  CHECK(error.find("nosuchcan9") != std::string::npos);
}
