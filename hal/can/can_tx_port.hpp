#pragma once
// Where the cost transmitter's frames go: a SocketCAN socket (SocketTxPort) or a candump
// log (CandumpLogPort, hal/can/candump_log.hpp). send() never blocks, never allocates and
// never throws; every outcome is a CanIo value. Thread role: the owning task only.
#include "core/common/time.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/can_status.hpp"
#include "hal/can/socketcan.hpp"

namespace terrastat::hal {

class CanTxPort {
 public:
  CanTxPort() = default;
  CanTxPort(const CanTxPort&) = delete;
  CanTxPort& operator=(const CanTxPort&) = delete;
  CanTxPort(CanTxPort&&) = delete;
  CanTxPort& operator=(CanTxPort&&) = delete;
  virtual ~CanTxPort() = default;

  // Start of a transmitter job: wall-clock time for ports that stamp frames, and the
  // chance to read pending bus state (error frames) without blocking.
  virtual void begin_job(TimeNs realtime_ns) noexcept = 0;
  virtual CanIo send(const CanFrame& frame) noexcept = 0;
  // The controller reported bus-off and has not restarted.
  [[nodiscard]] virtual bool bus_off() const noexcept = 0;
};

// A CAN_RAW socket the caller opened (error frames enabled, so bus-off and restart are
// seen). begin_job() drains what the socket received (error frames update bus_off; data
// frames are discarded: this socket only transmits) -- at most max_drain reads per job.
class SocketTxPort final : public CanTxPort {
 public:
  static constexpr int max_drain = 64;
  explicit SocketTxPort(CanSocket& socket) noexcept : socket_(socket) {}
  void begin_job(TimeNs realtime_ns) noexcept override;
  CanIo send(const CanFrame& frame) noexcept override { return socket_.send(frame); }
  [[nodiscard]] bool bus_off() const noexcept override { return socket_.bus_off(); }

 private:
  CanSocket& socket_;
};

}  // namespace terrastat::hal
