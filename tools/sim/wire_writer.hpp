#pragma once
// The simulated drive in the sensors' real wire formats, for replays through the firmware:
// a Velodyne VLP-16 capture (pcap: Ethernet/IPv4/UDP, data packets to 2368 and position
// packets with $GPRMC to 8308, through hal/velodyne's PacketEncoder, every firing cast
// against the scene from the true pose at its time) and a NovAtel binary INS stream
// (INSPVAX with sigmas through hal/ins's encoder, the reported pose with the drive's INS
// noise, WGS-84 around a fixed origin). Times: pcap records are UTC (CLOCK_REALTIME as a
// capture has them), ToH stamps UTC, INS logs GPS time. Not a real-time path.
#include <cstdint>
#include <string>

#include "core/common/time.hpp"
#include "tools/sim/drive.hpp"
#include "tools/sim/scene.hpp"

namespace terrastat::sim {

struct WireConfig {
  DriveConfig drive;                   // length, speed, INS noise, lidar height, seed
  double lidar_spin_hz = 10.0;         // VLP-16 600 rpm
  double ins_rate_hz = 200.0;          // INSPVAX per second
  TimeNs start_gps_ns = 0;             // 0: a fixed date (2026-01-05 12:00:00 GPS)
  double origin_latitude_deg = 45.35;  // where the drive starts
  double origin_longitude_deg = -75.92;
  double origin_height_m = 100.0;  // ellipsoidal, at the scene's z = 0
  double range_sigma_m = 0.01;
  int leap_seconds = 18;
  double ins_lead_s = 0.5;  // INS starts this long before the lidar and ends as long after
  bool progress = false;    // a progress line on stderr (the cast takes ~1 s per second of drive)
};

struct WireResult {
  std::string error;  // empty on success
  std::uint64_t data_packets = 0;
  std::uint64_t position_packets = 0;
  std::uint64_t ins_logs = 0;
  std::uint64_t returns = 0;  // firings with a return
  double duration_s = 0.0;
};

// Writes both files (each atomically: a temporary then a rename; nothing is left on failure).
WireResult write_wire_drive(const Scene& scene, const WireConfig& config,
                            const std::string& pcap_path, const std::string& ins_path);

}  // namespace terrastat::sim
