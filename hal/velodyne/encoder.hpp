#pragma once
// Writes Velodyne data and position packets for a simulated spinning VLP-16 or HDL-32E
// (tests, simulator, bench). The scene is a callable giving the range seen by a laser at a
// beam direction: the encoder fires every channel at its table time, so the packets carry
// the same firing pattern, azimuth quantisation and ToH stamps as a real sensor.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string_view>

#include "core/common/time.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/firing_table.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/position_packet.hpp"

namespace terrastat::hal::velodyne {

using DataPacket = std::array<std::uint8_t, kDataPacketSize>;
using PositionPacketBytes = std::array<std::uint8_t, kPositionPacketSize>;

struct SceneReturn {
  double range_m = 0.0;  // <= 0: no return
  std::uint8_t intensity = 0;
};

class PacketEncoder {
 public:
  // VLP-16 / Hi-Res / HDL-32E, strongest or last; start_ns = time of the first packet.
  bool init(Model model, const Calibration& calibration, ReturnMode mode, double spin_hz,
            double start_azimuth_deg, TimeNs start_ns) noexcept;

  // Scene: SceneReturn(std::uint8_t laser, double beam_azimuth_rad, double elevation_rad)
  // with the Velodyne azimuth convention (clockwise from forward).
  template <typename Scene>
  DataPacket next_packet(Scene&& scene) noexcept;

  [[nodiscard]] TimeNs next_packet_time_ns() const noexcept { return t_ns_; }
  [[nodiscard]] TimeNs packet_period_ns() const noexcept { return period_ns_; }

 private:
  void write_header(DataPacket& p, TimeNs t) const noexcept;
  [[nodiscard]] double azimuth_units_at(TimeNs t) const noexcept;

  Model model_ = Model::kUnknown;
  Calibration calibration_{};
  FiringTable table_{};
  ReturnMode mode_ = ReturnMode::kStrongest;
  double units_per_ns_ = 0.0;
  double start_units_ = 0.0;
  TimeNs start_ns_ = 0;
  TimeNs t_ns_ = 0;
  TimeNs period_ns_ = 0;
};

// Position packet with the ToH stamp of t_utc_ns, a PPS status and an NMEA sentence
// (truncated to the packet's field); see make_gprmc().
PositionPacketBytes encode_position_packet(TimeNs t_utc_ns, PpsStatus pps,
                                           std::string_view nmea) noexcept;
// A checksummed $GPRMC sentence for t_utc_ns at lat/lon (deg), written into buf.
std::string_view make_gprmc(TimeNs t_utc_ns, double lat_deg, double lon_deg, bool valid,
                            std::span<char> buf) noexcept;

template <typename Scene>
DataPacket PacketEncoder::next_packet(Scene&& scene) noexcept {
  DataPacket p{};
  const TimeNs t0 = t_ns_;
  write_header(p, t0);
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
    std::uint8_t* block = p.data() + b * kBlockSize;
    const TimeNs tb = t0 + table_.group_start_ns[b];
    const auto az = static_cast<std::uint16_t>(std::lround(azimuth_units_at(tb)) %
                                               static_cast<long>(kAzimuthUnits));
    store_le16(block, kFlagUpper);
    store_le16(block + 2, az);
    for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
      const Slot& s = table_.slots[b][j];
      const LaserCalibration& l = calibration_.lasers[s.laser];
      const double beam =
          azimuth_units_at(t0 + s.time_offset_ns) * (std::numbers::pi / 18000.0) - l.rot_rad;
      const SceneReturn r = scene(s.laser, beam, l.vert_rad);
      const double raw = (r.range_m - l.dist_m) / calibration_.distance_resolution_m;
      const bool ok = r.range_m > 0.0 && raw >= 1.0 && raw <= 65535.0;
      store_le16(block + 4 + 3 * j, ok ? static_cast<std::uint16_t>(std::lround(raw)) : 0);
      block[4 + 3 * j + 2] = ok ? r.intensity : 0;
    }
  }
  t_ns_ += period_ns_;
  return p;
}

}  // namespace terrastat::hal::velodyne
