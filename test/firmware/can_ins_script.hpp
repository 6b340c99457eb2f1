#pragma once
// Shared by the INS-over-CAN tests (test/firmware/live_can_ins_test.cpp on a scripted port,
// test/vm/vm_firmware_can_ins_test.cpp on vcan0): one INS trajectory as NovAtel INSPVAX
// bytes (the serial path) and as INSPVACMP + INSPVASDCMP NMEA 2000 fast packets (the CAN
// path), pipelines to feed them into, and the pose-by-pose comparison of two pipelines.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "config/firmware_config.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/ins/ins_can_encode.hpp"
#include "hal/ins/n2k_fast_packet.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/stages.hpp"

namespace terrastat::test::can_ins {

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
inline std::vector<Solution> trajectory() {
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

// The default pipeline with small global tile pools (the bench VM has 512 MiB; these tests
// map nothing).
inline std::unique_ptr<pipeline::Pipeline> make_pipeline() {
  config::FirmwareConfig fw = config::default_firmware_config();
  fw.pipeline.global.terrain.pool_tiles = 4;
  fw.pipeline.global.trav.pool_tiles = 4;
  return std::make_unique<pipeline::Pipeline>(
      fw.pipeline, *hal::velodyne::default_calibration(fw.pipeline.lidar.model));
}

// The serial path: INSPVAX frames (with sigmas) into the pipeline's bytes entry.
inline std::unique_ptr<pipeline::Pipeline> serial_run(const std::vector<Solution>& traj) {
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

inline void append_fast_packet(std::vector<hal::CanFrame>& out, std::uint32_t pgn, std::uint8_t seq,
                               std::span<const std::uint8_t> payload) {
  std::array<hal::CanFrame, 32> frames{};
  const std::size_t n =
      hn::encode_fast_packet({.priority = 3, .pgn = pgn, .source = 0x80}, seq, payload, frames);
  REQUIRE(n > 0);
  out.insert(out.end(), frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(n));
}

// The CAN path's frames: an INSPVASDCMP (the week, the sigmas) every 20 solutions, starting
// before the first, and an INSPVACMP per solution (5 frames each).
inline std::vector<hal::CanFrame> can_frames(const std::vector<Solution>& traj) {
  std::vector<hal::CanFrame> out;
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
      append_fast_packet(out, 130817, seq++ & 7U, sd);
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
    append_fast_packet(out, 130816, seq++ & 7U, cmp);
  }
  return out;
}

// Worst difference between the two pipelines' pose histories at each solution time.
struct PoseDiff {
  double position_m = 0.0, attitude_rad = 0.0;
  std::size_t looked_up = 0;
};
inline PoseDiff compare(pipeline::Pipeline& a, pipeline::Pipeline& b,
                        const std::vector<Solution>& traj) {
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

}  // namespace terrastat::test::can_ins
