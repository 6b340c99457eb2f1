#pragma once
// Where a receiving task's CAN frames come from: a SocketCAN socket (SocketRxPort) or, in
// tests, a scripted port. receive() reads at most one frame, never blocks, never allocates
// and never throws; every outcome is a CanIo value (would_block: nothing pending). Thread
// role: the owning task only.
#include "core/common/time.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/can_status.hpp"
#include "hal/can/socketcan.hpp"

namespace terrastat::hal {

class CanRxPort {
 public:
  CanRxPort() = default;
  CanRxPort(const CanRxPort&) = delete;
  CanRxPort& operator=(const CanRxPort&) = delete;
  CanRxPort(CanRxPort&&) = delete;
  CanRxPort& operator=(CanRxPort&&) = delete;
  virtual ~CanRxPort() = default;

  // One frame and the kernel's receive time (CLOCK_REALTIME ns; 0 when none was attached).
  virtual CanIo receive(CanFrame& frame, TimeNs& rx_realtime_ns) noexcept = 0;
};

// A CAN_RAW socket the caller opened (with timestamps for the receive time).
class SocketRxPort final : public CanRxPort {
 public:
  explicit SocketRxPort(CanSocket& socket) noexcept : socket_(socket) {}
  CanIo receive(CanFrame& frame, TimeNs& rx_realtime_ns) noexcept override {
    return socket_.receive(frame, rx_realtime_ns);
  }

 private:
  CanSocket& socket_;
};

}  // namespace terrastat::hal
