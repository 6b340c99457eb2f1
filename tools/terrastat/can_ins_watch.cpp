#include "tools/terrastat/can_ins_watch.hpp"

#include <cstdio>

#include "hal/ins/n2k_fast_packet.hpp"
#include "hal/ins/novatel_protocol.hpp"

namespace terrastat::cli {

void CanInsWatch::frame(const hal::CanFrame& f, TimeNs t_rx_gps_ns) {
  ++totals_.frames;
  if (f.extended) {
    ++pgns_[hal::n2k::parse_j1939_id(f.id).pgn];
  } else {
    ++totals_.standard;  // the decoder counts these among its ignored PGNs too
  }
  hal::ins::InsSample s;
  if (decoder_.push(f, t_rx_gps_ns, s)) {
    ++totals_.samples;
    last_ = s;
    latency_ns_ = t_rx_gps_ns - s.t_gps_ns;
  }
}

std::uint64_t CanInsWatch::drops() const noexcept {
  const hal::n2k::FastPacketStats& fp = decoder_.fast_packet_stats();
  const hal::ins::InsCanStats& d = decoder_.stats();
  return fp.bad_frame + fp.orphan + fp.sequence_errors + fp.restarted + fp.stale + fp.no_slot +
         d.bad_payload + d.waiting_for_week + d.unpaired;
}

namespace {

// Which INS output the PGNs of this interval are (the decoder's defaults: NovAtel's CMP
// logs on 130816/130817, the standard NMEA 2000 attitude and position PGNs).
std::string source_of(const std::map<std::uint32_t, std::uint64_t>& pgns) {
  const hal::ins::InsCanConfig c;
  std::string s;
  if (pgns.contains(c.inspvacmp_pgn) || pgns.contains(c.inspvasdcmp_pgn)) {
    s = "NovAtel INSPVACMP/INSPVASDCMP";
  }
  if (pgns.contains(127257) || pgns.contains(129025) || pgns.contains(129029)) {
    s += std::string(s.empty() ? "" : " + ") + "NMEA 2000 127257/129025/129029";
  }
  return s.empty() ? "no INS PGN" : s;
}

}  // namespace

std::string CanInsWatch::status(const std::string& label, double elapsed_s, bool block) {
  const char* sep = block ? "\n  " : "; ";
  std::string pgns;
  for (const auto& [pgn, n] : pgns_) {
    pgns += (pgns.empty() ? "PGN " : ", ") + std::to_string(pgn) + " " + std::to_string(n);
  }
  const hal::n2k::FastPacketStats& fp = decoder_.fast_packet_stats();
  const hal::ins::InsCanStats& d = decoder_.stats();
  std::string time = "no INS solution decoded";
  std::string fix = "none";
  std::string sigma = "none";
  if (last_) {
    const TimeNs week_ns = 604800 * kNsPerS;
    const auto week = static_cast<long long>(last_->t_gps_ns / week_ns);
    const double sow = static_cast<double>(last_->t_gps_ns % week_ns) * 1e-9;
    char b[200];
    std::snprintf(b, sizeof b, "GPS week %lld, %.3f s; received %.1f ms after it", week, sow,
                  static_cast<double>(latency_ns_.value_or(0)) * 1e-6);
    time = b;
    const auto status = hal::novatel::ins_status_name(last_->ins_status);
    std::snprintf(b, sizeof b, "%.7f, %.7f deg, %.2f m, INS %u (%.*s)", last_->latitude_deg,
                  last_->longitude_deg, last_->height_ellipsoid_m, last_->ins_status,
                  static_cast<int>(status.size()), status.data());
    fix = b;
    if (last_->has_sigma) {
      const auto& g = last_->sigma;
      std::snprintf(b, sizeof b,
                    "%.3f %.3f %.3f m (lat lon hgt), %.3f %.3f %.3f deg (roll pitch azimuth)", g[0],
                    g[1], g[2], g[6], g[7], g[8]);
      sigma = b;
    } else {
      sigma = "not sent (NMEA 2000 source: [ins] stated accuracy applies)";
    }
  }
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "%s %.0f s: %s; %llu frames/s (%s), %llu solutions/s%sdrops: %llu in this second; %llu error "
      "frames, %llu fast-packet sequence errors, %llu orphans, %llu bad frames, %llu bad "
      "payloads, %llu before the week; other traffic: %llu 11-bit frames, %llu messages of other "
      "PGNs%stime: %s%slast fix: "
      "%s%ssigma: %s",
      label.c_str(), elapsed_s, source_of(pgns_).c_str(),
      static_cast<unsigned long long>(totals_.frames - prev_.frames),
      pgns.empty() ? "none" : pgns.c_str(),
      static_cast<unsigned long long>(totals_.samples - prev_.samples), sep,
      static_cast<unsigned long long>(drops() - prev_drops_),
      static_cast<unsigned long long>(totals_.error_frames),
      static_cast<unsigned long long>(fp.sequence_errors),
      static_cast<unsigned long long>(fp.orphan), static_cast<unsigned long long>(fp.bad_frame),
      static_cast<unsigned long long>(d.bad_payload),
      static_cast<unsigned long long>(d.waiting_for_week),
      static_cast<unsigned long long>(totals_.standard),
      static_cast<unsigned long long>(d.ignored_pgn - totals_.standard), sep, time.c_str(), sep,
      fix.c_str(), sep, sigma.c_str());
  prev_ = totals_;
  prev_drops_ = drops();
  pgns_.clear();
  return buf;
}

}  // namespace terrastat::cli
