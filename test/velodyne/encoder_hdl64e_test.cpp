// HDL-64E encoder -> decoder round trip, strongest, last and dual return. The scene is
// analytic (a range per laser and beam azimuth, some lasers with a second, farther echo, one
// dead laser); each scene call records what the encoder asked. The decoder must give back
// every return exactly once: its laser, its echo (strongest/last), its firing time against
// the HDL-64E timing table written out here by hand from protocols.md (VeloView's, stamp =
// last firing), its direction within the 0.01 deg block-azimuth quantisation and its range
// within half the 2 mm distance LSB. Counts (returns, no-returns, dual duplicates) exact.
// Negative controls: upper and lower blocks swapped (whole, and data only under the right
// flags) must be caught. (This test found the decoder's vectorised path stamping HDL-64E dual
// returns with the single-return in-group times, up to 9.6 us off.)
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/common/top_of_hour.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/encoder.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

constexpr double kPi = std::numbers::pi;
constexpr std::uint8_t kDeadLaser = 7;

struct Call {
  std::uint8_t laser;
  double azimuth, elevation;
  SceneReturn ret;
};

// A "flower" wall whose range depends on the laser (upper and lower lasers 1.6 m apart, so
// a swapped block shows) and on the azimuth (so an azimuth error shows).
SceneReturn analytic(std::uint8_t laser, double az) {
  if (laser == kDeadLaser) {
    return {};
  }
  SceneReturn r;
  r.range_m = 4.0 + 0.05 * laser + 1.5 * std::sin(2.0 * az);
  r.intensity = static_cast<std::uint8_t>(laser * 2);
  if (laser % 3 == 0) {  // an edge: a second echo from behind it
    r.last_range_m = r.range_m + 2.0 + 0.01 * laser;
    r.last_intensity = static_cast<std::uint8_t>(laser + 100);
  }
  return r;
}

Calibration test_calibration() {
  Calibration c = simulated_hdl64e_calibration();
  for (std::size_t k = 0; k < 64; ++k) {  // azimuth offsets of a few degrees, as real units
    c.lasers[k].rot_rad = (static_cast<double>((k * 7) % 11) - 5.0) * 0.6 * kPi / 180.0;
  }
  return c;
}

// Firing time after the packet stamp (negative), protocols.md §1 HDL-64E, VeloView: counted
// back from the stamp; columns of 48 us (57.6 us dual), lasers fire in groups of 4.
TimeNs expected_offset_ns(std::size_t block, std::size_t channel, bool dual) {
  const std::array<double, 4> single_us{2.34, 3.54, 4.74, 6.0};
  const std::array<double, 4> dual_us{3.5, 4.7, 5.9, 7.2};
  const auto& g = dual ? dual_us : single_us;
  const std::size_t columns_after = dual ? (11 - block) / 4 : (11 - block) / 2;
  const std::size_t jr = 31 - channel;
  const std::size_t groups_after = jr / 4;  // whole groups of 4 lasers after this one
  const double us = (dual ? 57.6 : 48.0) * static_cast<double>(columns_after) + g[jr % 4] +
                    static_cast<double>(groups_after) * g[3];
  return -static_cast<TimeNs>(std::lround(us * 1000.0));
}

struct Expected {
  const Call* call;
  bool last;
  std::size_t block, channel;
};

// The returns a packet must decode to, in block and channel order.
std::vector<Expected> expected_points(const std::vector<Call>& calls, ReturnMode mode) {
  std::vector<Expected> e;
  const bool dual = mode == ReturnMode::kDual;
  const std::size_t columns = dual ? 3 : 6;
  for (std::size_t col = 0; col < columns; ++col) {
    const std::size_t blocks = dual ? 4 : 2;
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t b = col * blocks + k;
      const bool last_block = mode == ReturnMode::kLast || (dual && k >= 2);
      for (std::size_t j = 0; j < 32; ++j) {
        const Call& c = calls.at(col * 64 + (k % 2) * 32 + j);
        const bool has_last = c.ret.last_range_m > 0.0;
        if (c.ret.range_m <= 0.0 || (dual && last_block && !has_last)) {
          continue;  // no echo, or a dual duplicate
        }
        e.push_back({&c, last_block && has_last, b, j});
      }
    }
  }
  return e;
}

struct Tally {
  std::size_t mismatches = 0;
  double worst_az = 0.0;
  double worst_range = 0.0;
  std::size_t points = 0;
  std::array<std::size_t, 64> per_laser{};
};

void compare(std::span<const LidarPoint> got, const std::vector<Expected>& want, TimeNs stamp,
             ReturnMode mode, double lsb, Tally& t) {
  const bool dual = mode == ReturnMode::kDual;
  const bool last_mode = mode == ReturnMode::kLast;
  if (got.size() != want.size()) {
    t.mismatches +=
        1 + (got.size() > want.size() ? got.size() - want.size() : want.size() - got.size());
  }
  const std::size_t n = std::min(got.size(), want.size());
  for (std::size_t i = 0; i < n; ++i) {
    const LidarPoint& q = got[i];
    const Expected& w = want[i];
    const double range = std::hypot(q.x, q.y, q.z);
    const double r = w.last ? w.call->ret.last_range_m : w.call->ret.range_m;
    const double az = std::abs(std::remainder(q.azimuth_rad - w.call->azimuth, 2 * kPi));
    const double el = std::atan2(q.z, std::hypot(q.x, q.y));
    t.worst_az = std::max(t.worst_az, az);
    t.worst_range = std::max(t.worst_range, std::abs(range - r));
    const std::uint8_t intensity = w.last ? w.call->ret.last_intensity : w.call->ret.intensity;
    // A last-return packet's blocks are all "last", whether or not the echo was also the
    // strongest.
    const ReturnKind kind = w.last || last_mode ? ReturnKind::kLast : ReturnKind::kStrongest;
    // Range: half the distance LSB of rounding, plus float storage of x, y, z (~1e-6 at 10 m).
    // Azimuth: the block azimuth is rounded to 0.01 deg and the packet-average spin rate
    // carries that rounding into the advance: 0.01 deg bounds both.
    const bool ok = q.laser == w.call->laser && std::abs(range - r) <= lsb / 2 + 1e-5 &&
                    az <= 0.01 * kPi / 180.0 && std::abs(el - w.call->elevation) <= 1e-6 &&
                    q.intensity == static_cast<float>(intensity) && q.kind == kind &&
                    q.t_ns == stamp + expected_offset_ns(w.block, w.channel, dual);
    t.mismatches += ok ? 0U : 1U;
    ++t.per_laser[q.laser % 64];
  }
  t.points += got.size();
}

enum class Mutation : std::uint8_t { kNone, kSwapBlocks, kSwapData };

void mutate(DataPacket& p, Mutation m) {
  if (m == Mutation::kNone) {
    return;
  }
  // Blocks 0 and 1 (upper/lower of the first column): whole, or all but the 2-byte flag.
  const std::size_t from = m == Mutation::kSwapBlocks ? 0 : 2;
  for (std::size_t i = from; i < kBlockSize; ++i) {
    std::swap(p[i], p[kBlockSize + i]);
  }
}

struct Run {
  Tally tally;
  DecodeCounters counters;
  std::size_t boundaries = 0;
  std::size_t calls = 0;
  std::size_t packets = 0;
  double period_s = 0.0;
};

Run run(ReturnMode mode, double spin_hz, Mutation mutation, int packets, bool reference = false) {
  const Calibration cal = test_calibration();
  PacketEncoder enc;
  const TimeNs start = 1'700'000'000LL * kNsPerS + 345'678'000;
  REQUIRE(enc.init(Model::kHdl64e, cal, mode, spin_hz, 359.0, start));
  DecoderConfig cfg;
  cfg.model = Model::kHdl64e;
  cfg.hdl64e_return_mode = mode;
  cfg.reference_path = reference;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, cal));
  std::vector<Call> calls;
  auto scene = [&](std::uint8_t laser, double az, double el) {
    const SceneReturn r = analytic(laser, az);
    calls.push_back({laser, az, el, r});
    return r;
  };
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  Run result;
  for (int k = 0; k < packets; ++k) {
    calls.clear();
    const TimeNs t_packet = enc.next_packet_time_ns();
    DataPacket p = enc.next_packet(scene);
    mutate(p, mutation);
    const TimeNs stamp = resolve_top_of_hour(data_packet_toh_us(p), t_packet, 0).value();
    const DecodeResult r = dec.decode(p, stamp, out);
    result.boundaries += r.has_boundary ? 1U : 0U;
    result.calls += calls.size();
    compare(std::span<const LidarPoint>(out.data(), r.count), expected_points(calls, mode), stamp,
            mode, cal.distance_resolution_m, result.tally);
  }
  result.counters = dec.counters();
  result.packets = static_cast<std::size_t>(packets);
  result.period_s = static_cast<double>(enc.packet_period_ns()) * 1e-9;
  return result;
}

}  // namespace

TEST_CASE("HDL-64E packets written by the encoder decode back to the scene", "[velodyne]") {
  struct Case {
    ReturnMode mode;
    double spin_hz;
    double period_us;  // protocols.md: 3472.17 packets/s single, 5787.03 dual
  };
  for (const Case c :
       {Case{ReturnMode::kStrongest, 10.0, 288.0}, Case{ReturnMode::kLast, 15.0, 288.0},
        Case{ReturnMode::kDual, 10.0, 172.8}, Case{ReturnMode::kDual, 5.0, 172.8}}) {
    for (const bool reference : {false, true}) {  // the vectorised path and the checked one
      INFO("mode " << static_cast<int>(c.mode) << " at " << c.spin_hz << " Hz, reference "
                   << reference);
      const int packets = 400;
      const Run r = run(c.mode, c.spin_hz, Mutation::kNone, packets, reference);
      CHECK(r.period_s == Approx(c.period_us * 1e-6).epsilon(1e-12));
      CHECK(r.tally.mismatches == 0);
      CHECK(r.tally.worst_az <= 0.01 * kPi / 180.0);
      CHECK(r.tally.worst_range <= 0.001 + 1e-5);
      // One scene call per firing: 384 per packet single, 192 dual (the last blocks repeat).
      const bool dual = c.mode == ReturnMode::kDual;
      CHECK(r.calls == r.packets * (dual ? 192U : 384U));
      // Counts exact: the dead laser fires once per column (6 single, 3 dual), in dual both
      // its blocks are empty; lasers 0, 3, ..., 63 (22, less none dead) have a second echo.
      const std::size_t columns = dual ? 3 : 6;
      CHECK(r.counters.no_return == r.packets * columns * (dual ? 2U : 1U));
      const std::size_t with_last = 22;  // lasers divisible by 3 in 0..63
      CHECK(r.counters.dual_duplicate ==
            (dual ? r.packets * columns * (64U - 1U - with_last) : 0U));
      CHECK(r.counters.bad_block_flag == 0);
      CHECK(r.counters.azimuth_rate_invalid == 0);
      const std::size_t per_packet = dual ? columns * (63U + with_last) : columns * 63U;
      CHECK(r.tally.points == r.packets * per_packet);
      for (std::size_t l = 0; l < 64; ++l) {  // every laser, the dead one none
        const std::size_t per_laser =
            l == kDeadLaser ? 0U : columns * (dual && l % 3 == 0 ? 2U : 1U);
        CHECK(r.tally.per_laser[l] == r.packets * per_laser);
      }
      // Wraps between the first column (359 deg) and the last one.
      const auto cols = static_cast<double>(columns);
      const double last_s = r.period_s * (packets - 1.0 + (cols - 1.0) / cols);
      CHECK(r.boundaries ==
            static_cast<std::size_t>(std::floor((359.0 + 360.0 * c.spin_hz * last_s) / 360.0)));
    }
  }
}

TEST_CASE("HDL-64E upper and lower blocks swapped are caught", "[velodyne]") {
  for (const ReturnMode mode : {ReturnMode::kStrongest, ReturnMode::kDual}) {
    // Whole blocks swapped: the flags are out of place, the decoder drops both and counts.
    const Run whole = run(mode, 10.0, Mutation::kSwapBlocks, 20);
    CHECK(whole.counters.bad_block_flag == std::uint64_t{20} * 2);
    CHECK(whole.tally.mismatches > 0);
    // The lower lasers' data under the upper flag: accepted by the decoder, but every return
    // lands on the wrong laser and range, which the comparison must see.
    const Run data = run(mode, 10.0, Mutation::kSwapData, 20);
    CHECK(data.counters.bad_block_flag == 0);
    CHECK(data.tally.mismatches >= std::size_t{20} * 2 * 31);
  }
}

TEST_CASE("the HDL-64E encoder refuses what it cannot write", "[velodyne]") {
  PacketEncoder enc;
  Calibration cal = simulated_hdl64e_calibration();
  CHECK(cal.validate().empty());
  CHECK(enc.init(Model::kHdl64e, cal, ReturnMode::kDual, 10.0, 0.0, 0));
  CHECK_FALSE(enc.init(Model::kVlp16, *default_calibration(Model::kVlp16), ReturnMode::kDual, 10.0,
                       0.0, 0));  // 16/32-laser dual: not written
  CHECK_FALSE(enc.init(Model::kHdl64e, *default_calibration(Model::kHdl32e), ReturnMode::kStrongest,
                       10.0, 0.0, 0));
  cal.lasers[3].two_point = true;  // not inverted: refused rather than written wrong
  CHECK_FALSE(enc.init(Model::kHdl64e, cal, ReturnMode::kStrongest, 10.0, 0.0, 0));
  CHECK_FALSE(enc.init(Model::kHdl64e, simulated_hdl64e_calibration(), ReturnMode::kStrongest, 25.0,
                       0.0, 0));
}
