// Encoder -> decoder round trip for the two models the encoder writes. The scene records
// the true beam direction of every firing; the decoder must give each return back with
// its laser, its exact firing time, its direction to within the 0.01 deg quantisation of
// the block azimuth, and its range to within half a distance LSB.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/common/top_of_hour.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/point_scene.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct Truth {
  std::uint8_t laser;
  double azimuth, elevation, range;
};

// A "flower" wall: the range depends on the beam azimuth so that azimuth errors show up.
double flower(double az) { return 6.0 + 2.0 * std::sin(3.0 * az); }

void round_trip(Model model, double spin_hz) {
  const Calibration cal = *default_calibration(model);
  PacketEncoder enc;
  const TimeNs start = 1'700'000'000LL * kNsPerS + 123'456'789;
  REQUIRE(enc.init(model, cal, ReturnMode::kStrongest, spin_hz, 359.0, start));
  DecoderConfig cfg;
  cfg.model = model;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, cal));
  std::vector<Truth> truth;
  auto scene = [&](std::uint8_t laser, double az, double el) {
    const double r = flower(az);
    if (laser == 5) {
      return SceneReturn{0.0, 0};  // a dead channel: no return
    }
    truth.push_back({laser, az, el, r});
    return SceneReturn{r, static_cast<std::uint8_t>(laser * 3)};
  };
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  std::size_t boundaries = 0;
  double worst_az = 0.0;
  for (int k = 0; k < 200; ++k) {
    truth.clear();
    const TimeNs t_packet = enc.next_packet_time_ns();
    const DataPacket p = enc.next_packet(scene);
    // The sensor stamps microseconds: the decoder gets the packet time at that resolution.
    const TimeNs t_stamp = resolve_top_of_hour(data_packet_toh_us(p), t_packet, 0).value();
    const DecodeResult r = dec.decode(p, t_stamp, out);
    boundaries += r.has_boundary ? 1U : 0U;
    REQUIRE(r.count == truth.size());
    for (std::size_t i = 0; i < r.count; ++i) {
      const LidarPoint& q = out[i];
      const Truth& t = truth[i];
      CHECK(q.laser == t.laser);
      CHECK(q.intensity == static_cast<float>(t.laser * 3));
      const double range = std::hypot(q.x, q.y, q.z);
      CHECK(std::abs(range - t.range) <= cal.distance_resolution_m / 2 + 1e-5);
      CHECK(std::atan2(q.z, std::hypot(q.x, q.y)) == Approx(t.elevation).margin(1e-6));
      const double err = std::remainder(q.azimuth_rad - t.azimuth, 2 * std::numbers::pi);
      worst_az = std::max(worst_az, std::abs(err));
    }
  }
  // Block azimuths are rounded to 0.01 deg; the packet-average rate spreads that error.
  CHECK(worst_az <= 0.01 * std::numbers::pi / 180.0);
  // Wraps between the first block (359 deg) and the last one, 199 packets + 11 blocks later.
  const double last_block_s =
      static_cast<double>(enc.packet_period_ns()) * (199.0 + 11.0 / 12.0) * 1e-9;
  CHECK(boundaries ==
        static_cast<std::size_t>(std::floor((359.0 + 360.0 * spin_hz * last_block_s) / 360.0)));
  CHECK(dec.counters().no_return == std::uint64_t{200} * 12 * (model == Model::kVlp16 ? 2 : 1));
}

}  // namespace

TEST_CASE("VLP-16 packets written by the encoder decode back to the scene", "[velodyne]") {
  round_trip(Model::kVlp16, 10.0);
  round_trip(Model::kVlp16, 20.0);
}

TEST_CASE("HDL-32E packets written by the encoder decode back to the scene", "[velodyne]") {
  round_trip(Model::kHdl32e, 10.0);
  round_trip(Model::kHdl32e, 5.0);
}

TEST_CASE("points re-encoded through a PointScene decode back to themselves", "[velodyne]") {
  // Points of a known wall: laser i at elevation i, every 0.2 deg bin centre, 8 m away.
  const Calibration cal = *default_calibration(Model::kVlp16);
  std::vector<LidarPoint> pts;
  for (std::uint8_t l = 0; l < 16; ++l) {
    for (int k = 0; k < 1800; ++k) {
      const double az = (k + 0.5) * 0.2 * std::numbers::pi / 180.0;
      const double el = cal.lasers[l].vert_rad;
      LidarPoint p;
      p.x = static_cast<float>(8.0 * std::cos(el) * std::cos(az));
      p.y = static_cast<float>(-8.0 * std::cos(el) * std::sin(az));
      p.z = static_cast<float>(8.0 * std::sin(el));
      p.intensity = 42.0F;
      p.laser = l;
      pts.push_back(p);
    }
  }
  const PointScene scene(pts, 16);
  PacketEncoder enc;
  REQUIRE(enc.init(Model::kVlp16, cal, ReturnMode::kStrongest, 10.0, 0.0, 0));
  DecoderConfig cfg;
  cfg.model = Model::kVlp16;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, cal));
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  std::size_t n = 0;
  for (int k = 0; k < 76; ++k) {  // one revolution
    const TimeNs t = enc.next_packet_time_ns();
    const auto r = dec.decode(enc.next_packet(scene), t, out);
    for (std::size_t i = 0; i < r.count; ++i, ++n) {
      CHECK(std::hypot(out[i].x, out[i].y, out[i].z) == Approx(8.0).margin(0.001));
      CHECK(out[i].intensity == 42.0F);
    }
  }
  CHECK(n == std::size_t{76} * 384);  // every firing found a point in its bin
}
