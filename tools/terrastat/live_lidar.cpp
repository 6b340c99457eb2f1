#include "tools/terrastat/live_lidar.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "hal/velodyne/model.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "tools/terrastat/live_view.hpp"

namespace terrastat::cli {

namespace vel = hal::velodyne;

namespace {

const char* pps_name(vel::PpsStatus p) {
  switch (p) {
    case vel::PpsStatus::kAbsent:
      return "absent";
    case vel::PpsStatus::kSynchronizing:
      return "synchronizing";
    case vel::PpsStatus::kLocked:
      return "locked";
    default:
      return "error";
  }
}

// What the packets said, totals since the start.
struct Seen : vel::PacketHandler {
  std::uint64_t data = 0;
  std::uint64_t position = 0;
  std::uint64_t bad_position = 0;  // 512 B but not a valid position packet
  std::uint64_t other_model = 0;   // data packets whose factory byte names another model
  vel::Model model = vel::Model::kUnknown;
  std::optional<vel::PositionPacket> last_position;
  std::optional<vel::Gprmc> last_fix;  // the last valid RMC
  bool rmc_valid = false;              // the last RMC's status
  std::uint32_t last_data_toh_us = 0;  // the last data packet's top-of-hour stamp
  TimeNs last_data_kernel_ns = 0;

  void on_data(std::span<const std::uint8_t> p, TimeNs kernel_ns) noexcept override {
    ++data;
    const vel::Model m = vel::detect_model(p);
    if (model == vel::Model::kUnknown) {
      model = m;
    } else if (m != model) {
      ++other_model;
    }
    last_data_toh_us = vel::data_packet_toh_us(p);
    last_data_kernel_ns = kernel_ns;
  }
  void on_position(std::span<const std::uint8_t> p, TimeNs /*kernel_ns*/) noexcept override {
    vel::PositionError err = vel::PositionError::kNone;
    const auto pos = vel::parse_position_packet(p, &err);
    if (!pos) {
      ++bad_position;
      return;
    }
    ++position;
    last_position = pos;
    vel::NmeaError nerr = vel::NmeaError::kNone;
    if (const auto rmc = vel::parse_gprmc(pos->sentence(), &nerr)) {
      rmc_valid = rmc->valid;
      if (rmc->valid) {
        last_fix = rmc;
      }
    }
  }
};

std::string status_text(const Seen& s, const vel::ReceiverCounters& c,
                        const vel::ReceiverCounters& prev_c, std::uint64_t prev_data,
                        std::uint64_t prev_pos, double elapsed_s, bool block) {
  char buf[512];
  const char* sep = block ? "\n  " : "; ";
  const auto model = vel::model_info(s.model).name;
  std::string sync = "no position packet";
  if (s.last_position) {
    char b[160];
    std::snprintf(b, sizeof b, "PPS %s, GPRMC %s, last data stamp %.6f s past the hour",
                  pps_name(s.last_position->pps),
                  s.last_fix || s.rmc_valid ? (s.rmc_valid ? "valid" : "not valid") : "none",
                  s.last_data_toh_us * 1e-6);
    sync = b;
  }
  std::string fix = "none";
  if (s.last_fix) {
    char b[96];
    std::snprintf(b, sizeof b, "%.6f, %.6f deg, %.1f m/s", s.last_fix->latitude_deg,
                  s.last_fix->longitude_deg, s.last_fix->speed_mps);
    fix = b;
  }
  std::snprintf(buf, sizeof buf,
                "decode --live %.0f s: data %llu/s, position %llu/s%sdrops: %llu wrong size, %llu "
                "wrong source, %llu receive errors, %llu bad position%smodel %.*s (%llu packets "
                "naming another)%stime sync: %s%slast fix: %s",
                elapsed_s, static_cast<unsigned long long>(s.data - prev_data),
                static_cast<unsigned long long>(s.position - prev_pos), sep,
                static_cast<unsigned long long>(c.wrong_size - prev_c.wrong_size),
                static_cast<unsigned long long>(c.wrong_source - prev_c.wrong_source),
                static_cast<unsigned long long>(c.receive_errors - prev_c.receive_errors),
                static_cast<unsigned long long>(s.bad_position), sep,
                static_cast<int>(model.size()), model.data(),
                static_cast<unsigned long long>(s.other_model), sep, sync.c_str(), sep,
                fix.c_str());
  return buf;
}

void report_totals(Report& r, const Seen& s, const vel::ReceiverCounters& c, double elapsed_s) {
  const auto model = vel::model_info(s.model).name;
  r.field("seconds", elapsed_s);
  r.field("data_packets", s.data);
  r.field("position_packets", s.position);
  r.field("wrong_size", c.wrong_size);
  r.field("wrong_source", c.wrong_source);
  r.field("receive_errors", c.receive_errors);
  r.field("bad_position", s.bad_position);
  r.field("model", std::string_view(model));
  r.field("other_model_packets", s.other_model);
  r.field("pps", s.last_position ? pps_name(s.last_position->pps) : "none");
  r.field("gprmc_valid", s.rmc_valid);
}

}  // namespace

int run_live_lidar(const LiveLidarOptions& o, Report& r) {
  vel::UdpReceiver rx;
  std::string error;
  if (!rx.open(o.receiver, &error)) {
    return r.fail(kFailed, "--live: %s", error.c_str());
  }
  r.say("decode --live: listening on data port %u, position port %u%s%s\n", rx.bound_data_port(),
        rx.bound_position_port(), o.receiver.bind_interface.empty() ? "" : ", interface ",
        o.receiver.bind_interface.c_str());
  std::fflush(stdout);
  const StopOnSignal stop;
  const bool tty = r.text() && ::isatty(STDOUT_FILENO) == 1;
  Seen seen;
  vel::ReceiverCounters prev_c{};
  std::uint64_t prev_data = 0, prev_pos = 0;
  const auto start = std::chrono::steady_clock::now();
  auto next_report = start + std::chrono::seconds(1);
  bool drawn = false;
  double elapsed = 0.0;
  // Bounded by --seconds or a signal; each pass drains what arrived, then sleeps 2 ms.
  while (!stop.requested()) {
    while (rx.poll(seen) > 0) {
    }
    const auto now = std::chrono::steady_clock::now();
    elapsed = std::chrono::duration<double>(now - start).count();
    if (now >= next_report) {
      const std::string text =
          status_text(seen, rx.counters(), prev_c, prev_data, prev_pos, elapsed, tty);
      draw_status(r, text, 5, tty, drawn);
      prev_c = rx.counters();
      prev_data = seen.data;
      prev_pos = seen.position;
      next_report += std::chrono::seconds(1);
    }
    if (o.seconds > 0.0 && elapsed >= o.seconds) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  report_totals(r, seen, rx.counters(), elapsed);
  r.say("decode --live: %llu data packets, %llu position packets in %.1f s\n",
        static_cast<unsigned long long>(seen.data), static_cast<unsigned long long>(seen.position),
        elapsed);
  if (seen.data == 0 && !o.allow_empty) {
    return r.fail(kFailed,
                  "--live: no Velodyne data packet arrived on port %u (check the sensor's "
                  "destination address and port, --iface, a firewall); --allow-empty accepts that",
                  rx.bound_data_port());
  }
  return kOk;
}

}  // namespace terrastat::cli
