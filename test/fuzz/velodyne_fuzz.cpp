// libFuzzer target for the Velodyne HAL parsers: data packets for every model (as is and
// with valid block flags forced, so the geometry runs), position packets and NMEA. Aborts
// on a non-finite or absurd point. The calibration parsers have their own target
// (calibration_fuzz.cpp) so that their text seeds are not wasted on packet decoding.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/position_packet.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;

void check(const terrastat::LidarPoint& p) {
  const bool ok = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                  std::isfinite(p.azimuth_rad) && std::abs(p.x) < 700.0F &&
                  std::abs(p.y) < 700.0F && std::abs(p.z) < 700.0F && p.azimuth_rad >= 0.0F &&
                  p.azimuth_rad < 6.3F;
  if (!ok) {
    std::abort();
  }
}

vel::PacketDecoder& decoder(vel::Model m) {
  static std::array<vel::PacketDecoder, 6> decoders;
  static bool ready = false;
  if (!ready) {
    for (auto model :
         {vel::Model::kVlp16, vel::Model::kVlp16HiRes, vel::Model::kVlp32c, vel::Model::kHdl32e}) {
      vel::DecoderConfig cfg;
      cfg.model = model;
      cfg.override_product_id = true;
      (void)decoders[static_cast<std::size_t>(model)].init(cfg, *vel::default_calibration(model));
    }
    vel::Calibration c;
    c.num_lasers = 64;
    for (std::size_t i = 0; i < 64; ++i) {
      c.lasers[i].vert_rad = -0.4 + 0.01 * static_cast<double>(i);
      c.lasers[i].dist_m = 1.4;
      c.lasers[i].dist_x_m = 1.5;
      c.lasers[i].dist_y_m = 1.45;
      c.lasers[i].vert_offset_m = 0.2;
      c.lasers[i].horiz_offset_m = i % 2 ? 0.026 : -0.026;
      c.lasers[i].two_point = i % 3 == 0;
    }
    c.compute_rings();
    vel::DecoderConfig cfg;
    cfg.model = vel::Model::kHdl64e;
    (void)decoders[static_cast<std::size_t>(vel::Model::kHdl64e)].init(cfg, c);
    ready = true;
  }
  return decoders[static_cast<std::size_t>(m)];
}

void fuzz_data(std::span<const std::uint8_t> in) {
  static std::array<terrastat::LidarPoint, vel::kMaxPointsPerPacket> out;
  std::array<std::uint8_t, vel::kDataPacketSize> pkt{};
  std::copy_n(in.begin(), std::min(in.size(), pkt.size()), pkt.begin());
  const auto model = static_cast<vel::Model>(1 + (in.empty() ? 0 : in[0] % 5));
  const bool force_flags = !in.empty() && (in[0] & 0x80U) != 0;
  for (std::size_t b = 0; force_flags && b < vel::kBlocksPerPacket; ++b) {
    vel::store_le16(pkt.data() + b * vel::kBlockSize,
                    model == vel::Model::kHdl64e && b % 2 ? vel::kFlagLower : vel::kFlagUpper);
  }
  // The exact size as fuzzed (mostly wrong) and the padded packet.
  const std::size_t small = std::min<std::size_t>(in[1 % in.size()] % 8, 8);
  const auto r = decoder(model).decode(in, 0, std::span(out).first(small * 48));
  for (std::size_t i = 0; i < r.count; ++i) {
    check(out[i]);
  }
  const auto r2 = decoder(model).decode(pkt, 123, out);
  for (std::size_t i = 0; i < r2.count; ++i) {
    check(out[i]);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::span<const std::uint8_t> in(data, size);
  fuzz_data(in);
  vel::PositionError pe{};
  (void)vel::parse_position_packet(in, &pe);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vel::NmeaError ne{};
  (void)vel::parse_gprmc(text, &ne);
  return 0;
}
