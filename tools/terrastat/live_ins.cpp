#include "tools/terrastat/live_ins.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <span>

#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/novatel_protocol.hpp"
#include "hal/serial/serial_port.hpp"
#include "tools/terrastat/live_view.hpp"

namespace terrastat::cli {

namespace nv = hal::novatel;

namespace {

struct Seen {
  std::uint64_t frames = 0;
  std::map<std::string, std::uint64_t> this_second;  // log name -> frames
  std::optional<nv::InsPva> last_fix;
  std::uint16_t week = 0;
  std::uint32_t ms_of_week = 0;
  std::uint8_t time_status = 0;
  bool have_time = false;
};

std::string name_of(const nv::Frame& f) {
  if (f.format == nv::FrameFormat::kAsciiLong || f.format == nv::FrameFormat::kAsciiShort) {
    return std::string(f.text.substr(0, f.text.find_first_of(",;")));
  }
  const auto known = nv::message_name(f.message_id);
  return known != "?" ? std::string(known) : "id " + std::to_string(f.message_id);
}

void take(nv::Framer& framer, Seen& s) {
  nv::Frame frame;
  nv::Message msg;
  while (framer.next(frame)) {
    ++s.frames;
    ++s.this_second[name_of(frame)];
    if (nv::decode(frame, msg) != nv::DecodeResult::kOk) {
      continue;
    }
    s.week = msg.header.week;
    s.ms_of_week = msg.header.ms_of_week;
    s.time_status = msg.header.time_status;
    s.have_time = true;
    if (const auto* pva = std::get_if<nv::InsPva>(&msg.body)) {
      s.last_fix = *pva;
    }
  }
}

std::string status_text(const Seen& s, const nv::FramerStats& f, const nv::FramerStats& prev,
                        std::uint64_t prev_frames, double elapsed_s, bool block) {
  const char* sep = block ? "\n  " : "; ";
  std::string logs;
  for (const auto& [name, n] : s.this_second) {
    logs += (logs.empty() ? "" : " ") + name + " " + std::to_string(n);
  }
  std::string time = "no log decoded";
  if (s.have_time) {
    char b[96];
    std::snprintf(b, sizeof b, "GPS week %u, %.3f s, time status %u", s.week, s.ms_of_week * 1e-3,
                  s.time_status);
    time = b;
  }
  std::string fix = "none";
  if (s.last_fix) {
    char b[160];
    const auto status = nv::ins_status_name(s.last_fix->ins_status);
    std::snprintf(b, sizeof b, "%.7f, %.7f deg, %.2f m, INS %.*s", s.last_fix->latitude_deg,
                  s.last_fix->longitude_deg, s.last_fix->height_m, static_cast<int>(status.size()),
                  status.data());
    fix = b;
  }
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "ins --serial %.0f s: %llu bytes/s, %llu frames/s (%s)%sdrops: %llu CRC, %llu "
                "length, %llu format errors, %llu garbage bytes%stime: %s%slast fix: %s",
                elapsed_s, static_cast<unsigned long long>(f.bytes_in - prev.bytes_in),
                static_cast<unsigned long long>(s.frames - prev_frames),
                logs.empty() ? "none" : logs.c_str(), sep,
                static_cast<unsigned long long>(f.crc_errors - prev.crc_errors),
                static_cast<unsigned long long>(f.length_errors - prev.length_errors),
                static_cast<unsigned long long>(f.ascii_format_errors - prev.ascii_format_errors),
                static_cast<unsigned long long>(f.garbage_bytes - prev.garbage_bytes), sep,
                time.c_str(), sep, fix.c_str());
  return buf;
}

// The totals (JSON fields and a last line) and the exit status.
int finish_live_ins(Report& r, const LiveInsOptions& o, const nv::FramerStats& f, const Seen& seen,
                    double elapsed, const std::string& failure) {
  r.field("seconds", elapsed);
  r.field("bytes", f.bytes_in);
  r.field("frames", seen.frames);
  r.field("crc_errors", f.crc_errors);
  r.field("length_errors", f.length_errors);
  r.field("garbage_bytes", f.garbage_bytes);
  r.field("have_fix", seen.last_fix.has_value());
  if (seen.last_fix) {
    r.field("latitude_deg", seen.last_fix->latitude_deg);
    r.field("longitude_deg", seen.last_fix->longitude_deg);
    r.field("ins_status", std::string_view(nv::ins_status_name(seen.last_fix->ins_status)));
  }
  r.say("ins --serial: %llu bytes, %llu frames in %.1f s\n",
        static_cast<unsigned long long>(f.bytes_in), static_cast<unsigned long long>(seen.frames),
        elapsed);
  if (!failure.empty()) {
    return r.fail(kFailed, "--serial %s: %s", o.device.c_str(), failure.c_str());
  }
  if (seen.frames == 0 && !o.allow_empty) {
    return r.fail(kFailed,
                  "--serial %s: no NovAtel frame arrived (check the port, --baud and the "
                  "receiver's log configuration); --allow-empty accepts that",
                  o.device.c_str());
  }
  return kOk;
}

}  // namespace

int run_live_ins(const LiveInsOptions& o, Report& r) {
  hal::serial::SerialPort port;
  if (const auto e = port.open({.device = o.device, .baud = o.baud});
      e != hal::serial::SerialError::kNone) {
    const auto why = hal::serial::describe(e);
    return r.fail(kFailed, "--serial %s: %.*s", o.device.c_str(), static_cast<int>(why.size()),
                  why.data());
  }
  r.say("ins --serial: reading %s at %u baud\n", o.device.c_str(), o.baud);
  std::fflush(stdout);
  const StopOnSignal stop;
  const bool tty = r.text() && ::isatty(STDOUT_FILENO) == 1;
  nv::Framer framer;
  Seen seen;
  nv::FramerStats prev{};
  std::uint64_t prev_frames = 0;
  std::array<std::byte, 4096> buf{};
  const auto start = std::chrono::steady_clock::now();
  auto next_report = start + std::chrono::seconds(1);
  bool drawn = false;
  double elapsed = 0.0;
  std::string failure;
  // Bounded by --seconds or a signal; each pass waits at most 100 ms for the port.
  while (!stop.requested()) {
    const auto ready = port.wait_readable(100);
    const auto got = ready.ok() && ready.bytes > 0 ? port.read(buf) : ready;
    if (!got.ok()) {
      const auto why = hal::serial::describe(got.error);
      failure.assign(why.begin(), why.end());
      break;
    }
    std::span<const std::byte> rest(buf.data(), got.bytes);
    while (!rest.empty()) {
      rest = rest.subspan(framer.write(rest));
      take(framer, seen);  // drains, so the rest fits next time round
    }
    const auto now = std::chrono::steady_clock::now();
    elapsed = std::chrono::duration<double>(now - start).count();
    if (now >= next_report) {
      const std::string text = status_text(seen, framer.stats(), prev, prev_frames, elapsed, tty);
      draw_status(r, text, 4, tty, drawn);
      prev = framer.stats();
      prev_frames = seen.frames;
      seen.this_second.clear();
      next_report += std::chrono::seconds(1);
    }
    if (o.seconds > 0.0 && elapsed >= o.seconds) {
      break;
    }
  }
  return finish_live_ins(r, o, framer.stats(), seen, elapsed, failure);
}

}  // namespace terrastat::cli
