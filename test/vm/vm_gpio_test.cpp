// libgpiod wrapper against gpio-sim in the bench VM. The simulator's sysfs side is the
// independent reference: sim_gpioN/value shows what an output drives, and writing
// pull-up/pull-down to sim_gpioN/pull moves an input as a wire would.
#include <catch2/catch.hpp>
#include <string>

#include "hal/gpio/gpio_line.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/vm/vm_support.hpp"

using terrastat::TimeNs;
using terrastat::hal::GpioChip;
using terrastat::hal::GpioEdge;
using terrastat::hal::GpioEdgeEvent;
using terrastat::hal::GpioInput;
using terrastat::hal::GpioLineConfig;
using terrastat::hal::GpioOutput;
using terrastat::hal::GpioStatus;
using terrastat::test::vm::monotonic_now_ns;
using terrastat::test::vm::read_text;
using terrastat::test::vm::wait_readable;
using terrastat::test::vm::write_text;

namespace {

constexpr const char* kLabel = "terrastat-sim";  // set by tools/benchvm/init.sh

// sysfs folder of simulated line `offset`, found from the chip's configfs entry.
std::string sim_line(unsigned offset) {
  const std::string cfg = "/sys/kernel/config/gpio-sim/terrastat";
  const std::string dev = read_text(cfg + "/dev_name");
  const std::string chip = read_text(cfg + "/bank0/chip_name");
  REQUIRE_FALSE(dev.empty());
  return "/sys/devices/platform/" + dev + "/" + chip + "/sim_gpio" + std::to_string(offset);
}

void open_chip(GpioChip& chip) {
  const GpioStatus s = chip.open(kLabel);
  INFO("open " << kLabel << ": " << to_string(s) << " errno " << chip.last_errno());
  REQUIRE(s == GpioStatus::ok);
}

}  // namespace

TEST_CASE("the simulated chip is found by its label with the product's line names", "[vm][gpio]") {
  GpioChip chip;
  open_chip(chip);
  CHECK(std::string(chip.label()) == kLabel);
  CHECK(std::string(chip.name()).rfind("gpiochip", 0) == 0);
  CHECK(chip.num_lines() == 8);
  GpioChip by_name;
  CHECK(by_name.open(chip.name()) == GpioStatus::ok);
}

TEST_CASE("an output line drives what the simulator reads back", "[vm][gpio]") {
  GpioChip chip;
  open_chip(chip);
  GpioOutput heartbeat;
  REQUIRE(heartbeat.request(chip, "heartbeat_out", false) == GpioStatus::ok);
  CHECK(heartbeat.offset() == 2);
  const std::string value = sim_line(2) + "/value";
  CHECK(read_text(value) == "0");
  REQUIRE(heartbeat.set(true) == GpioStatus::ok);
  CHECK(read_text(value) == "1");
  REQUIRE(heartbeat.set(false) == GpioStatus::ok);
  CHECK(read_text(value) == "0");

  GpioOutput ready;
  GpioLineConfig low;
  low.active_low = true;
  REQUIRE(ready.request(chip, "ready_out", true, low) == GpioStatus::ok);
  CHECK(read_text(sim_line(3) + "/value") == "0");  // active = electrically low
}

TEST_CASE("input edges arrive with monotonic timestamps", "[vm][gpio]") {
  GpioChip chip;
  open_chip(chip);
  const std::string pull = sim_line(0) + "/pull";
  REQUIRE(write_text(pull, "pull-down"));
  GpioInput estop;
  REQUIRE(estop.request(chip, "estop_in", GpioEdge::both) == GpioStatus::ok);
  GpioEdgeEvent ev;
  CHECK(estop.read_event(ev) == GpioStatus::no_event);

  const TimeNs before = monotonic_now_ns();
  REQUIRE(write_text(pull, "pull-up"));
  const TimeNs after = monotonic_now_ns();
  REQUIRE(wait_readable(estop.event_fd(), 1000));
  REQUIRE(estop.read_event(ev) == GpioStatus::ok);
  CHECK(ev.rising);
  CHECK(ev.monotonic_ns >= before);
  CHECK(ev.monotonic_ns <= after);
  bool level = false;
  REQUIRE(estop.get(level) == GpioStatus::ok);
  CHECK(level);

  REQUIRE(write_text(pull, "pull-down"));
  REQUIRE(wait_readable(estop.event_fd(), 1000));
  GpioEdgeEvent fall;
  REQUIRE(estop.read_event(fall) == GpioStatus::ok);
  CHECK_FALSE(fall.rising);
  CHECK(fall.monotonic_ns > ev.monotonic_ns);
  CHECK(estop.counters().rising == 1);
  CHECK(estop.counters().falling == 1);
  CHECK(estop.read_event(ev) == GpioStatus::no_event);
}

TEST_CASE("a line held by another consumer is reported busy with its holder", "[vm][gpio]") {
  GpioChip first_chip;
  open_chip(first_chip);
  GpioOutput holder;
  GpioLineConfig cfg;
  cfg.consumer = "ts-holder";
  REQUIRE(holder.request(first_chip, "horn_out", false, cfg) == GpioStatus::ok);
  GpioChip second_chip;
  open_chip(second_chip);
  GpioOutput second;
  CHECK(second.request(second_chip, "horn_out", true) == GpioStatus::busy);
  CHECK(std::string(second.holder()) == "ts-holder");
  CHECK_FALSE(second.is_requested());
  CHECK(second.set(true) == GpioStatus::not_requested);
  holder.release();
  CHECK(second.request(second_chip, "horn_out", true) == GpioStatus::ok);
}

TEST_CASE("unknown lines are reported as no_line", "[vm][gpio]") {
  GpioChip chip;
  open_chip(chip);
  GpioInput in;
  CHECK(in.request(chip, "no_such_line", GpioEdge::none) == GpioStatus::no_line);
  CHECK(in.request(chip, 99U, GpioEdge::none) == GpioStatus::no_line);
  CHECK(in.request(chip, 1U, GpioEdge::none) == GpioStatus::ok);  // pps_in by offset
}

TEST_CASE("set, get and an empty event poll allocate nothing", "[vm][gpio][alloc]") {
  GpioChip chip;
  open_chip(chip);
  GpioOutput out;
  REQUIRE(out.request(chip, "spare6", false) == GpioStatus::ok);
  GpioInput in;
  REQUIRE(in.request(chip, "brake_ok_in", GpioEdge::both) == GpioStatus::ok);
  int failures = 0;
  bool level = false;
  GpioEdgeEvent ev;
  const terrastat::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    failures += out.set((i & 1) != 0) == GpioStatus::ok ? 0 : 1;
    failures += in.get(level) == GpioStatus::ok ? 0 : 1;
    failures += in.read_event(ev) == GpioStatus::no_event ? 0 : 1;
  }
  CHECK(scope.count() == 0);
  CHECK(failures == 0);
}
