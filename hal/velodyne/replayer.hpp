#pragma once
// Sends the Velodyne datagrams of a pcap/pcapng capture to a UDP address, paced by the
// capture's own timestamps divided by `speed` (speed <= 0: as fast as possible). Used by
// the bench and the receiver tests; not a real-time component. Optionally it does to the
// data datagrams what a bad network does (netem's loss, duplication and reordering, for a
// bench without tc), with a fixed seed so a run's faults are the same every time.
#include <cstdint>
#include <string>

namespace terrastat::hal::velodyne {

struct ReplayConfig {
  std::string capture_path;
  std::uint32_t dest_ip = 0x7F000001;  // host byte order
  std::uint16_t data_port = 2368;      // where port-2368 datagrams go
  std::uint16_t position_port = 8308;  // where port-8308 datagrams go
  std::uint16_t source_port = 0;       // bound source port (0 = ephemeral)
  std::uint32_t source_ip = 0;         // bound source address, host byte order (0 = any);
                                       // on loopback, 127.0.0.2 stands for another host
  double speed = 1.0;
  std::uint64_t max_datagrams = 0;  // 0 = all
  // Faults on data datagrams, each a probability per datagram in [0, 1], drawn in this
  // order: lost (not sent); held back and sent after the next data datagram (reordered);
  // sent twice in a row (duplicated). Their sum must not exceed 1.
  double loss = 0.0;
  double reorder = 0.0;
  double duplicate = 0.0;
  std::uint64_t fault_seed = 1;
};

struct ReplayStats {
  std::uint64_t sent_data = 0;
  std::uint64_t sent_position = 0;
  std::uint64_t skipped = 0;  // other ports
  std::uint64_t send_errors = 0;
  std::uint64_t lost = 0;        // data datagrams not sent (the loss fault)
  std::uint64_t reordered = 0;   // sent after their successor
  std::uint64_t duplicated = 0;  // sent a second time
  double wall_seconds = 0.0;
  double capture_seconds = 0.0;
};

// False with *error on an unreadable capture, a socket that cannot bind, or fault
// probabilities outside [0, 1] or summing above 1.
bool replay_capture(const ReplayConfig& config, ReplayStats* stats, std::string* error);

}  // namespace terrastat::hal::velodyne
