#pragma once
// Output and input lines of a GpioChip (libgpiod 1.6). Requesting a line is initialisation;
// set(), get() and read_event() afterwards are single non-blocking system calls that do not
// allocate or throw. A line held by another consumer is reported as busy, with its holder.
#include <array>
#include <cstdint>

#include "core/common/time.hpp"
#include "hal/gpio/gpio_chip.hpp"
#include "hal/gpio/gpio_status.hpp"

struct gpiod_line;

namespace terrastat::hal {

enum class GpioBias : std::uint8_t { as_is, disabled, pull_up, pull_down };
enum class GpioEdge : std::uint8_t { none, rising, falling, both };

struct GpioLineConfig {
  const char* consumer = "terrastat";
  bool active_low = false;
  GpioBias bias = GpioBias::as_is;
};

// A line picked by its name (gpio-sim / device-tree line names) or by its offset.
struct GpioLineRef {
  GpioLineRef(const char* line_name) noexcept : name(line_name) {}  // NOLINT: implicit on purpose
  GpioLineRef(unsigned line_offset) noexcept : offset(line_offset) {}  // NOLINT
  const char* name = nullptr;
  unsigned offset = 0;
};

class GpioLine {
 public:
  GpioLine(const GpioLine&) = delete;
  GpioLine& operator=(const GpioLine&) = delete;
  bool is_requested() const noexcept { return line_ != nullptr; }
  void release() noexcept;
  unsigned offset() const noexcept { return offset_; }
  // After a busy result: the consumer name of whoever holds the line ("" if it has none).
  const char* holder() const noexcept { return holder_.data(); }
  int last_errno() const noexcept { return last_errno_; }

 protected:
  GpioLine() noexcept = default;
  ~GpioLine();
  GpioLine(GpioLine&& other) noexcept;
  GpioLine& operator=(GpioLine&& other) noexcept;
  GpioStatus request_line(GpioChip& chip, GpioLineRef ref, int request_type, int initial,
                          const GpioLineConfig& config) noexcept;
  GpioStatus fail(GpioStatus status) noexcept;

  gpiod_line* line_ = nullptr;
  unsigned offset_ = 0;
  int last_errno_ = 0;
  std::array<char, 32> holder_{};

 private:
  void note_holder(gpiod_line* line) noexcept;
};

class GpioOutput : public GpioLine {
 public:
  GpioStatus request(GpioChip& chip, GpioLineRef ref, bool initial,
                     const GpioLineConfig& config = {}) noexcept;
  GpioStatus set(bool active) noexcept;
};

struct GpioEdgeEvent {
  bool rising = false;
  TimeNs monotonic_ns = 0;  // kernel timestamp of the edge, CLOCK_MONOTONIC
};

struct GpioInputCounters {
  std::uint64_t rising = 0;
  std::uint64_t falling = 0;
  std::uint64_t read_errors = 0;
};

class GpioInput : public GpioLine {
 public:
  GpioStatus request(GpioChip& chip, GpioLineRef ref, GpioEdge edge,
                     const GpioLineConfig& config = {}) noexcept;
  GpioStatus get(bool& active) noexcept;
  // One pending edge, or no_event. Only for lines requested with an edge.
  GpioStatus read_event(GpioEdgeEvent& event) noexcept;
  int event_fd() const noexcept { return event_fd_; }  // for poll()
  const GpioInputCounters& counters() const noexcept { return counters_; }

 private:
  int event_fd_ = -1;
  GpioInputCounters counters_{};
};

}  // namespace terrastat::hal
