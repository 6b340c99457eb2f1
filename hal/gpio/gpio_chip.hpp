#pragma once
// A GPIO chip opened through libgpiod 1.6. Lines requested from it must not outlive it.
#include "hal/gpio/gpio_status.hpp"

struct gpiod_chip;

namespace terrastat::hal {

class GpioChip {
 public:
  GpioChip() noexcept = default;
  ~GpioChip();
  GpioChip(const GpioChip&) = delete;
  GpioChip& operator=(const GpioChip&) = delete;
  GpioChip(GpioChip&& other) noexcept;
  GpioChip& operator=(GpioChip&& other) noexcept;

  // id: a name ("gpiochip0"), a path ("/dev/gpiochip0"), a label or a number.
  GpioStatus open(const char* id) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return chip_ != nullptr; }
  const char* name() const noexcept;   // "" when closed
  const char* label() const noexcept;  // "" when closed
  unsigned num_lines() const noexcept;
  int last_errno() const noexcept { return last_errno_; }
  gpiod_chip* native() const noexcept { return chip_; }

 private:
  gpiod_chip* chip_ = nullptr;
  int last_errno_ = 0;
};

}  // namespace terrastat::hal
