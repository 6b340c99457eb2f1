#pragma once
// Helpers for the tests that run inside the bench VM (tools/benchvm): waiting on a file
// descriptor with a bound, reading and writing sysfs attributes, the monotonic clock.
#include <string>

#include "core/common/time.hpp"

namespace terrastat::test::vm {

// True when fd became readable within timeout_ms.
bool wait_readable(int fd, int timeout_ms);
TimeNs monotonic_now_ns();
TimeNs realtime_now_ns();
// Whole content of a small text file without the trailing newline; "" if unreadable.
std::string read_text(const std::string& path);
bool write_text(const std::string& path, const std::string& text);
// A network interface brought up or down (SIOCSIFFLAGS); false if the kernel refused.
bool set_link_up(const char* ifname, bool up);

}  // namespace terrastat::test::vm
