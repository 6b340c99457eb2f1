#pragma once
// A short simulated drive in the sensors' wire formats (Velodyne pcap + NovAtel stream),
// generated once per test process into a temporary folder: the firmware tests' input.
#include <string>

namespace terrastat::test {

struct WireDrive {
  std::string dir;
  std::string pcap;
  std::string ins;
};

// 3 m at 2 m/s (1.5 s of lidar, 2.5 s of INS). Throws std::runtime_error on failure.
const WireDrive& wire_drive();

// A copy of the capture with one return moved 1 cm further (the negative control).
std::string moved_return_copy(const WireDrive& d);

// A copy of the capture in which every `every`-th data packet's record is repeated right
// after itself (a datagram delivered twice); *repeated: how many were.
std::string duplicated_copy(const WireDrive& d, int every, int* repeated);

}  // namespace terrastat::test
