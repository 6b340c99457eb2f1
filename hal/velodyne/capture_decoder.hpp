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
  // The data are checked against the model (given or from the factory byte): the interval
  // between data packets' stamps must fit the model's firing timing in the capture's return
  // mode. A mismatch (old VLP-16 firmware reporting HDL-32E, a wrong --model) refuses the
  // capture unless this is set; then it is decoded as told and the summary says so.
  bool accept_model_mismatch = false;
};

// What the packet timing of a capture says about the model.
struct ModelCheck {
  bool checked = false;      // enough consecutive data packets to measure
  double interval_us = 0.0;  // median interval between consecutive packet stamps
  double expected_us = 0.0;  // what the model sends in the capture's return mode
  bool fits = true;          // within 10 % (timing jitter is far below that)
  std::string candidates;    // models whose timing fits, comma separated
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
  std::uint64_t wrong_size_datagrams = 0;  // on the data port, not 1206 bytes
  ModelCheck model_check;
  DecodeCounters decoder;
  PcapCounters pcap;
};

// Called with each packet's points; new_scan: the points from `boundary` on start a scan.
using PointsCallback = std::function<void(std::span<const LidarPoint> points, bool has_boundary,
                                          std::size_t boundary)>;

bool decode_capture(const std::string& path, const CaptureOptions& options,
                    const PointsCallback& on_points, CaptureSummary* summary, std::string* error);

}  // namespace terrastat::hal::velodyne
