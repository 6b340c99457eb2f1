#pragma once
// The simulated drive in the sensors' real wire formats, for replays through the firmware:
// a Velodyne VLP-16 or HDL-64E capture (pcap: Ethernet/IPv4/UDP, data packets to 2368 and position
// packets with $GPRMC to 8308, through hal/velodyne's PacketEncoder, every firing cast
// against the scene from the true pose at its time) and a NovAtel binary INS stream
// (INSPVAX with sigmas through hal/ins's encoder, the reported pose with the drive's INS
// noise, WGS-84 around a fixed origin). Times: pcap records are UTC (CLOCK_REALTIME as a
// capture has them), ToH stamps UTC, INS logs GPS time. Not a real-time path.
//
// HDL-64E: the beams of tools/sim's HDL-64E model through hal::velodyne's
// simulated_hdl64e_calibration() (the reader must use the same table: a real unit's is its
// own), strongest, last or dual return. A second echo is modelled by the beam's footprint:
// a second ray `beam_divergence_rad` above the beam; when it reaches a surface more than
// `echo_separation_m` farther (past an edge, or far along flat ground) it is the last echo,
// otherwise the firing has one echo (which a dual packet carries twice, as a real sensor).
#include <cstdint>
#include <string>

#include "core/common/time.hpp"
#include "hal/velodyne/model.hpp"
#include "hal/velodyne/packet_format.hpp"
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
  // The lidar (see the header): VLP-16 (strongest) or HDL-64E (strongest, last or dual).
  hal::velodyne::Model lidar_model = hal::velodyne::Model::kVlp16;
  hal::velodyne::ReturnMode lidar_return = hal::velodyne::ReturnMode::kStrongest;
  double beam_divergence_rad = 0.002;  // the second-echo ray's elevation above the beam
  double echo_separation_m = 1.0;      // echoes closer than this are one (a model figure)
};

struct WireResult {
  std::string error;  // empty on success
  std::uint64_t data_packets = 0;
  std::uint64_t position_packets = 0;
  std::uint64_t ins_logs = 0;
  std::uint64_t returns = 0;        // firings with a return
  std::uint64_t second_echoes = 0;  // firings whose last echo differs from the strongest
  double duration_s = 0.0;
};

// Writes both files (each atomically: a temporary then a rename; nothing is left on failure).
WireResult write_wire_drive(const Scene& scene, const WireConfig& config,
                            const std::string& pcap_path, const std::string& ins_path);

}  // namespace terrastat::sim
