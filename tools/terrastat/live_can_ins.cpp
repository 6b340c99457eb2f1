#include "tools/terrastat/live_can_ins.hpp"

#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "hal/can/socketcan.hpp"
#include "pipeline/clock_domains.hpp"
#include "tools/terrastat/can_ins_watch.hpp"
#include "tools/terrastat/live_view.hpp"

namespace terrastat::cli {

std::string can_interface_problem(const std::string& name) {
  if (name.empty() || name.size() >= IFNAMSIZ) {
    return "not an interface name (1 to " + std::to_string(IFNAMSIZ - 1) + " characters)";
  }
  if (::if_nametoindex(name.c_str()) == 0) {
    return "no such network interface (`ip link` lists them)";
  }
  // The link type through an ordinary datagram socket: works without AF_CAN in the kernel.
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return std::string("cannot ask for its link type: ") + std::strerror(errno);
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name.c_str(), name.size());
  const int rc = ::ioctl(fd, SIOCGIFHWADDR, &ifr);
  const int err = errno;
  ::close(fd);
  if (rc != 0) {
    return std::string("cannot ask for its link type: ") + std::strerror(err);
  }
  if (ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    return "not a CAN interface (link type " + std::to_string(ifr.ifr_hwaddr.sa_family) +
           ", CAN is " + std::to_string(ARPHRD_CAN) + "; e.g. can0, vcan0)";
  }
  return "";
}

namespace {

TimeNs realtime_ns() {
  timespec ts{};
  (void)::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

// Reads what is pending into the watch: at most 4096 frames (~1 s of a busy 500 kbit/s
// bus), so the caller gets to its clock. A failed read ends it with the reason.
std::string read_pass(hal::CanSocket& socket, CanInsWatch& watch, int leap_seconds) {
  for (int i = 0; i < 4096; ++i) {
    hal::CanFrame f;
    TimeNs rx_realtime = 0;
    const hal::CanIo io = socket.receive(f, rx_realtime);
    if (io == hal::CanIo::would_block) {
      break;
    }
    if (io == hal::CanIo::error_frame) {
      watch.error_frame();
      continue;
    }
    if (io == hal::CanIo::link_down) {  // counted and shown; wait, do not spin on it
      watch.link_down();
      (void)::poll(nullptr, 0, 100);
      break;
    }
    if (io != hal::CanIo::ok) {
      return std::string("read failed: ") + hal::to_string(io);
    }
    const TimeNs rx = rx_realtime != 0 ? rx_realtime : realtime_ns();
    watch.frame(f, pipeline::gps_from_realtime(pipeline::RealtimeNs{rx}, leap_seconds).ns);
  }
  return "";
}

int finish(Report& r, const LiveCanInsOptions& o, const CanInsWatch& w, double elapsed,
           const std::string& failure) {
  const CanInsWatchTotals& t = w.totals();
  r.field("interface", o.interface);
  r.field("seconds", elapsed);
  r.field("frames", t.frames);
  r.field("solutions", t.samples);
  r.field("error_frames", t.error_frames);
  r.field("link_down", t.link_down);
  r.field("drops", w.drops());
  r.field("fast_packet_sequence_errors", w.fast_packets().sequence_errors);
  r.field("bad_payloads", w.decoder().bad_payload);
  r.field("ignored_pgn_messages", w.decoder().ignored_pgn);
  r.field("have_fix", w.last_fix().has_value());
  if (const auto& fix = w.last_fix()) {
    r.field("latitude_deg", fix->latitude_deg);
    r.field("longitude_deg", fix->longitude_deg);
    r.field("height_m", fix->height_ellipsoid_m);
    r.field("ins_status", static_cast<std::uint64_t>(fix->ins_status));
    r.field("gps_time_s", static_cast<double>(fix->t_gps_ns) * 1e-9);
    r.field("latency_s", static_cast<double>(w.last_latency_ns().value_or(0)) * 1e-9);
  }
  r.say("ins --can: %llu frames, %llu INS solutions in %.1f s\n",
        static_cast<unsigned long long>(t.frames), static_cast<unsigned long long>(t.samples),
        elapsed);
  if (!failure.empty()) {
    return r.fail(kFailed, "--can %s: %s", o.interface.c_str(), failure.c_str());
  }
  if (t.samples == 0 && !o.allow_empty) {
    return r.fail(kFailed,
                  "--can %s: no INS solution arrived (%llu frames; check the bus, its bit rate "
                  "and the INS's CAN log configuration); --allow-empty accepts that",
                  o.interface.c_str(), static_cast<unsigned long long>(t.frames));
  }
  return kOk;
}

}  // namespace

int run_live_can_ins(const LiveCanInsOptions& o, Report& r) {
  if (const std::string why = can_interface_problem(o.interface); !why.empty()) {
    return r.fail(kFailed, "--can %s: %s", o.interface.c_str(), why.c_str());
  }
  hal::CanSocket socket;
  hal::CanSocketOptions so;
  so.fd = false;  // NMEA 2000 is classic CAN
  so.loopback = false;
  so.error_frames = true;
  so.timestamps = true;
  if (const hal::CanOpenStatus s = socket.open(o.interface.c_str(), so);
      s != hal::CanOpenStatus::ok) {
    return r.fail(kFailed, "--can %s: %s", o.interface.c_str(), hal::to_string(s));
  }
  r.say("ins --can: reading %s\n", o.interface.c_str());
  std::fflush(stdout);
  const StopOnSignal stop;
  const bool tty = r.text() && ::isatty(STDOUT_FILENO) == 1;
  CanInsWatch watch;
  const std::string label = "ins --can " + o.interface;
  const auto start = std::chrono::steady_clock::now();
  auto next_report = start + std::chrono::seconds(1);
  bool drawn = false;
  double elapsed = 0.0;
  std::string failure;
  // Bounded by --seconds or a signal; each pass waits at most 100 ms for a frame.
  while (!stop.requested() && failure.empty()) {
    pollfd p{.fd = socket.native_handle(), .events = POLLIN, .revents = 0};
    (void)::poll(&p, 1, 100);  // EINTR (a signal) ends the wait like a timeout
    failure = read_pass(socket, watch, o.leap_seconds);
    const auto now = std::chrono::steady_clock::now();
    elapsed = std::chrono::duration<double>(now - start).count();
    if (now >= next_report) {
      draw_status(r, watch.status(label, elapsed, tty), CanInsWatch::kBlockLines, tty, drawn);
      next_report += std::chrono::seconds(1);
    }
    if (o.seconds > 0.0 && elapsed >= o.seconds) {
      break;
    }
  }
  return finish(r, o, watch, elapsed, failure);
}

}  // namespace terrastat::cli
