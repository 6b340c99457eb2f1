#include "hal/gpio/gpio_status.hpp"

#include <cerrno>

namespace terrastat::hal {

const char* to_string(GpioStatus s) noexcept {
  switch (s) {
    case GpioStatus::ok:
      return "ok";
    case GpioStatus::no_chip:
      return "no such GPIO chip";
    case GpioStatus::no_line:
      return "no such GPIO line";
    case GpioStatus::busy:
      return "GPIO line busy (held by another consumer)";
    case GpioStatus::permission_denied:
      return "permission denied";
    case GpioStatus::invalid_argument:
      return "invalid argument";
    case GpioStatus::no_event:
      return "no event pending";
    case GpioStatus::not_requested:
      return "line not requested";
    case GpioStatus::os_error:
      return "system error";
  }
  return "unknown";
}

GpioStatus gpio_status_from_errno(int err, GpioStatus absent) noexcept {
  switch (err) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
    case ENOTTY:
      return absent;
    case EBUSY:
      return GpioStatus::busy;
    case EPERM:
    case EACCES:
      return GpioStatus::permission_denied;
    case EINVAL:
      return GpioStatus::invalid_argument;
    case EAGAIN:
      return GpioStatus::no_event;
    default:
      return GpioStatus::os_error;
  }
}

}  // namespace terrastat::hal
