#pragma once
// The cost cells on a live SocketCAN interface: a CAN_RAW socket bound to
// [can_output] interface, with error frames on (the transmitter sees bus-off and the
// controller's restart) and a receive filter on our own identifiers only (the socket's
// receive queue then holds error frames, not the bus's traffic), behind the transmitter's
// port interface (hal/can SocketTxPort).
//
// open() is start-up (system calls; the interface must exist, FD needs an FD interface).
// check_queue() compares the device queue with what one transmitter slice queues: a shorter
// queue paces every cycle through ENOBUFS, so it is refused (unless the configuration says
// otherwise); a queue of 0 is no qdisc at all (vcan), where frames go straight to the bus.
// After start-up the port is the cost task's: send() never blocks or allocates; ENOBUFS,
// EAGAIN, bus-off and interface down are CanIo values the transmitter counts per cause.
#include <string>

#include "config/can_config.hpp"
#include "hal/can/can_tx_port.hpp"
#include "hal/can/socketcan.hpp"

namespace terrastat::firmware {

class CanSocketOutput {
 public:
  // False with the reason (naming can_output.interface) in *error.
  bool open(const config::CanOutputSection& section, std::string* error);
  // After the transmitter's init: false with the reason when the interface's device queue
  // is shorter than frames_per_slice and the section asks for the check; *warning set when
  // the queue could not be read.
  bool check_queue(const config::CanOutputSection& section, unsigned frames_per_slice,
                   std::string* error, std::string* warning) const;

  hal::CanTxPort& port() noexcept { return port_; }
  [[nodiscard]] const hal::CanSocket& socket() const noexcept { return socket_; }
  [[nodiscard]] const std::string& interface() const noexcept { return interface_; }

 private:
  hal::CanSocket socket_;
  hal::SocketTxPort port_{socket_};
  std::string interface_;
};

}  // namespace terrastat::firmware
