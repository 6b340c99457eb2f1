#include "hal/gpio/gpio_chip.hpp"

#include <gpiod.h>

#include <cerrno>
#include <utility>

namespace terrastat::hal {

GpioChip::~GpioChip() { close(); }

GpioChip::GpioChip(GpioChip&& other) noexcept
    : chip_(std::exchange(other.chip_, nullptr)), last_errno_(other.last_errno_) {}

GpioChip& GpioChip::operator=(GpioChip&& other) noexcept {
  if (this != &other) {
    close();
    chip_ = std::exchange(other.chip_, nullptr);
    last_errno_ = other.last_errno_;
  }
  return *this;
}

GpioStatus GpioChip::open(const char* id) noexcept {
  close();
  if (id == nullptr || id[0] == '\0') {
    return GpioStatus::no_chip;
  }
  errno = 0;
  chip_ = ::gpiod_chip_open_lookup(id);
  if (chip_ == nullptr) {
    last_errno_ = errno == 0 ? ENOENT : errno;
    return gpio_status_from_errno(last_errno_, GpioStatus::no_chip);
  }
  return GpioStatus::ok;
}

void GpioChip::close() noexcept {
  if (chip_ != nullptr) {
    ::gpiod_chip_close(chip_);
    chip_ = nullptr;
  }
}

const char* GpioChip::name() const noexcept {
  return chip_ != nullptr ? ::gpiod_chip_name(chip_) : "";
}

const char* GpioChip::label() const noexcept {
  return chip_ != nullptr ? ::gpiod_chip_label(chip_) : "";
}

unsigned GpioChip::num_lines() const noexcept {
  return chip_ != nullptr ? ::gpiod_chip_num_lines(chip_) : 0U;
}

}  // namespace terrastat::hal
