#pragma once
// Sends the Velodyne datagrams of a pcap/pcapng capture to a UDP address, paced by the
// capture's own timestamps divided by `speed` (speed <= 0: as fast as possible). Used by
// the bench and the receiver tests; not a real-time component.
#include <cstdint>
#include <string>

namespace terrastat::hal::velodyne {

struct ReplayConfig {
  std::string capture_path;
  std::uint32_t dest_ip = 0x7F000001;  // host byte order
  std::uint16_t data_port = 2368;      // where port-2368 datagrams go
  std::uint16_t position_port = 8308;  // where port-8308 datagrams go
  std::uint16_t source_port = 0;       // bound source port (0 = ephemeral)
  double speed = 1.0;
  std::uint64_t max_datagrams = 0;  // 0 = all
};

struct ReplayStats {
  std::uint64_t sent_data = 0;
  std::uint64_t sent_position = 0;
  std::uint64_t skipped = 0;  // other ports
  std::uint64_t send_errors = 0;
  double wall_seconds = 0.0;
  double capture_seconds = 0.0;
};

bool replay_capture(const ReplayConfig& config, ReplayStats* stats, std::string* error);

}  // namespace terrastat::hal::velodyne
