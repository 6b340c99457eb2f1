// The INS gate and pose history on the real drives: the ProPak6 runs give the trajectory
// the SOURCE file describes; the IMU-less ProPak6 (all-zero INSPVAX) never reaches the map.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <string>

#include "hal/ins/ins_gate.hpp"
#include "test/ins/census.hpp"
#include "test/ins/pcap_stream.hpp"
#include "test/support/shared_data.hpp"

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;
using terrastat::test::pcap_payload;
using terrastat::test::read_file;
using terrastat::test::run_census;
using terrastat::test::shared_data;

namespace {

struct Drive {
  ins::InsGateStats gate;
  std::size_t poses = 0;
  double distance_m = 0.0;
  double duration_s = 0.0;
  double max_speed_mps = 0.0;  // horizontal, from the INS velocity
  double max_sigma_yaw = 0.0;
};

Drive drive(std::span<const std::byte> stream, const ins::InsGateConfig& config = {}) {
  ins::PoseHistory history({.capacity = 20000, .max_gap_ns = terrastat::kNsPerS});
  ins::InsGate gate(config, history);
  Drive d;
  bool have_prev = false;
  terrastat::Pose prev;
  run_census(stream, [&](const nv::Message& m) {
    if (gate.on_message(m) != ins::GateResult::kAccepted) {
      return;
    }
    const auto& pva = std::get<nv::InsPva>(m.body);
    d.max_speed_mps = std::max(d.max_speed_mps, std::hypot(pva.north_mps, pva.east_mps));
    const terrastat::Pose& p = history.newest();
    if (have_prev) {
      // Horizontal: the SOURCE distances are, and the height's noise would add ~50 %.
      d.distance_m += std::hypot(p.x - prev.x, p.y - prev.y);
    }
    d.max_sigma_yaw = std::max(d.max_sigma_yaw, p.sigma.yaw);
    prev = p;
    have_prev = true;
  });
  d.gate = gate.stats();
  d.poses = history.size();
  if (d.poses > 1) {
    d.duration_s = terrastat::to_seconds(history.newest().t_ns - history.oldest().t_ns);
  }
  return d;
}

}  // namespace

TEST_CASE("propak6-ins-ppp: 114 s, about 77 m at up to 1.05 m/s", "[ins][data]") {
  const Drive d = drive(read_file(shared_data("novatel/propak6-ins-ppp_stream.bin")));
  CHECK(d.gate.accepted == 2289);
  CHECK(d.poses == 2289);
  CHECK(d.gate.rejected_status == 0);
  CHECK(d.gate.status_changes == 0);
  CHECK(d.duration_s == Approx(114.4).margin(0.1));
  CHECK(d.distance_m == Approx(77.0).margin(1.0));
  CHECK(d.max_speed_mps <= 1.05);
  CHECK(d.max_speed_mps > 1.0);
  CHECK(d.max_sigma_yaw > 0.0);
}

TEST_CASE("propak6-span-fix: 106 s, about 61 m", "[ins][data]") {
  const auto s = pcap_payload(shared_data("novatel/propak6-span-fix.pcap.gz"));
  ins::InsGateConfig cfg;
  cfg.good_status_mask = (1U << 3U) | (1U << 6U) | (1U << 7U);
  const Drive d = drive(s.bytes, cfg);
  INFO("accepted " << d.gate.accepted << " status " << d.gate.rejected_status);
  CHECK(d.gate.accepted + d.gate.rejected_status == 1064);
  CHECK(d.duration_s == Approx(106.0).margin(1.0));
  CHECK(d.distance_m == Approx(61.0).margin(1.0));
}

TEST_CASE("propak6-basic-fix: the all-zero INSPVAX is rejected by INS status", "[ins][data]") {
  const auto s = pcap_payload(shared_data("novatel/propak6-basic-fix.pcap.gz"));
  std::size_t inspvax = 0;
  std::size_t zero = 0;
  run_census(s.bytes, [&](const nv::Message& m) {
    if (const auto* p = std::get_if<nv::InsPva>(&m.body)) {
      ++inspvax;
      // "All zero" on the wire means ECEF (0,0,0): latitude -90, height -6356715 m.
      const bool empty = p->ins_status == 1 && p->north_mps == 0.0 && p->east_mps == 0.0 &&
                         p->roll_deg == 0.0 && p->pitch_deg == 0.0 && p->azimuth_deg == 0.0;
      zero += empty ? 1 : 0;
    }
  });
  REQUIRE(inspvax > 0);
  CHECK(zero == inspvax);
  const Drive d = drive(s.bytes);
  CHECK(d.gate.rejected_status == inspvax);
  CHECK(d.gate.accepted == 0);
  CHECK(d.poses == 0);
}

TEST_CASE("OEM7 desk test: INSPVAS take their sigmas from INSSTDEV", "[ins][data]") {
  ins::InsGateConfig cfg;
  cfg.good_status_mask = (1U << 3U) | (1U << 7U);  // the desk unit reports ALIGNMENT_COMPLETE
  const Drive d = drive(read_file(shared_data("novatel/ins1.gps")), cfg);
  INFO("accepted " << d.gate.accepted << " no sigma " << d.gate.rejected_no_sigma << " status "
                   << d.gate.rejected_status);
  CHECK(d.gate.stdev_updates == 29);
  CHECK(d.gate.accepted + d.gate.rejected_no_sigma + d.gate.rejected_status == 243);
  CHECK(d.gate.accepted > 200);
  CHECK(d.distance_m < 5.0);  // stationary on a desk
}

TEST_CASE("propak6-ins-ppp with 1 % of its bytes bit-flipped: only true poses pass",
          "[ins][data]") {
  auto bytes = read_file(shared_data("novatel/propak6-ins-ppp_stream.bin"));
  const auto clean = bytes;
  std::mt19937 rng(2026);
  for (auto& b : bytes) {
    if (rng() % 100 == 0) {
      b ^= static_cast<std::byte>(1U << (rng() % 8));
    }
  }
  // The clean run's poses, by time, are the truth the damaged run must reproduce exactly.
  std::map<terrastat::TimeNs, terrastat::Pose> truth;
  {
    ins::PoseHistory h({.capacity = 4000, .max_gap_ns = terrastat::kNsPerS});
    ins::InsGate g({}, h);
    run_census(clean, [&](const nv::Message& m) {
      if (g.on_message(m) == ins::GateResult::kAccepted) {
        truth[h.newest().t_ns] = h.newest();
      }
    });
  }
  ins::PoseHistory h({.capacity = 4000, .max_gap_ns = terrastat::kNsPerS});
  ins::InsGate g({}, h);
  std::size_t accepted = 0;
  std::size_t wrong = 0;
  const auto c = run_census(bytes, [&](const nv::Message& m) {
    if (g.on_message(m) != ins::GateResult::kAccepted) {
      return;
    }
    ++accepted;
    const auto it = truth.find(h.newest().t_ns);
    // Same origin only if the first pose survived; compare the attitude, which is absolute.
    wrong += (it == truth.end() || it->second.yaw != h.newest().yaw ||
              it->second.roll != h.newest().roll)
                 ? 1U
                 : 0U;
  });
  CHECK(c.framer.crc_errors > 500);
  // An INSPVAX frame is 158 bytes: it survives intact with probability 0.99^158 (~20 %).
  const double expected = 2289.0 * std::pow(0.99, 158);
  CHECK(static_cast<double>(accepted) == Approx(expected).epsilon(0.25));
  CHECK(wrong == 0);
}
