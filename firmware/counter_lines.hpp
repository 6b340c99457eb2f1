#pragma once
// The summary's per-cause counter lines of the live sources and the CAN cost transmitter
// ("  udp: ...", "  serial: ...", "  can: ...", "  can tx: ...", each ending in a newline),
// for RunReport's live_counts and can_counts (outputs.hpp prints them). Read after
// the executive stopped (the counters have no other writer then); they allocate.
#include <string>

#include "firmware/can_publisher.hpp"
#include "firmware/live_can_ins.hpp"
#include "firmware/live_source.hpp"

namespace terrastat::firmware {

// The Velodyne UDP receiver's drops by cause and its receive buffer (granted of asked).
std::string udp_counts(const LiveLidarSource& lidar);
// The INS serial port's reads and failures, and the INS clock's observations and PPS edges.
std::string serial_counts(const LiveInsSource& ins);
// The INS-over-CAN source: frames, decoder, fast packets, INS clock.
std::string can_ins_counts(const LiveCanInsSource& ins);
// The CAN cost transmitter: frames and cycles, refusals by cause, bus-off and link events.
std::string can_tx_counts(const CanCostPublisher& can);

}  // namespace terrastat::firmware
