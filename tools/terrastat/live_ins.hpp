#pragma once
// `terrastat ins --serial DEV --baud N`: watches a NovAtel receiver on a serial port for
// bench bring-up. Once a second: bytes and frames per second, the logs seen in that second,
// framing drops (CRC, length, format errors, garbage bytes: hal/ins/novatel_framer.hpp),
// time sync (the receiver's GPS week and seconds, its time status) and the last INS fix
// (position, INS status). On a terminal the block is redrawn in place; otherwise one plain
// line a second. Tools only: allocates, blocks on the port with a timeout, prints.
#include <cstdint>
#include <string>

#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

struct LiveInsOptions {
  std::string device;
  std::uint32_t baud = 115200;
  double seconds = 0.0;  // > 0: stop after this long; 0: until SIGINT/SIGTERM
  bool allow_empty = false;
};

// kOk when verified frames arrived (or allow_empty); kFailed when the port cannot be opened
// or configured, fails while reading, or no frame arrived.
int run_live_ins(const LiveInsOptions& options, Report& report);

}  // namespace terrastat::cli
