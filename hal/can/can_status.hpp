#pragma once
// Results of the SocketCAN wrapper. Every outcome of open/send/receive is a value: the
// periodic path never sees an exception, and every failure has its own counter.
#include <cstdint>

namespace terrastat::hal {

enum class CanOpenStatus : std::uint8_t {
  ok,
  not_supported,      // the kernel has no AF_CAN / CAN_RAW (EAFNOSUPPORT, EPROTONOSUPPORT)
  no_such_interface,  // no network interface of that name
  name_too_long,      // interface name does not fit IFNAMSIZ
  fd_not_supported,   // FD requested but the interface MTU is not CANFD_MTU
  too_many_filters,   // more filters than CanSocket::max_filters
  permission_denied,
  os_error,  // anything else; CanSocket::last_errno() says which
};

enum class CanIo : std::uint8_t {
  ok,
  would_block,    // nothing to read, or the socket send buffer is full (EAGAIN)
  no_buffer,      // the device queue is full: the frame was dropped (ENOBUFS)
  bus_off,        // the controller reported bus-off and has not restarted since
  link_down,      // the interface is down (ENETDOWN)
  invalid_frame,  // length/identifier out of range, or FD frame on a classic socket
  error_frame,    // receive: an error frame was read; see CanSocket::last_error()
  malformed,      // receive: the kernel returned a size that is no CAN frame
  not_open,
  os_error,
};

const char* to_string(CanOpenStatus s) noexcept;
const char* to_string(CanIo s) noexcept;

// Per-cause counters: nothing the socket sees is absorbed silently.
struct CanCounters {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t tx_would_block = 0;
  std::uint64_t tx_no_buffer = 0;
  std::uint64_t tx_bus_off = 0;
  std::uint64_t tx_link_down = 0;
  std::uint64_t tx_invalid = 0;
  std::uint64_t tx_os_error = 0;
  std::uint64_t rx_error_frames = 0;
  std::uint64_t rx_malformed = 0;
  std::uint64_t rx_os_error = 0;
  std::uint64_t bus_off_events = 0;
};

}  // namespace terrastat::hal
