#include "hal/can/can_status.hpp"

namespace terrastat::hal {

const char* to_string(CanOpenStatus s) noexcept {
  switch (s) {
    case CanOpenStatus::ok:
      return "ok";
    case CanOpenStatus::not_supported:
      return "kernel has no SocketCAN (AF_CAN/CAN_RAW)";
    case CanOpenStatus::no_such_interface:
      return "no such CAN interface";
    case CanOpenStatus::name_too_long:
      return "interface name too long";
    case CanOpenStatus::fd_not_supported:
      return "interface is not CAN FD capable (MTU != 72)";
    case CanOpenStatus::too_many_filters:
      return "too many CAN filters";
    case CanOpenStatus::permission_denied:
      return "permission denied";
    case CanOpenStatus::os_error:
      return "system error";
  }
  return "unknown";
}

const char* to_string(CanIo s) noexcept {
  switch (s) {
    case CanIo::ok:
      return "ok";
    case CanIo::would_block:
      return "would block";
    case CanIo::no_buffer:
      return "device queue full (ENOBUFS)";
    case CanIo::bus_off:
      return "bus-off";
    case CanIo::link_down:
      return "interface down";
    case CanIo::invalid_frame:
      return "invalid frame";
    case CanIo::error_frame:
      return "error frame";
    case CanIo::malformed:
      return "malformed read";
    case CanIo::not_open:
      return "socket not open";
    case CanIo::os_error:
      return "system error";
  }
  return "unknown";
}

}  // namespace terrastat::hal
