// nebula's reference cloud for the 4th scan of its VLP-16 dual-return capture
// (SOURCE-nebula-velodyne.txt: min_range 0.3, max_range 300, angles 0..359, calib VLP16.yaml).
// nebula rounds the corrected azimuth to 0.01 deg and, in dual mode, takes the azimuth of
// an odd (strongest) block from the next block pair and does not interpolate blocks 9..11
// (vlp16_decoder.cpp unpack). Those are properties of the reference, not of the sensor, so
// the test predicts nebula's azimuth for every decoded return and checks: the same set of
// returns (ring, range, intensity, kind), range-dependent geometry exactly, and the full
// position where nebula's azimuth is the standard interpolation (even blocks 0..8).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "hal/velodyne/calibration.hpp"
#include "test/support/shared_data.hpp"
#include "test/velodyne/capture_support.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct NebulaPoint {
  float x, y, z;
  std::uint8_t intensity, return_type;
  std::uint16_t channel;
  float azimuth, elevation, distance;
};

std::vector<NebulaPoint> read_pcd_vlp16(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  const std::size_t at = s.find("DATA binary\n") + 12;
  std::vector<NebulaPoint> out((s.size() - at) / 32);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const char* r = s.data() + at + 32 * k;
    std::memcpy(&out[k].x, r, 12);
    out[k].intensity = static_cast<std::uint8_t>(r[12]);
    out[k].return_type = static_cast<std::uint8_t>(r[13]);
    std::memcpy(&out[k].channel, r + 14, 2);
    std::memcpy(&out[k].azimuth, r + 16, 12);
  }
  return out;
}

struct Decoded {
  LidarPoint p;
  std::size_t packet;
  int block;
  long nebula_az;       // predicted, 0.01 deg
  double az_tolerance;  // 0.01 deg
  bool standard;        // nebula's azimuth follows the usual interpolation here
  bool matched = false;
};

int az_of(const std::vector<std::uint8_t>& pkt, int b) {
  return load_le16(pkt.data() + static_cast<std::size_t>(b) * kBlockSize + 2);
}

// nebula's dual-mode azimuth for a return of block b fired dt_ns after its pair started:
// base = azimuth of block b+1 (the next pair's for odd b), rate = difference to block b+2,
// which is zero for odd blocks (same pair) and forced to zero for blocks 10 and 11.
// Also returns how far (in 0.01 deg) that may lie from this decoder's azimuth: nebula's
// rounding (0.5) plus the gap between its local integer rate and the packet-average rate
// used here, times the firing's share of the pair period.
std::pair<long, double> predict_nebula_azimuth(const std::vector<std::uint8_t>& pkt, int b,
                                               double dt_ns) {
  const int base = b == 0 ? az_of(pkt, 0) : az_of(pkt, std::min(b + 1, 11));
  const int diff = b % 2 == 0 && b < 10 ? (az_of(pkt, b + 2) - base + 36000) % 36000 : 0;
  const double frac = dt_ns / 110592.0;
  const double average = ((az_of(pkt, 11) - az_of(pkt, 0) + 36000) % 36000) / 5.0;
  return {std::lround(base + diff * frac) % 36000, 0.5 + std::abs(diff - average) * frac};
}

std::vector<Decoded> decode_scan(std::size_t first, std::size_t last) {
  std::string error;
  const auto cal = load_calibration_file(
      test::shared_data("velodyne/nebula-vlp16-dual/VLP16.yaml").string(), &error);
  REQUIRE(cal);
  const auto pk = test::load_capture(
      test::shared_data("velodyne/nebula-vlp16-dual/nebula_vlp16_derived.pcap").string());
  REQUIRE(pk.size() == 603);
  DecoderConfig cfg;
  cfg.model = Model::kVlp16;
  cfg.min_range_m = 0.3 + 1e-9;  // nebula keeps distance > min_range
  cfg.max_range_m = 300.0;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, *cal));
  std::vector<LidarPoint> buf(PacketDecoder::max_points_per_packet());
  std::vector<Decoded> out;
  for (std::size_t k = first; k <= last; ++k) {
    const auto r = dec.decode(pk[k].payload, 0, buf);
    REQUIRE(dec.return_mode() == ReturnMode::kDual);
    for (std::size_t i = 0; i < r.count; ++i) {
      const LidarPoint& q = buf[i];
      const int g = static_cast<int>(q.t_ns / 110592);
      const int b = 2 * g + (q.kind == ReturnKind::kLast ? 0 : 1);
      const double dt = static_cast<double>(q.t_ns - TimeNs{g} * 110592);
      const auto [az, tol] = predict_nebula_azimuth(pk[k].payload, b, dt);
      out.push_back({q, k, b, az, tol, b % 2 == 0 && b <= 8});
    }
  }
  return out;
}

}  // namespace

TEST_CASE("VLP-16 dual return matches nebula's reference cloud", "[velodyne][data]") {
  const auto ref = read_pcd_vlp16(
      test::shared_data("velodyne/nebula-vlp16-dual/1673400472138016708.pcd").string());
  REQUIRE(ref.size() == 14831);
  // The 4th bag message holds packets 452..602; nebula's cloud also carries the overflow of
  // packet 451 (after its wrap) and stops at the wrap inside packet 602.
  std::vector<Decoded> mine = decode_scan(451, 602);
  std::multimap<std::pair<int, long>, std::size_t> index;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const LidarPoint& q = mine[i].p;
    index.insert({{q.ring, std::lround(std::hypot(q.x, q.y, q.z) / 0.002)}, i});
  }
  std::size_t unmatched = 0;
  for (const NebulaPoint& n : ref) {
    const long n_az = std::lround(n.azimuth * 18000.0 / M_PI) % 36000;
    auto [lo, hi] = index.equal_range({n.channel, std::lround(n.distance / 0.002)});
    Decoded* hit = nullptr;
    for (auto it = lo; it != hi; ++it) {
      Decoded& d = mine[it->second];
      if (!d.matched && std::abs(d.nebula_az - n_az) <= 1 &&
          d.p.intensity == static_cast<float>(n.intensity)) {
        hit = &d;
      }
    }
    if (hit == nullptr) {
      ++unmatched;
      continue;
    }
    hit->matched = true;
    const LidarPoint& q = hit->p;
    const double r_xy = std::hypot(n.x, n.y);
    // float arithmetic on both sides: 2e-6 relative
    CHECK(std::abs(q.z - n.z) <= 2e-6 * n.distance + 1e-6);
    CHECK(std::abs(std::hypot(q.x, q.y) - r_xy) <= 2e-6 * n.distance + 1e-6);
    if (hit->standard) {
      const double tol_rad = hit->az_tolerance * M_PI / 18000.0;
      CHECK(std::hypot(q.x - n.x, q.y - n.y) <= r_xy * tol_rad + 2e-6 * n.distance + 1e-6);
    }
  }
  CHECK(unmatched == 0);
  // Every return strictly inside the scan that nebula's filters keep must be in its cloud.
  std::size_t missing = 0;
  for (const Decoded& d : mine) {
    const bool inside = d.packet > 451 && d.packet < 602 && d.nebula_az <= 35900;
    missing += inside && !d.matched ? 1U : 0U;
  }
  CHECK(missing == 0);
}
