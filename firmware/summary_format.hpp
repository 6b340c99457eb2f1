#pragma once
// printf-style formatting for terrastatd's summary and its counter lines: written after the
// run (or at start-up), never on a task's periodic path, so it may allocate. A line is never
// truncated, whatever its length (the text is sized first).
#include <string>

namespace terrastat::firmware {

[[gnu::format(printf, 1, 2)]] std::string format(const char* fmt, ...);

// Counters of any integer type as printf's %llu / %lld take them.
template <class T>
constexpr unsigned long long u64(T v) noexcept {
  return static_cast<unsigned long long>(v);
}

}  // namespace terrastat::firmware
