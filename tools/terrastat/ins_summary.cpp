#include "tools/terrastat/ins_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hal/ins/novatel_protocol.hpp"
#include "hal/ins/pose_history.hpp"

namespace terrastat::cli {

namespace nv = terrastat::hal::novatel;

namespace {

namespace ins = terrastat::hal::ins;
constexpr double kToDeg = 180.0 / std::numbers::pi;
using ull = unsigned long long;

std::string name_of(const nv::Frame& f) {
  if (f.format == nv::FrameFormat::kAsciiLong || f.format == nv::FrameFormat::kAsciiShort) {
    return std::string(f.text.substr(0, f.text.find_first_of(",;")));
  }
  const auto known = nv::message_name(f.message_id);
  return known != "?" ? std::string(known) : "id " + std::to_string(f.message_id);
}

void note_status(InsSummary& s, const nv::Message& m) {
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

void note_pose(InsSummary& s, const terrastat::Pose& p, const terrastat::Pose* prev,
               OutputFile* csv) {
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
    csv->print("%lld,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f\n",
               static_cast<long long>(p.t_ns), p.x, p.y, p.z, p.roll, p.pitch, p.yaw, p.sigma.east,
               p.sigma.north, p.sigma.up, p.sigma.roll, p.sigma.pitch, p.sigma.yaw);
  }
}

}  // namespace

void print_ins_summary(Report& r, const InsSummary& s, const nv::FramerStats& f,
                       const ins::InsGateStats& g) {
  r.say("bytes: %llu\nframes: %llu binary, %llu ASCII\n", static_cast<ull>(f.bytes_in),
        static_cast<ull>(f.frames_binary), static_cast<ull>(f.frames_ascii));
  std::string counts = "{";
  for (const auto& [name, n] : s.counts) {
    r.say("  %-20s %d\n", name.c_str(), n);
    counts.append(counts.size() > 1 ? "," : "").append(json_quote(name));
    counts.append(":").append(std::to_string(n));
  }
  r.say(
      "crc failures: %llu\nlength errors: %llu\nascii format errors: %llu\n"
      "garbage bytes: %llu\ntext bytes (replies, NMEA): %llu\ntruncated bytes: %llu\n"
      "unknown logs skipped: %llu\nbad log bodies: %llu\n",
      static_cast<ull>(f.crc_errors), static_cast<ull>(f.length_errors),
      static_cast<ull>(f.ascii_format_errors), static_cast<ull>(f.garbage_bytes),
      static_cast<ull>(f.text_bytes), static_cast<ull>(f.truncated_bytes),
      static_cast<ull>(s.decode.unknown_message),
      static_cast<ull>(s.decode.bad_length) + static_cast<ull>(s.decode.bad_field));
  r.say(
      "poses accepted: %zu (rejected: status %llu, non-finite %llu, range %llu, "
      "no sigma %llu, time backwards %llu)\n",
      s.poses, static_cast<ull>(g.rejected_status), static_cast<ull>(g.rejected_non_finite),
      static_cast<ull>(g.rejected_out_of_range), static_cast<ull>(g.rejected_no_sigma),
      static_cast<ull>(g.rejected_time_backwards));
  r.say("duration: %.3f s\ndistance travelled (horizontal): %.2f m\n",
        terrastat::to_seconds(s.last_ns - s.first_ns), s.distance_m);
  r.say("INS status changes: %zu\n", s.status_changes.empty() ? 0 : s.status_changes.size() - 1);
  for (const auto& line : s.status_changes) {
    r.say("%s\n", line.c_str());
  }
  if (s.poses > 0) {
    const char* names[6] = {"east", "north", "up", "roll", "pitch", "yaw"};
    for (int i = 0; i < 6; ++i) {
      const double k = i < 3 ? 1.0 : kToDeg;
      r.say("sigma %-5s: %.4f .. %.4f %s\n", names[i], s.sigma[i].lo * k, s.sigma[i].hi * k,
            i < 3 ? "m" : "deg");
    }
  }
  r.field("bytes", f.bytes_in);
  r.field("frames_binary", f.frames_binary);
  r.field("frames_ascii", f.frames_ascii);
  counts.append("}");
  r.field_raw("messages", counts);
  r.field("crc_errors", f.crc_errors);
  r.field("length_errors", f.length_errors);
  r.field("ascii_format_errors", f.ascii_format_errors);
  r.field("garbage_bytes", f.garbage_bytes);
  r.field("truncated_bytes", f.truncated_bytes);
  r.field("unknown_logs", s.decode.unknown_message);
  r.field("bad_log_bodies", static_cast<std::uint64_t>(s.decode.bad_length + s.decode.bad_field));
  r.field("poses", static_cast<std::uint64_t>(s.poses));
  r.field("duration_s", terrastat::to_seconds(s.last_ns - s.first_ns));
  r.field("distance_m", s.distance_m);
}

InsSummary summarise_ins(const std::vector<std::byte>& bytes, const ins::InsGateConfig& gate_cfg,
                         OutputFile* csv, const Report& report, nv::FramerStats& framing,
                         ins::InsGateStats& gating) {
  ins::PoseHistory history({.capacity = 16, .max_gap_ns = terrastat::kNsPerS});
  ins::InsGate gate(gate_cfg, history);
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  InsSummary s;
  terrastat::Pose prev;
  Progress progress(report, "ins", bytes.size());
  std::span<const std::byte> rest(bytes);
  while (!rest.empty()) {
    rest = rest.subspan(framer.write(rest));
    progress.update(bytes.size() - rest.size());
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
  framing = framer.stats();
  gating = gate.stats();
  return s;
}

}  // namespace terrastat::cli
