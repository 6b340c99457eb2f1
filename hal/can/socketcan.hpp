#pragma once
// A CAN_RAW socket bound to one interface (SocketCAN). Opened once at initialisation; after
// that send() and receive() never block, never allocate and never throw: every outcome is a
// CanIo value and is counted.
#include <sys/types.h>
#include <cstddef>

#include <cstdint>
#include <span>

#include "core/common/time.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/can_status.hpp"
#include "hal/can/socketcan_codec.hpp"

namespace terrastat::hal {

// Accept frames whose identifier matches id under mask (of the same kind, standard or
// extended); invert accepts the frames that do NOT match.
struct CanFilterRule {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
  bool invert = false;
};

struct CanSocketOptions {
  bool fd = true;                            // CAN FD frames (needs an interface with MTU 72)
  bool receive_own = false;                  // CAN_RAW_RECV_OWN_MSGS: see our own frames
  bool loopback = true;                      // other sockets on this host see our frames
  bool error_frames = true;                  // deliver error frames (all classes) to receive()
  std::span<const CanFilterRule> filters{};  // empty: accept every frame
  int send_buffer_bytes = 0;                 // SO_SNDBUF; 0 keeps the kernel default
  bool timestamps = false;                   // SO_TIMESTAMPNS: kernel receive time of each frame
  // Receive queue in bytes: SO_RCVBUFFORCE (root: past net.core.rmem_max), else SO_RCVBUF
  // (capped at rmem_max); 0 keeps the kernel default. receive_buffer_granted() says what the
  // kernel gave (it doubles the request for its own bookkeeping).
  int receive_buffer_bytes = 0;
  bool count_drops = false;  // SO_RXQ_OVFL: the socket's drop count arrives with each frame
};

// What the kernel attached to one received frame (receive(frame, meta)).
struct CanRxMeta {
  TimeNs kernel_rx_realtime_ns = 0;  // SO_TIMESTAMPNS, CLOCK_REALTIME; 0: none attached
  std::uint32_t drops_total = 0;     // SO_RXQ_OVFL: frames this socket dropped so far (wraps)
  bool has_drops = false;            // the drop count came with this frame
};

class CanSocket {
 public:
  static constexpr std::size_t max_filters = 32;

  CanSocket() noexcept = default;
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;

  // Initialisation only (system calls, may fail): closes any previous socket first.
  CanOpenStatus open(const char* ifname, const CanSocketOptions& options = {}) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  // Queues one frame without waiting. While the controller is bus-off the frame is not
  // written and bus_off is returned.
  CanIo send(const CanFrame& frame) noexcept;
  // Reads at most one frame without waiting; would_block when none is pending. Error frames
  // update bus_off() and are returned as error_frame with last_error() filled.
  CanIo receive(CanFrame& frame) noexcept;
  // Same, and with timestamps enabled the kernel's receive time of the frame (CLOCK_REALTIME,
  // as SO_TIMESTAMPNS gives it); 0 when the kernel attached none.
  CanIo receive(CanFrame& frame, TimeNs& kernel_rx_realtime_ns) noexcept;
  // Same, with everything the kernel attached (timestamps and count_drops as opened).
  CanIo receive(CanFrame& frame, CanRxMeta& meta) noexcept;
  // SO_RCVBUF as the kernel reports it (bytes, its doubled figure); -1 when not open.
  int receive_buffer_granted() const noexcept;

  int native_handle() const noexcept { return fd_; }  // for poll()
  bool fd_enabled() const noexcept { return fd_enabled_; }
  bool bus_off() const noexcept { return bus_off_; }
  int last_errno() const noexcept { return last_errno_; }
  const CanErrorInfo& last_error() const noexcept { return last_error_; }
  const CanCounters& counters() const noexcept { return counters_; }

 private:
  CanOpenStatus configure(const char* ifname, const CanSocketOptions& options) noexcept;
  CanOpenStatus fail_open(CanOpenStatus status) noexcept;
  CanIo note_error_frame() noexcept;
  CanIo finish_receive(const canfd_frame& kf, ssize_t n, CanFrame& frame) noexcept;

  int fd_ = -1;
  bool fd_enabled_ = false;
  bool bus_off_ = false;
  int last_errno_ = 0;
  CanErrorInfo last_error_{};
  CanCounters counters_{};
};

}  // namespace terrastat::hal
