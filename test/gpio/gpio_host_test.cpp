// What the host can check of the GPIO wrapper (no GPIO chip here): absent chips and lines
// and misuse come back as values. Real lines are tested on gpio-sim in the bench VM.
#include <catch2/catch.hpp>
#include <cerrno>
#include <string>

#include "hal/gpio/gpio_line.hpp"

using terrastat::hal::GpioChip;
using terrastat::hal::GpioEdge;
using terrastat::hal::GpioEdgeEvent;
using terrastat::hal::GpioInput;
using terrastat::hal::GpioOutput;
using terrastat::hal::GpioStatus;

TEST_CASE("a chip that does not exist is reported as no_chip", "[gpio]") {
  GpioChip chip;
  CHECK(chip.open("terrastat-no-such-chip") == GpioStatus::no_chip);
  CHECK(chip.open("/dev/terrastat-no-such-gpiochip") == GpioStatus::no_chip);
  CHECK(chip.open("") == GpioStatus::no_chip);
  CHECK_FALSE(chip.is_open());
  CHECK(std::string(chip.name()).empty());
  CHECK(chip.num_lines() == 0);
}

TEST_CASE("lines of a closed chip and unrequested lines are refused", "[gpio]") {
  GpioChip chip;
  GpioOutput out;
  CHECK(out.request(chip, "heartbeat_out", false) == GpioStatus::no_chip);
  CHECK(out.set(true) == GpioStatus::not_requested);
  GpioInput in;
  CHECK(in.request(chip, 3U, GpioEdge::both) == GpioStatus::no_chip);
  bool v = false;
  CHECK(in.get(v) == GpioStatus::not_requested);
  GpioEdgeEvent ev;
  CHECK(in.read_event(ev) == GpioStatus::not_requested);
  CHECK(in.event_fd() == -1);
}

TEST_CASE("errno values map to the statuses the caller acts on", "[gpio]") {
  using terrastat::hal::gpio_status_from_errno;
  CHECK(gpio_status_from_errno(EBUSY, GpioStatus::no_line) == GpioStatus::busy);
  CHECK(gpio_status_from_errno(ENOENT, GpioStatus::no_line) == GpioStatus::no_line);
  CHECK(gpio_status_from_errno(ENOENT, GpioStatus::no_chip) == GpioStatus::no_chip);
  CHECK(gpio_status_from_errno(EACCES, GpioStatus::no_chip) == GpioStatus::permission_denied);
  CHECK(gpio_status_from_errno(EAGAIN, GpioStatus::no_chip) == GpioStatus::no_event);
  CHECK(gpio_status_from_errno(EIO, GpioStatus::no_chip) == GpioStatus::os_error);
  CHECK(std::string(to_string(GpioStatus::busy)).find("busy") != std::string::npos);
}
