// terrastat ins FILE: summarise a NovAtel byte stream (what the serial port delivered: a
// raw capture, a *.gps terminal log, a *_stream.bin) and optionally export the trajectory
// the INS gate accepted, in the ENU map frame, as CSV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "hal/ins/ins_gate.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/novatel_protocol.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"

namespace {

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;
constexpr double kToDeg = 180.0 / std::numbers::pi;

constexpr const char* kHelp =
    "usage: terrastat ins FILE [--csv OUT.csv] [--good-status LIST]\n"
    "  Frames and decodes a NovAtel byte stream (binary and ASCII logs) and reports message\n"
    "  counts, framing/CRC errors, duration, horizontal distance travelled, INS status\n"
    "  changes and sigma ranges of the poses the INS gate accepted.\n"
    "  --csv OUT.csv      write the accepted trajectory (ENU map frame, SI units)\n"
    "  --good-status L    INS status values accepted, comma separated (default 3)\n";

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

struct Summary {
  std::map<std::string, int> counts;
  nv::DecodeStats decode;
  std::vector<std::string> status_changes;
  bool have_status = false;
  std::uint32_t status = 0;
  std::size_t poses = 0;
  double distance_m = 0.0;
  terrastat::TimeNs first_ns = 0;
  terrastat::TimeNs last_ns = 0;
  Range sigma[6];
};

std::string name_of(const nv::Frame& f) {
  if (f.format == nv::FrameFormat::kAsciiLong || f.format == nv::FrameFormat::kAsciiShort) {
    return std::string(f.text.substr(0, f.text.find_first_of(",;")));
  }
  const auto known = nv::message_name(f.message_id);
  return known != "?" ? std::string(known) : "id " + std::to_string(f.message_id);
}

void note_status(Summary& s, const nv::Message& m) {
  const auto* pva = std::get_if<nv::InsPva>(&m.body);
  if (pva == nullptr || (s.have_status && pva->ins_status == s.status)) {
    return;
  }
  char line[160];
  std::snprintf(line, sizeof line, "  week %u %.3f s: %s -> %s", m.header.week,
                static_cast<double>(m.header.ms_of_week) * 1e-3,
                s.have_status ? std::string(nv::ins_status_name(s.status)).c_str() : "(start)",
                std::string(nv::ins_status_name(pva->ins_status)).c_str());
  s.status_changes.emplace_back(line);
  s.have_status = true;
  s.status = pva->ins_status;
}

void note_pose(Summary& s, const terrastat::Pose& p, const terrastat::Pose* prev, std::FILE* csv) {
  if (prev != nullptr) {
    s.distance_m += std::hypot(p.x - prev->x, p.y - prev->y);
  } else {
    s.first_ns = p.t_ns;
  }
  s.last_ns = p.t_ns;
  ++s.poses;
  const double sig[6] = {p.sigma.east, p.sigma.north, p.sigma.up,
                         p.sigma.roll, p.sigma.pitch, p.sigma.yaw};
  for (int i = 0; i < 6; ++i) {
    s.sigma[i].add(sig[i]);
  }
  if (csv != nullptr) {
    std::fprintf(csv, "%lld,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f\n",
                 static_cast<long long>(p.t_ns), p.x, p.y, p.z, p.roll, p.pitch, p.yaw,
                 p.sigma.east, p.sigma.north, p.sigma.up, p.sigma.roll, p.sigma.pitch, p.sigma.yaw);
  }
}

void print_summary(const Summary& s, const nv::FramerStats& f, const ins::InsGateStats& g) {
  std::printf("bytes: %llu\nframes: %llu binary, %llu ASCII\n",
              static_cast<unsigned long long>(f.bytes_in),
              static_cast<unsigned long long>(f.frames_binary),
              static_cast<unsigned long long>(f.frames_ascii));
  for (const auto& [name, n] : s.counts) {
    std::printf("  %-20s %d\n", name.c_str(), n);
  }
  std::printf(
      "crc failures: %llu\nlength errors: %llu\nascii format errors: %llu\n"
      "garbage bytes: %llu\ntext bytes (replies, NMEA): %llu\ntruncated bytes: %llu\n"
      "unknown logs skipped: %llu\nbad log bodies: %llu\n",
      static_cast<unsigned long long>(f.crc_errors),
      static_cast<unsigned long long>(f.length_errors),
      static_cast<unsigned long long>(f.ascii_format_errors),
      static_cast<unsigned long long>(f.garbage_bytes),
      static_cast<unsigned long long>(f.text_bytes),
      static_cast<unsigned long long>(f.truncated_bytes),
      static_cast<unsigned long long>(s.decode.unknown_message),
      static_cast<unsigned long long>(s.decode.bad_length) +
          static_cast<unsigned long long>(s.decode.bad_field));
  std::printf(
      "poses accepted: %zu (rejected: status %llu, non-finite %llu, range %llu, "
      "no sigma %llu, time backwards %llu)\n",
      s.poses, static_cast<unsigned long long>(g.rejected_status),
      static_cast<unsigned long long>(g.rejected_non_finite),
      static_cast<unsigned long long>(g.rejected_out_of_range),
      static_cast<unsigned long long>(g.rejected_no_sigma),
      static_cast<unsigned long long>(g.rejected_time_backwards));
  std::printf("duration: %.3f s\ndistance travelled (horizontal): %.2f m\n",
              terrastat::to_seconds(s.last_ns - s.first_ns), s.distance_m);
  std::printf("INS status changes: %zu\n",
              s.status_changes.empty() ? 0 : s.status_changes.size() - 1);
  for (const auto& line : s.status_changes) {
    std::printf("%s\n", line.c_str());
  }
  if (s.poses > 0) {
    const char* names[6] = {"east", "north", "up", "roll", "pitch", "yaw"};
    for (int i = 0; i < 6; ++i) {
      const double k = i < 3 ? 1.0 : kToDeg;
      std::printf("sigma %-5s: %.4f .. %.4f %s\n", names[i], s.sigma[i].lo * k, s.sigma[i].hi * k,
                  i < 3 ? "m" : "deg");
    }
  }
}

bool parse_status_list(const std::string& list, std::uint32_t& mask) {
  mask = 0;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string item = list.substr(pos, comma - pos);
    char* end = nullptr;
    const unsigned long v = std::strtoul(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v >= 32) {
      return false;
    }
    mask |= 1U << v;
    pos = comma + 1;
  }
  return true;
}

std::vector<std::byte> read_all(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(chars.size());
  std::transform(chars.begin(), chars.end(), out.begin(),
                 [](char c) { return static_cast<std::byte>(c); });
  return out;
}

int summarise(const std::vector<std::byte>& bytes, const ins::InsGateConfig& gate_cfg,
              std::FILE* csv) {
  ins::PoseHistory history({.capacity = 16, .max_gap_ns = terrastat::kNsPerS});
  ins::InsGate gate(gate_cfg, history);
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  Summary s;
  terrastat::Pose prev;
  std::span<const std::byte> rest(bytes);
  while (!rest.empty()) {
    rest = rest.subspan(framer.write(rest));
    while (framer.next(frame)) {
      ++s.counts[name_of(frame)];
      const auto r = nv::decode(frame, msg);
      s.decode.count(r);
      if (r != nv::DecodeResult::kOk) {
        continue;
      }
      note_status(s, msg);
      if (gate.on_message(msg) == ins::GateResult::kAccepted) {
        note_pose(s, history.newest(), s.poses > 0 ? &prev : nullptr, csv);
        prev = history.newest();
      }
    }
  }
  framer.finish();
  print_summary(s, framer.stats(), gate.stats());
  return 0;
}

int run_ins(std::span<const std::string_view> args) {
  terrastat::cli::Args a(args, {"--csv", "--good-status"}, {"--help"});
  if (a.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!a.ok() || a.positional().size() != 1) {
    std::fprintf(stderr, "terrastat ins: %s\n%s", a.ok() ? "need one FILE" : a.error().c_str(),
                 kHelp);
    return 2;
  }
  ins::InsGateConfig cfg;
  if (const auto list = a.value("--good-status");
      list && !parse_status_list(*list, cfg.good_status_mask)) {
    std::fprintf(stderr, "terrastat ins: bad --good-status '%s'\n", list->c_str());
    return 2;
  }
  bool ok = false;
  const auto bytes = read_all(a.positional()[0], ok);
  if (!ok) {
    std::fprintf(stderr, "terrastat ins: cannot read %s\n", a.positional()[0].c_str());
    return 1;
  }
  std::FILE* csv = nullptr;
  if (const auto path = a.value("--csv")) {
    csv = std::fopen(path->c_str(), "w");
    if (csv == nullptr) {
      std::fprintf(stderr, "terrastat ins: cannot write %s\n", path->c_str());
      return 1;
    }
    std::fputs(
        "t_gps_ns,x_east_m,y_north_m,z_up_m,roll_rad,pitch_rad,yaw_rad,sigma_east_m,"
        "sigma_north_m,sigma_up_m,sigma_roll_rad,sigma_pitch_rad,sigma_yaw_rad\n",
        csv);
  }
  const int rc = summarise(bytes, cfg, csv);
  if (csv != nullptr) {
    std::fclose(csv);
  }
  return rc;
}

}  // namespace

TERRASTAT_COMMAND(ins, "summarise a NovAtel INS log, export its trajectory", run_ins)
