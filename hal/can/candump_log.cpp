#include "hal/can/candump_log.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <span>

#include "core/cancost/bus_time.hpp"

namespace terrastat::hal {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}

bool parse_hex(std::string_view s, std::uint32_t& v) noexcept {
  if (s.empty() || s.size() > 8) {
    return false;
  }
  v = 0;
  for (const char c : s) {
    const int h = hex_value(c);
    if (h < 0) {
      return false;
    }
    v = (v << 4U) | static_cast<std::uint32_t>(h);
  }
  return true;
}

bool parse_stamp(std::string_view s, TimeNs& ns) noexcept {
  // "(seconds.micro)"
  if (s.size() < 4 || s.front() != '(' || s.back() != ')') {
    return false;
  }
  s = s.substr(1, s.size() - 2);
  const auto dot = s.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot > 12 || s.size() - dot - 1 > 9) {
    return false;
  }
  TimeNs sec = 0;
  for (const char c : s.substr(0, dot)) {
    if (c < '0' || c > '9') {
      return false;
    }
    sec = sec * 10 + (c - '0');
  }
  TimeNs frac = 0;
  std::size_t digits = 0;
  for (const char c : s.substr(dot + 1)) {
    if (c < '0' || c > '9') {
      return false;
    }
    frac = frac * 10 + (c - '0');
    ++digits;
  }
  for (; digits < 9; ++digits) {
    frac *= 10;
  }
  ns = sec * kNsPerS + frac;
  return true;
}

bool parse_data(std::string_view hex, CanFrame& f) noexcept {
  if (hex.size() % 2 != 0 || hex.size() / 2 > (f.fd ? 64U : 8U)) {
    return false;
  }
  for (std::size_t i = 0; i < hex.size() / 2; ++i) {
    const int a = hex_value(hex[2 * i]);
    const int b = hex_value(hex[2 * i + 1]);
    if (a < 0 || b < 0) {
      return false;
    }
    f.data[i] = static_cast<std::uint8_t>(a * 16 + b);
  }
  f.len = static_cast<std::uint8_t>(hex.size() / 2);
  return !f.fd || is_valid_fd_length(f.len);
}

}  // namespace

std::size_t format_candump_line(TimeNs realtime_ns, std::string_view ifname, const CanFrame& f,
                                char* out) noexcept {
  const TimeNs us = realtime_ns / kNsPerUs;
  const int n =
      std::snprintf(out, kCandumpLineMax, "(%" PRId64 ".%06" PRId64 ") %.*s ", us / 1'000'000,
                    us % 1'000'000, static_cast<int>(ifname.size()), ifname.data());
  auto p = static_cast<std::size_t>(n > 0 ? n : 0);
  const int id_digits = f.extended ? 8 : 3;
  for (int d = id_digits - 1; d >= 0; --d) {
    out[p++] = kHex[(f.id >> (4U * static_cast<unsigned>(d))) & 0xFU];
  }
  out[p++] = '#';
  if (f.rtr && !f.fd) {
    out[p++] = 'R';
  } else {
    if (f.fd) {
      out[p++] = '#';
      out[p++] = kHex[(f.brs ? 1U : 0U) | 4U];  // FDF is always set on FD frames
    }
    for (std::size_t i = 0; i < f.len && i < 64; ++i) {
      out[p++] = kHex[f.data[i] >> 4U];
      out[p++] = kHex[f.data[i] & 0xFU];
    }
  }
  out[p++] = '\n';
  return p;
}

bool parse_candump_line(std::string_view line, CandumpRecord& out) noexcept {
  out = CandumpRecord{};
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) {
    line.remove_suffix(1);
  }
  const auto sp1 = line.find(' ');
  if (sp1 == std::string_view::npos || !parse_stamp(line.substr(0, sp1), out.realtime_ns)) {
    return false;
  }
  const auto sp2 = line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || sp2 - sp1 - 1 == 0 || sp2 - sp1 - 1 >= sizeof out.ifname) {
    return false;
  }
  std::memcpy(out.ifname, line.data() + sp1 + 1, sp2 - sp1 - 1);
  const std::string_view frame = line.substr(sp2 + 1);
  const auto hash = frame.find('#');
  if (hash == std::string_view::npos) {
    return false;
  }
  CanFrame& f = out.frame;
  const std::string_view id = frame.substr(0, hash);
  if ((id.size() != 3 && id.size() != 8) || !parse_hex(id, f.id)) {
    return false;
  }
  f.extended = id.size() == 8;
  if (f.extended ? f.id > 0x1FFFFFFFU : f.id > 0x7FFU) {
    return false;
  }
  std::string_view rest = frame.substr(hash + 1);
  if (rest == "R") {
    f.rtr = true;
    return true;
  }
  if (!rest.empty() && rest.front() == '#') {
    if (rest.size() < 2 || hex_value(rest[1]) < 0) {
      return false;
    }
    f.fd = true;
    f.brs = (hex_value(rest[1]) & 1) != 0;
    rest = rest.substr(2);
  }
  return parse_data(rest, f);
}

CandumpLogPort::CandumpLogPort(ByteSink& sink, std::string_view ifname, std::uint32_t nominal_bps,
                               std::uint32_t data_bps) noexcept
    : sink_(sink), nominal_bps_(nominal_bps), data_bps_(data_bps) {
  std::memcpy(ifname_, ifname.data(), std::min(ifname.size(), sizeof ifname_ - 1));
}

void CandumpLogPort::begin_job(TimeNs realtime_ns) noexcept {
  clock_ns_ = std::max(clock_ns_, realtime_ns);
}

CanIo CandumpLogPort::send(const CanFrame& frame) noexcept {
  char line[kCandumpLineMax + 8];
  const std::size_t n = format_candump_line(clock_ns_, ifname_, frame, line);
  if (!sink_.write(std::as_bytes(std::span<const char>(line, n)))) {
    ++failed_writes_;
    return CanIo::os_error;
  }
  cancost::WireFrame wf;
  wf.extended = frame.extended;
  wf.fd = frame.fd;
  wf.len = frame.len;
  clock_ns_ += cancost::worst_time_ns(wf, cancost::BusRates{nominal_bps_, data_bps_});
  ++lines_;
  return CanIo::ok;
}

}  // namespace terrastat::hal
