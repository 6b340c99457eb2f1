#pragma once
// INS solutions over CAN (protocols.md section 4), decoded from reassembled NMEA 2000
// payloads into InsSample:
//  * NovAtel INSPVACMP (default PGN 130816) and INSPVASDCMP (130817), fast packets. The
//    CMP log has seconds of week but no week; the week comes from INSPVASDCMP, and sigmas
//    come from the latest INSPVASDCMP no older than max_sigma_age.
//  * Standard NMEA 2000 127257 Attitude with 129025 Position Rapid or 129029 GNSS Position:
//    no INS status and no sigmas, so the installer's stated accuracy (config) supplies the
//    sigmas, and a sample is formed when an attitude arrives with a position fresher than
//    max_pairing_gap. Their time is the receive time mapped to GPS by the caller.
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "core/common/time.hpp"
#include "hal/ins/ins_sample.hpp"
#include "hal/ins/n2k_fast_packet.hpp"

namespace terrastat::hal::ins {

struct InsPvaCmp {
  double seconds = 0.0;
  std::uint8_t ins_status = 0;
  std::uint8_t position_type = 0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  // ellipsoidal
  double north_mps = 0.0, east_mps = 0.0, up_mps = 0.0;
  double roll_deg = 0.0, pitch_deg = 0.0, azimuth_deg = 0.0;
  double azimuth_rate_dps = 0.0;
};
inline constexpr std::size_t kInsPvaCmpBytes = 34;

struct InsPvaSdCmp {
  std::uint16_t week = 0;
  double seconds = 0.0;
  std::array<float, 9> sigma{};  // InsSample order and units
  std::uint8_t time_since_update_s = 0;
  std::uint8_t position_type = 0;
  std::uint32_t extended_status = 0;
};
inline constexpr std::size_t kInsPvaSdCmpBytes = 30;

struct N2kAttitude {
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
};
struct N2kPosition {
  double latitude_deg = 0.0, longitude_deg = 0.0;
  bool has_altitude = false;
  double altitude_m = 0.0;  // 129029: above the WGS-84 ellipsoid
  std::uint8_t method = 0;  // 129029: 0 none 1 GNSS 2 DGNSS 3 precise 4 RTK fixed 5 float 6 DR
};

std::optional<InsPvaCmp> decode_inspvacmp(std::span<const std::uint8_t> p) noexcept;
std::optional<InsPvaSdCmp> decode_inspvasdcmp(std::span<const std::uint8_t> p) noexcept;
std::optional<N2kAttitude> decode_127257(std::span<const std::uint8_t> p) noexcept;
std::optional<N2kPosition> decode_129025(std::span<const std::uint8_t> p) noexcept;
std::optional<N2kPosition> decode_129029(std::span<const std::uint8_t> p) noexcept;

struct InsCanConfig {
  std::uint32_t inspvacmp_pgn = 130816;
  std::uint32_t inspvasdcmp_pgn = 130817;
  TimeNs max_sigma_age_ns = 3 * kNsPerS;
  TimeNs max_pairing_gap_ns = 150 * kNsPerMs;
  // Sigmas for standard NMEA 2000 sources (which send none), InsSample order and units.
  std::array<float, 9> n2k_sigma{0.5F, 0.5F, 1.0F, 0.1F, 0.1F, 0.1F, 0.5F, 0.5F, 1.0F};
};

struct InsCanStats {
  std::uint64_t messages = 0;
  std::uint64_t samples = 0;
  std::uint64_t ignored_pgn = 0;
  std::uint64_t bad_payload = 0;       // too short or field out of its encoding's range
  std::uint64_t waiting_for_week = 0;  // INSPVACMP before any INSPVASDCMP
  std::uint64_t unpaired = 0;          // 127257 with no fresh position
};

class InsCanDecoder {
 public:
  explicit InsCanDecoder(const InsCanConfig& config = {}) noexcept : config_(config) {}

  // One CAN frame received at t_gps_ns (receive time on the GPS scale); true when it
  // completed an InsSample.
  bool push(const CanFrame& frame, TimeNs t_gps_ns, InsSample& out) noexcept;
  [[nodiscard]] const InsCanStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const n2k::FastPacketStats& fast_packet_stats() const noexcept {
    return assembler_.stats();
  }

 private:
  bool on_payload(std::uint32_t pgn, std::span<const std::uint8_t> p, TimeNs t_gps_ns,
                  InsSample& out) noexcept;
  bool on_inspvacmp(std::span<const std::uint8_t> p, InsSample& out) noexcept;
  bool on_attitude(std::span<const std::uint8_t> p, TimeNs t_gps_ns, InsSample& out) noexcept;
  [[nodiscard]] bool is_fast_packet(std::uint32_t pgn) const noexcept;

  InsCanConfig config_;
  InsCanStats stats_;
  n2k::FastPacketAssembler assembler_;
  std::optional<InsPvaSdCmp> sigma_;
  std::optional<N2kPosition> position_;
  TimeNs position_t_ns_ = 0;
};

}  // namespace terrastat::hal::ins
