#pragma once
// `terrastat ins --can IF`: watches an INS on a SocketCAN interface for bench bring-up, the
// CAN counterpart of `ins --serial` (live_ins.hpp). The interface is checked before the
// socket is opened, so each failure says which it is: no network interface of that name, an
// interface that is not CAN (Ethernet, loopback: its link type is not ARPHRD_CAN), a kernel
// without SocketCAN. Then a classic CAN_RAW socket with kernel receive stamps and error
// frames (as terrastatd's INS-over-CAN source opens it), each frame into a CanInsWatch
// (can_ins_watch.hpp), the summary once a second: redrawn in place on a terminal, one plain
// line a second otherwise. Tools only: allocates, blocks in poll() for at most 100 ms.
#include <string>

#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

struct LiveCanInsOptions {
  std::string interface;
  double seconds = 0.0;  // > 0: stop after this long; 0: until SIGINT/SIGTERM
  bool allow_empty = false;
  int leap_seconds = 18;  // GPS - UTC, for the receive stamps (CLOCK_REALTIME) on GPS time
};

// Why `name` cannot carry CAN, or "" when it is a CAN interface. No socket of AF_CAN is
// needed, so this also answers on a kernel without SocketCAN.
std::string can_interface_problem(const std::string& name);

// kOk when INS solutions arrived (or allow_empty); kFailed when the interface is missing,
// not CAN or cannot be opened, a read fails, or no solution arrived.
int run_live_can_ins(const LiveCanInsOptions& options, Report& report);

}  // namespace terrastat::cli
