#pragma once
// OS-free Velodyne data-packet decoder: one 1206-byte packet -> LidarPoints (REP-103
// sensor frame, per-point time) written into a caller-provided span. No allocation, no
// exception, bounded loops; every rejected packet, block or return is counted by cause.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/common/point.hpp"
#include "core/common/time.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/firing_table.hpp"
#include "hal/velodyne/model.hpp"
#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {

struct DecoderConfig {
  Model model = Model::kUnknown;  // must be set; use detect_model() or configuration
  // Packets whose factory byte names another model are dropped unless this is set
  // (old VLP-16 firmware reports HDL-32E).
  bool override_product_id = false;
  // Decode every return through the checked per-return code instead of the vectorised
  // block path (reference for tests; slower).
  bool reference_path = false;
  double min_range_m = 0.0;  // returns closer (after correction) are dropped and counted
  double max_range_m = 500.0;
  // Azimuth sectors per revolution for DecodeResult::boundary (1 = whole revolutions).
  std::uint32_t sectors_per_revolution = 1;  // 1..36
  // The HDL-64E reports its return mode in the rolling status bytes, not byte 1204.
  ReturnMode hdl64e_return_mode = ReturnMode::kStrongest;
};

struct DecodeCounters {
  std::uint64_t packets = 0;  // decoded (at least partly)
  std::uint64_t wrong_size = 0;
  std::uint64_t product_mismatch = 0;
  std::uint64_t unknown_return_mode = 0;
  std::uint64_t bad_block_flag = 0;        // blocks
  std::uint64_t azimuth_out_of_range = 0;  // blocks
  std::uint64_t azimuth_rate_invalid = 0;  // packets whose spin rate was implausible
  std::uint64_t no_return = 0;             // zero distance
  std::uint64_t out_of_range = 0;          // outside min/max range
  std::uint64_t dual_duplicate = 0;        // second return identical to the first
  std::uint64_t output_full = 0;           // returns lost because the span was too small
};

struct DecodeResult {
  std::size_t count = 0;  // points written
  // A new revolution/sector starts in this packet, at point index `boundary` (<= count;
  // == count when the returns after it were all dropped).
  bool has_boundary = false;
  std::size_t boundary = 0;
  bool accepted = false;  // false when the whole packet was dropped
};

namespace detail {
// Struct-of-arrays by firing pattern (laser position in a block, +32 for HDL-64E lower
// blocks) for the branch-free, vectorisable path; floats: 4/8 lanes, 16 um at 130 m.
struct DecoderLanes {
  alignas(64) std::array<float, 64> cos_vert, sin_vert, vo_sin, vo_cos, horiz, dist;
  alignas(64) std::array<float, 64> pcos, psin, pdaz;
  // Two-point correction (HDL-64E): per lane 1/0, and the near-x / near-y corrections.
  alignas(64) std::array<float, 64> two_point, dist_x, dist_y;
  std::array<std::uint8_t, 64> laser, ring;
};
}  // namespace detail

class PacketDecoder {
 public:
  // Returns false (and the decoder stays unusable) when the model is unknown or the
  // calibration does not match it / fails validation.
  bool init(const DecoderConfig& config, const Calibration& calibration) noexcept;

  // packet_time_ns: absolute time of the packet's ToH stamp (see resolve_top_of_hour,
  // core/common/top_of_hour.hpp).
  DecodeResult decode(std::span<const std::uint8_t> packet, TimeNs packet_time_ns,
                      std::span<LidarPoint> out) noexcept;

  [[nodiscard]] const DecodeCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] ReturnMode return_mode() const noexcept { return mode_; }
  [[nodiscard]] Model model() const noexcept { return config_.model; }
  [[nodiscard]] bool ready() const noexcept { return ready_; }
  static constexpr std::size_t max_points_per_packet() noexcept { return kMaxPointsPerPacket; }

 private:
  struct LaserTerms {
    double cos_vert, sin_vert, vo_sin, vo_cos, horiz, dist;
    double cos_rot, sin_rot;
    std::uint8_t ring;
  };

  void fill_lanes() noexcept;
  bool accept_header(std::span<const std::uint8_t> packet) noexcept;
  bool compute_rate(const std::uint8_t* p, double& rate) noexcept;
  void prepare_patterns(double rate_units_per_ns) noexcept;
  std::size_t decode_block_into(const std::uint8_t* p, std::size_t b, TimeNs t0,
                                std::span<LidarPoint> out, std::size_t n) noexcept;
  std::size_t decode_block_fast(const std::uint8_t* p, std::size_t b, TimeNs t0,
                                LidarPoint* out) noexcept;
  std::size_t decode_block(const std::uint8_t* p, std::size_t b, TimeNs t0,
                           std::span<LidarPoint> out, std::size_t n) noexcept;
  void emit(const std::uint8_t* ret, const Slot& s, double ca, double sa, double az_rad, TimeNs t0,
            LidarPoint& pt) const noexcept;
  bool sector_changed(std::uint16_t azimuth) noexcept;

  DecoderConfig config_{};
  Calibration calibration_{};
  std::array<LaserTerms, kMaxLasers> terms_{};
  std::array<FiringTable, 3> tables_{};  // strongest, last, dual
  const FiringTable* table_ = nullptr;
  ReturnMode mode_ = ReturnMode::kUnknown;
  DecodeCounters counters_{};
  // Per-packet: rotation of each firing pattern relative to its block's azimuth.
  detail::DecoderLanes lanes_{};
  std::array<double, 64> pat_cos_{};
  std::array<double, 64> pat_sin_{};
  std::array<double, 64> pat_daz_rad_{};
  double last_rate_ = 0.0;  // azimuth units per ns, last plausible value
  std::int64_t last_sector_ = -1;
  std::uint16_t last_azimuth_ = 0;
  bool any_two_point_ = false;
  bool ready_ = false;
};

}  // namespace terrastat::hal::velodyne
