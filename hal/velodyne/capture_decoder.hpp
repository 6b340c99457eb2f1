#pragma once
// Offline decoding of a whole capture (tools, bench): model detection with override,
// calibration from file or built-in table, ToH resolved against the latest valid GPRMC
// (else the capture clock), scans cut at revolution boundaries, and a summary of what was
// in the file. Not a real-time path.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "core/common/point.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "hal/velodyne/position_packet.hpp"

namespace terrastat::hal::velodyne {

struct CaptureOptions {
  std::optional<Model> model;    // overrides detection (and the factory byte check)
  std::string calibration_path;  // empty: built-in table
  double min_range_m = 0.0;
  double max_range_m = 500.0;
};

struct CaptureSummary {
  Model model = Model::kUnknown;
  bool model_overridden = false;
  ReturnMode return_mode = ReturnMode::kUnknown;
  std::uint64_t data_packets = 0;
  std::uint64_t position_packets = 0;
  std::uint64_t other_datagrams = 0;
  std::uint64_t scans = 0;  // boundaries seen + the scan in progress at the start
  std::uint64_t points = 0;
  TimeNs first_point_ns = 0;
  TimeNs last_point_ns = 0;
  bool gps_time = false;               // point times referenced to GPRMC (else capture clock)
  std::array<std::uint64_t, 4> pps{};  // position packets per PPS status
  std::uint64_t gprmc_valid = 0;
  std::uint64_t gprmc_invalid = 0;  // status V
  std::uint64_t nmea_empty = 0;
  std::uint64_t nmea_errors = 0;
  std::uint64_t position_errors = 0;
  std::uint64_t bad_stamps = 0;  // data packets whose ToH is not below one hour (dropped)
  std::optional<Gprmc> first_fix;
  DecodeCounters decoder;
  PcapCounters pcap;
};

// Called with each packet's points; new_scan: the points from `boundary` on start a scan.
using PointsCallback = std::function<void(std::span<const LidarPoint> points, bool has_boundary,
                                          std::size_t boundary)>;

bool decode_capture(const std::string& path, const CaptureOptions& options,
                    const PointsCallback& on_points, CaptureSummary* summary, std::string* error);

}  // namespace terrastat::hal::velodyne
