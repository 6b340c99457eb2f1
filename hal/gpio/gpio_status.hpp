#pragma once
// Results of the libgpiod wrapper: every outcome is a value, nothing throws.
#include <cstdint>

namespace terrastat::hal {

enum class GpioStatus : std::uint8_t {
  ok,
  no_chip,  // no GPIO chip of that name, path, label or number
  no_line,  // the chip has no line of that name or offset
  busy,     // another consumer holds the line; see holder()
  permission_denied,
  invalid_argument,  // e.g. a configuration the kernel rejects (EINVAL)
  no_event,          // read_event(): nothing pending
  not_requested,     // the line object holds no request
  os_error,          // anything else; last_errno() says which
};

const char* to_string(GpioStatus s) noexcept;

// Maps an errno from libgpiod to a status; fallback for the errno values that mean "absent".
GpioStatus gpio_status_from_errno(int err, GpioStatus absent) noexcept;

}  // namespace terrastat::hal
