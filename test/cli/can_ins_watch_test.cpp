// The socket-free part of `terrastat ins --can` (tools/terrastat/can_ins_watch.hpp) on the
// INS-over-CAN test script (test/firmware/can_ins_script.hpp): a known trajectory encoded by
// the repository's INSPVACMP/INSPVASDCMP encoder into NMEA 2000 fast packets. The reference
// is the script's own numbers: how many frames of which PGN it made, how many solutions, the
// last solution's fix. Negative controls: a frame lost mid-message (a sequence error, one
// solution fewer, a drop in the status line) and an 11-bit frame (other traffic, not a drop).
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "hal/ins/n2k_fast_packet.hpp"
#include "hal/ins/time_base.hpp"
#include "test/firmware/can_ins_script.hpp"
#include "tools/terrastat/can_ins_watch.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::test::can_ins;

std::uint64_t frames_of(const std::vector<hal::CanFrame>& frames, std::uint32_t pgn) {
  std::uint64_t n = 0;
  for (const hal::CanFrame& f : frames) {
    n += hal::n2k::parse_j1939_id(f.id).pgn == pgn ? 1U : 0U;
  }
  return n;
}

// Feeds every frame, stamped `latency` after the solution time of the message it belongs to
// (the next INSPVACMP's time; a frame's own time is not known to the script).
void feed(cli::CanInsWatch& w, const std::vector<hal::CanFrame>& frames, TimeNs latency) {
  const auto traj = trajectory();
  std::size_t solution = 0;
  for (const hal::CanFrame& f : frames) {
    const TimeNs t =
        *hal::ins::gps_time_ns(kWeek, traj[std::min(solution, traj.size() - 1)].seconds);
    const std::uint64_t before = w.totals().samples;
    w.frame(f, t + latency);
    solution += w.totals().samples - before;
  }
}

}  // namespace

TEST_CASE("ins --can watch: counts, PGNs, the last fix and its latency", "[cli][can]") {
  const auto traj = trajectory();
  const std::vector<hal::CanFrame> frames = can_frames(traj);
  cli::CanInsWatch w;
  feed(w, frames, 12 * kNsPerMs);
  CHECK(w.totals().frames == frames.size());
  CHECK(w.totals().samples == kSolutions);
  CHECK(w.drops() == 0);
  REQUIRE(w.last_fix().has_value());
  const auto& fix = *w.last_fix();
  // The CMP encoding's steps (ins_can_encode.hpp): 180/2^39 deg (3.3e-10 deg) and 0.1 mm;
  // half a step bounds the rounding (plus 1e-9 m: the double arithmetic at 100 m, where the
  // script's height lands exactly half a step from the grid).
  CHECK(std::abs(fix.latitude_deg - traj.back().lat) <= 2e-10);
  CHECK(std::abs(fix.longitude_deg - traj.back().lon) <= 2e-10);
  CHECK(std::abs(fix.height_ellipsoid_m - traj.back().height) <= 5e-5 + 1e-9);
  CHECK(fix.ins_status == 3);
  CHECK(fix.has_sigma);
  CHECK(fix.t_gps_ns == *hal::ins::gps_time_ns(kWeek, traj.back().seconds));
  REQUIRE(w.last_latency_ns().has_value());
  CHECK(*w.last_latency_ns() == 12 * kNsPerMs);

  const std::string s = w.status("ins --can vcan0", 1.0, false);
  INFO(s);
  // The script: one INSPVACMP (5 frames) per solution, one INSPVASDCMP (5) every 20.
  CHECK(frames_of(frames, 130816) == static_cast<std::uint64_t>(5 * kSolutions));
  CHECK(frames_of(frames, 130817) == static_cast<std::uint64_t>(5 * kSolutions / 20));
  CHECK(s.find("vcan0 1 s: NovAtel INSPVACMP/INSPVASDCMP; 1050 frames/s (PGN 130816 1000, "
               "130817 50), 200 solutions/s") != std::string::npos);
  CHECK(s.find("drops: 0 in this second") != std::string::npos);
  CHECK(s.find("GPS week 2400, 216000.995 s; received 12.0 ms after it") != std::string::npos);
  CHECK(s.find("45.3500199, -75.9199363 deg, 100.05 m, INS 3") != std::string::npos);
  CHECK(s.find("0.020 0.020 0.030 m") != std::string::npos);
  // A new interval: nothing arrived in it.
  const std::string next = w.status("ins --can vcan0", 2.0, true);
  CHECK(next.find("no INS PGN; 0 frames/s (none), 0 solutions/s\n  drops: 0") != std::string::npos);
  CHECK(std::count(next.begin(), next.end(), '\n') + 1 == cli::CanInsWatch::kBlockLines);
}

TEST_CASE("ins --can watch: a lost frame is a drop, an 11-bit frame other traffic", "[cli][can]") {
  const auto traj = trajectory();
  std::vector<hal::CanFrame> frames = can_frames(traj);
  // Frame 7 is the third frame of the first INSPVACMP (after the 5-frame INSPVASDCMP).
  frames.erase(frames.begin() + 7);
  hal::CanFrame standard;
  standard.id = 0x123;
  standard.len = 8;
  frames.push_back(standard);
  cli::CanInsWatch w;
  feed(w, frames, 0);
  CHECK(w.totals().samples == kSolutions - 1);
  CHECK(w.fast_packets().sequence_errors >= 1);
  CHECK(w.totals().standard == 1);
  CHECK(w.drops() >= 1);
  const std::string s = w.status("x", 1.0, false);
  CHECK(s.find("drops: 0 in this second") == std::string::npos);
  CHECK(s.find(", 199 solutions/s") != std::string::npos);
  CHECK(s.find("1 11-bit frames, 0 messages of other PGNs") != std::string::npos);
}

TEST_CASE("ins --can watch: nothing decoded says so", "[cli][can]") {
  cli::CanInsWatch w;
  const std::string s = w.status("x", 1.0, false);
  CHECK(s.find("no INS solution decoded") != std::string::npos);
  CHECK(s.find("last fix: none") != std::string::npos);
  CHECK_FALSE(w.last_fix().has_value());
}
