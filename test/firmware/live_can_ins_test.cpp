// terrastatd's INS-over-CAN source (firmware/live_can_ins.hpp) through a scripted CAN port:
// one trajectory sent as NovAtel INSPVAX bytes (the serial path) into one pipeline and as
// INSPVACMP + INSPVASDCMP NMEA 2000 fast packets (the CAN path) into another must give the
// same poses in the pose history, to the CMP logs' quantisation; every frame is read, the
// job bound and each failure cause is counted; nothing is allocated per job. Negative
// control: one fast-packet frame lost loses exactly that solution (counted): one pose fewer.
#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <memory>
#include <vector>

#include "config/firmware_config.hpp"
#include "firmware/live_can_ins.hpp"
#include "hal/ins/ins_can_encode.hpp"
#include "hal/ins/n2k_fast_packet.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/stages.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using namespace terrastat;
namespace hn = hal::n2k;

constexpr std::uint16_t kWeek = 2400;
constexpr double kT0 = 216000.0;  // seconds of week: Wednesday noon
constexpr int kSolutions = 200;   // 1 s at 200 Hz
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Solution {
  double seconds, lat, lon, height, east, roll, pitch, azimuth;
};

// A drive east at 5 m/s with a slow yaw and some roll and pitch; whole milliseconds (the CMP
// log's time step), so both paths stamp each pose alike.
std::vector<Solution> trajectory() {
  std::vector<Solution> s;
  for (int i = 0; i < kSolutions; ++i) {
    const double t = 0.005 * i;
    s.push_back({kT0 + t, 45.35 + 1e-7 * i, -75.92 + 6.4e-5 * t, 100.0 + 0.05 * t, 5.0,
                 0.5 * std::sin(3.0 * t), -0.3 * std::cos(2.0 * t), 90.0 + 4.0 * t});
  }
  return s;
}

constexpr std::array<float, 9> kSigma{0.02F, 0.02F, 0.03F, 0.02F, 0.02F,
                                      0.02F, 0.01F, 0.01F, 0.02F};

std::unique_ptr<pipeline::Pipeline> make_pipeline() {
  const config::FirmwareConfig fw = config::default_firmware_config();
  return std::make_unique<pipeline::Pipeline>(
      fw.pipeline, *hal::velodyne::default_calibration(fw.pipeline.lidar.model));
}

// The serial path: INSPVAX frames (with sigmas) into the pipeline's bytes entry.
std::unique_ptr<pipeline::Pipeline> serial_run(const std::vector<Solution>& traj) {
  auto p = make_pipeline();
  std::array<std::byte, hal::novatel::kInsPvaXFrameBytes> buf{};
  for (const Solution& s : traj) {
    hal::novatel::Header h;
    h.week = kWeek;
    h.ms_of_week = static_cast<std::uint32_t>(std::llround(s.seconds * 1000.0));
    h.time_status = 180;
    hal::novatel::InsPva v;
    v.week = kWeek;
    v.seconds = s.seconds;
    v.latitude_deg = s.lat;
    v.longitude_deg = s.lon;
    v.height_m = s.height;
    v.east_mps = s.east;
    v.roll_deg = s.roll;
    v.pitch_deg = s.pitch;
    v.azimuth_deg = s.azimuth;
    v.ins_status = 3;
    v.position_type = 56;
    v.has_sigma = true;
    v.sigma = kSigma;
    const std::size_t n = hal::novatel::encode_inspvax(h, v, buf);
    REQUIRE(n > 0);
    p->ins_bytes(std::span<const std::byte>(buf.data(), n));
  }
  return p;
}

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

void append_fast_packet(ScriptedPort& port, std::uint32_t pgn, std::uint8_t seq,
                        std::span<const std::uint8_t> payload) {
  std::array<hal::CanFrame, 32> frames{};
  const std::size_t n =
      hn::encode_fast_packet({.priority = 3, .pgn = pgn, .source = 0x80}, seq, payload, frames);
  REQUIRE(n > 0);
  for (std::size_t i = 0; i < n; ++i) {
    port.script.push_back({hal::CanIo::ok, frames[i]});
  }
}

// The CAN path's frames: an INSPVASDCMP (the week, the sigmas) every 20 solutions, starting
// before the first, and an INSPVACMP per solution.
void script_can(const std::vector<Solution>& traj, ScriptedPort& port) {
  std::array<std::uint8_t, hal::ins::kInsPvaCmpBytes> cmp{};
  std::array<std::uint8_t, hal::ins::kInsPvaSdCmpBytes> sd{};
  std::uint8_t seq = 0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const Solution& s = traj[i];
    if (i % 20 == 0) {
      hal::ins::InsPvaSdCmp d;
      d.week = kWeek;
      d.seconds = s.seconds;
      d.sigma = kSigma;
      REQUIRE(hal::ins::encode_inspvasdcmp(d, sd) == sd.size());
      append_fast_packet(port, 130817, seq++ & 7U, sd);
    }
    hal::ins::InsPvaCmp c;
    c.seconds = s.seconds;
    c.ins_status = 3;
    c.position_type = 56;
    c.latitude_deg = s.lat;
    c.longitude_deg = s.lon;
    c.height_m = s.height;
    c.east_mps = s.east;
    c.roll_deg = s.roll;
    c.pitch_deg = s.pitch;
    c.azimuth_deg = s.azimuth;
    REQUIRE(hal::ins::encode_inspvacmp(c, cmp) == cmp.size());
    append_fast_packet(port, 130816, seq++ & 7U, cmp);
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

// Worst difference between the two pipelines' pose histories at each solution time.
struct PoseDiff {
  double position_m = 0.0, attitude_rad = 0.0;
  std::size_t looked_up = 0;
};
PoseDiff compare(pipeline::Pipeline& a, pipeline::Pipeline& b, const std::vector<Solution>& traj) {
  const TimeNs end = *hal::ins::gps_time_ns(kWeek, traj.back().seconds) + kNsPerS;
  (void)a.map_job(pipeline::GpsNs{end}, pipeline::MonoNs{0});  // the rings into the histories
  (void)b.map_job(pipeline::GpsNs{end}, pipeline::MonoNs{0});
  PoseDiff d;
  for (const Solution& s : traj) {
    const TimeNs t = *hal::ins::gps_time_ns(kWeek, s.seconds);
    const auto pa = a.map().poses().at(t);
    const auto pb = b.map().poses().at(t);
    if (!pa.ok() || !pb.ok()) {
      continue;
    }
    ++d.looked_up;
    d.position_m = std::max({d.position_m, std::abs(pa.pose.x - pb.pose.x),
                             std::abs(pa.pose.y - pb.pose.y), std::abs(pa.pose.z - pb.pose.z)});
    d.attitude_rad =
        std::max({d.attitude_rad, std::abs(pa.pose.roll - pb.pose.roll),
                  std::abs(pa.pose.pitch - pb.pose.pitch),
                  std::abs(std::remainder(pa.pose.yaw - pb.pose.yaw, 2 * 3.14159265358979323846))});
  }
  return d;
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
