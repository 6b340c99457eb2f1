#pragma once
// Writes Velodyne data and position packets for a simulated spinning VLP-16, HDL-32E or
// HDL-64E S2/S3 (tests, simulator, bench). The scene is a callable giving the range seen by
// a laser at a beam direction: the encoder fires every channel at its table time
// (firing_table.hpp, the decoder's own), so the packets carry the same firing pattern,
// block layout, azimuth quantisation and ToH stamps as a real sensor.
//
// HDL-64E: blocks alternate upper (0xEEFF, lasers 0-31) and lower (0xDDFF, lasers 32-63) at
// the same azimuth; single return: 6 columns of 48 us per packet (288 us, 3472 packets/s,
// 1.33 M returns/s); dual: blocks 0,1 strongest and 2,3 last of one column, 3 columns of
// 57.6 us (172.8 us, 5787 packets/s, 2.22 M returns/s). The ToH stamp marks the packet's
// last firing (VeloView's convention, as the decoder). The HDL-64E carries its return mode
// in rolling status bytes the decoder does not parse: bytes 1204/1205 are written 0, and a
// reader must be told the mode (DecoderConfig::hdl64e_return_mode).
//
// Not a real-time path (init copies the calibration; next_packet allocates nothing).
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

// What one firing sees. range_m is the strongest echo (<= 0: no return). last_range_m is the
// last echo when it is another one (a beam that grazes an edge and also reaches what is
// behind it); <= 0: the strongest echo was also the last. Last-return packets carry the
// last echo, dual-return packets both (the same distance twice when there is one echo,
// which decoders drop as a duplicate, as from a real sensor). Ranges in metres along the
// beam from the laser's origin.
struct SceneReturn {
  double range_m = 0.0;
  std::uint8_t intensity = 0;
  double last_range_m = 0.0;
  std::uint8_t last_intensity = 0;
};

class PacketEncoder {
 public:
  // VLP-16 / Hi-Res / HDL-32E strongest or last; HDL-64E strongest, last or dual. start_ns
  // = the first packet's ToH stamp time. False on another model or mode, a calibration of
  // the wrong laser count, one with two-point distance corrections (not inverted here), or
  // a spin rate outside (0, 20] Hz.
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
  template <typename Scene>
  void fill_block(std::uint8_t* block, std::size_t b, TimeNs t0, Scene& scene) noexcept;

  Model model_ = Model::kUnknown;
  Calibration calibration_{};
  FiringTable table_{};
  ReturnMode mode_ = ReturnMode::kStrongest;
  double units_per_ns_ = 0.0;
  double start_units_ = 0.0;
  TimeNs start_ns_ = 0;
  TimeNs t_ns_ = 0;
  TimeNs period_ns_ = 0;
  // Dual return: the scene's answers for the two strongest blocks of the current column
  // (upper, lower), which the last blocks 2 and 3 repeat.
  std::array<std::array<SceneReturn, kChannelsPerBlock>, 2> column_{};
};

// A simulated HDL-64E unit's calibration for the simulator and tests (a real unit needs its
// own db.xml): the elevations of tools/sim's HDL-64E model (upper block +2 deg down to
// -8.33 deg every 1/3 deg, lower block -8.83 deg down to -24.33 deg every 0.5 deg), no
// azimuth, distance or origin corrections, 2 mm distance resolution.
Calibration simulated_hdl64e_calibration() noexcept;

// Position packet with the ToH stamp of t_utc_ns, a PPS status and an NMEA sentence
// (truncated to the packet's field); see make_gprmc().
PositionPacketBytes encode_position_packet(TimeNs t_utc_ns, PpsStatus pps,
                                           std::string_view nmea) noexcept;
// A checksummed $GPRMC sentence for t_utc_ns at lat/lon (deg), written into buf.
std::string_view make_gprmc(TimeNs t_utc_ns, double lat_deg, double lon_deg, bool valid,
                            std::span<char> buf) noexcept;

template <typename Scene>
void PacketEncoder::fill_block(std::uint8_t* block, std::size_t b, TimeNs t0,
                               Scene& scene) noexcept {
  const TimeNs tb = t0 + table_.group_start_ns[b];
  const auto az = static_cast<std::uint16_t>(std::lround(azimuth_units_at(tb)) %
                                             static_cast<long>(kAzimuthUnits));
  store_le16(block, table_.expected_flag[b]);
  store_le16(block + 2, az);
  // Dual: the last blocks fire with their column's strongest blocks (the same slot times):
  // one scene call per firing, both echoes written.
  const bool repeat = table_.dual && table_.slots[b][0].second_of_pair;
  auto& column = column_[b % 2];
  for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
    const Slot& s = table_.slots[b][j];
    const LaserCalibration& l = calibration_.lasers[s.laser];
    if (!repeat) {
      const double beam =
          azimuth_units_at(t0 + s.time_offset_ns) * (std::numbers::pi / 18000.0) - l.rot_rad;
      column[j] = scene(s.laser, beam, l.vert_rad);
    }
    const SceneReturn& r = column[j];
    const bool last = s.kind == ReturnKind::kLast && r.range_m > 0.0 && r.last_range_m > 0.0;
    const double range = last ? r.last_range_m : r.range_m;
    const double raw = (range - l.dist_m) / calibration_.distance_resolution_m;
    const bool ok = r.range_m > 0.0 && raw >= 1.0 && raw <= 65535.0;
    store_le16(block + 4 + 3 * j, ok ? static_cast<std::uint16_t>(std::lround(raw)) : 0);
    block[4 + 3 * j + 2] = ok ? (last ? r.last_intensity : r.intensity) : 0;
  }
}

template <typename Scene>
DataPacket PacketEncoder::next_packet(Scene&& scene) noexcept {
  DataPacket p{};
  const TimeNs t0 = t_ns_;
  write_header(p, t0);
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
    fill_block(p.data() + b * kBlockSize, b, t0, scene);
  }
  t_ns_ += period_ns_;
  return p;
}

}  // namespace terrastat::hal::velodyne
