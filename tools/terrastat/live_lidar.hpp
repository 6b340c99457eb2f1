#pragma once
// `terrastat decode --live`: watches a Velodyne on its UDP ports for bench bring-up. Once a
// second: data and position packet rates, drops by cause (wrong size, wrong source, receive
// errors: hal/velodyne/udp_receiver.hpp), the model the factory byte names (and packets that
// name another), time sync (PPS status, GPRMC validity, the data stamps' top-of-hour offset)
// and the last GPS fix. On a terminal the block is redrawn in place; otherwise one plain
// line a second. Tools only: allocates, sleeps, prints (never on a real-time path).
#include <cstdint>
#include <string>

#include "hal/velodyne/udp_receiver.hpp"
#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

struct LiveLidarOptions {
  hal::velodyne::ReceiverConfig receiver;
  double seconds = 0.0;  // > 0: stop after this long; 0: until SIGINT/SIGTERM
  bool allow_empty = false;
};

// kOk when data packets arrived (or allow_empty), kFailed when none did or the sockets
// could not be opened; the totals go to the report's JSON fields.
int run_live_lidar(const LiveLidarOptions& options, Report& report);

}  // namespace terrastat::cli
