#include "hal/gpio/gpio_line.hpp"

#include <fcntl.h>
#include <gpiod.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace terrastat::hal {

namespace {

int request_flags(const GpioLineConfig& c) noexcept {
  int flags = c.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  switch (c.bias) {
    case GpioBias::as_is:
      break;
    case GpioBias::disabled:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
      break;
    case GpioBias::pull_up:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
      break;
    case GpioBias::pull_down:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
      break;
  }
  return flags;
}

int edge_request_type(GpioEdge edge) noexcept {
  switch (edge) {
    case GpioEdge::none:
      return GPIOD_LINE_REQUEST_DIRECTION_INPUT;
    case GpioEdge::rising:
      return GPIOD_LINE_REQUEST_EVENT_RISING_EDGE;
    case GpioEdge::falling:
      return GPIOD_LINE_REQUEST_EVENT_FALLING_EDGE;
    case GpioEdge::both:
      return GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES;
  }
  return GPIOD_LINE_REQUEST_DIRECTION_INPUT;
}

}  // namespace

GpioLine::~GpioLine() { release(); }

GpioLine::GpioLine(GpioLine&& other) noexcept
    : line_(std::exchange(other.line_, nullptr)),
      offset_(other.offset_),
      last_errno_(other.last_errno_),
      holder_(other.holder_) {}

GpioLine& GpioLine::operator=(GpioLine&& other) noexcept {
  if (this != &other) {
    release();
    line_ = std::exchange(other.line_, nullptr);
    offset_ = other.offset_;
    last_errno_ = other.last_errno_;
    holder_ = other.holder_;
  }
  return *this;
}

void GpioLine::release() noexcept {
  if (line_ != nullptr) {
    ::gpiod_line_release(line_);
    line_ = nullptr;
  }
}

GpioStatus GpioLine::fail(GpioStatus status) noexcept {
  last_errno_ = errno;
  return status;
}

void GpioLine::note_holder(gpiod_line* line) noexcept {
  holder_.fill('\0');
  if (::gpiod_line_update(line) != 0) {
    return;
  }
  const char* consumer = ::gpiod_line_consumer(line);
  if (consumer != nullptr) {
    std::strncpy(holder_.data(), consumer, holder_.size() - 1);
  }
}

GpioStatus GpioLine::request_line(GpioChip& chip, GpioLineRef ref, int request_type, int initial,
                                  const GpioLineConfig& config) noexcept {
  release();
  holder_.fill('\0');
  if (!chip.is_open()) {
    return GpioStatus::no_chip;
  }
  errno = 0;
  gpiod_line* line = ref.name != nullptr ? ::gpiod_chip_find_line(chip.native(), ref.name)
                                         : ::gpiod_chip_get_line(chip.native(), ref.offset);
  if (line == nullptr) {
    last_errno_ = errno == 0 ? ENOENT : errno;
    const GpioStatus s = gpio_status_from_errno(last_errno_, GpioStatus::no_line);
    return s == GpioStatus::invalid_argument ? GpioStatus::no_line : s;  // offset out of range
  }
  const gpiod_line_request_config rc{config.consumer, request_type, request_flags(config)};
  if (::gpiod_line_request(line, &rc, initial) != 0) {
    last_errno_ = errno;
    const GpioStatus s = gpio_status_from_errno(last_errno_, GpioStatus::os_error);
    if (s == GpioStatus::busy) {
      note_holder(line);
    }
    return s;
  }
  line_ = line;
  offset_ = ::gpiod_line_offset(line);
  return GpioStatus::ok;
}

GpioStatus GpioOutput::request(GpioChip& chip, GpioLineRef ref, bool initial,
                               const GpioLineConfig& config) noexcept {
  return request_line(chip, ref, GPIOD_LINE_REQUEST_DIRECTION_OUTPUT, initial ? 1 : 0, config);
}

GpioStatus GpioOutput::set(bool active) noexcept {
  if (line_ == nullptr) {
    return GpioStatus::not_requested;
  }
  if (::gpiod_line_set_value(line_, active ? 1 : 0) != 0) {
    return fail(gpio_status_from_errno(errno, GpioStatus::os_error));
  }
  return GpioStatus::ok;
}

GpioStatus GpioInput::request(GpioChip& chip, GpioLineRef ref, GpioEdge edge,
                              const GpioLineConfig& config) noexcept {
  event_fd_ = -1;
  const GpioStatus s = request_line(chip, ref, edge_request_type(edge), 0, config);
  if (s != GpioStatus::ok || edge == GpioEdge::none) {
    return s;
  }
  event_fd_ = ::gpiod_line_event_get_fd(line_);
  const int fl = event_fd_ >= 0 ? ::fcntl(event_fd_, F_GETFL) : -1;
  if (fl < 0 || ::fcntl(event_fd_, F_SETFL, fl | O_NONBLOCK) != 0) {
    last_errno_ = errno;
    release();
    event_fd_ = -1;
    return GpioStatus::os_error;
  }
  return GpioStatus::ok;
}

GpioStatus GpioInput::get(bool& active) noexcept {
  if (line_ == nullptr) {
    return GpioStatus::not_requested;
  }
  const int v = ::gpiod_line_get_value(line_);
  if (v < 0) {
    ++counters_.read_errors;
    return fail(gpio_status_from_errno(errno, GpioStatus::os_error));
  }
  active = v != 0;
  return GpioStatus::ok;
}

GpioStatus GpioInput::read_event(GpioEdgeEvent& event) noexcept {
  if (line_ == nullptr || event_fd_ < 0) {
    return GpioStatus::not_requested;
  }
  gpiod_line_event ev{};
  if (::gpiod_line_event_read_fd_multiple(event_fd_, &ev, 1) != 1) {
    if (errno == EAGAIN) {
      return GpioStatus::no_event;
    }
    ++counters_.read_errors;
    return fail(gpio_status_from_errno(errno, GpioStatus::os_error));
  }
  event.rising = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
  event.monotonic_ns = static_cast<TimeNs>(ev.ts.tv_sec) * kNsPerS + ev.ts.tv_nsec;
  ++(event.rising ? counters_.rising : counters_.falling);
  return GpioStatus::ok;
}

}  // namespace terrastat::hal
