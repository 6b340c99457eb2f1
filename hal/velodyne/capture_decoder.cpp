#include "hal/velodyne/capture_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/common/top_of_hour.hpp"

namespace terrastat::hal::velodyne {
namespace {

void note_position(std::span<const std::uint8_t> payload, CaptureSummary& s, TimeNs& reference) {
  ++s.position_packets;
  PositionError pe{};
  const auto pos = parse_position_packet(payload, &pe);
  if (!pos) {
    ++s.position_errors;
    return;
  }
  ++s.pps[static_cast<std::size_t>(pos->pps)];
  if (pos->nmea_length == 0) {
    ++s.nmea_empty;
    return;
  }
  NmeaError ne{};
  const auto rmc = parse_gprmc(pos->sentence(), &ne);
  if (!rmc) {
    ++s.nmea_errors;
    return;
  }
  if (!rmc->valid) {
    ++s.gprmc_invalid;
    return;
  }
  ++s.gprmc_valid;
  if (!s.first_fix) {
    s.first_fix = rmc;
  }
  reference = rmc->utc_ns;
  s.gps_time = true;
}

// Packets a model sends per second in a return mode: dual return fills two blocks per
// firing, so twice the single-return rate.
double expected_interval_us(Model m, ReturnMode mode) {
  const double rate =
      model_info(m).nominal_packet_rate_hz * (mode == ReturnMode::kDual ? 2.0 : 1.0);
  return 1e6 / rate;
}

constexpr std::size_t kTimingPackets = 64;
constexpr double kTimingTolerance = 0.10;  // packet timing is crystal-locked: 10 % is ample

// Median interval between consecutive data packets' top-of-hour stamps at the start of the
// capture (a lost packet makes one interval a multiple; the median ignores a few), and the
// return mode byte. Reads the capture a second time, only its first packets.
ModelCheck measure_timing(const std::string& path, Model model) {
  ModelCheck c;
  PcapReader reader;
  std::string ignored;
  if (!reader.open(path, &ignored) || model == Model::kUnknown || model == Model::kHdl64e) {
    return c;  // HDL-64E timing depends on its configured block layout: not checked
  }
  std::vector<double> gaps;
  std::optional<std::uint32_t> last;
  ReturnMode mode = ReturnMode::kUnknown;
  UdpDatagram d;
  while (gaps.size() < kTimingPackets && reader.next(d)) {
    if (d.dst_port != kDataPort || d.payload.size() != kDataPacketSize) {
      continue;
    }
    const std::uint32_t t = data_packet_toh_us(d.payload);
    if (mode == ReturnMode::kUnknown) {
      mode = return_mode_from_byte(d.payload[kReturnModeOffset]);
    }
    if (last && t > *last) {
      gaps.push_back(static_cast<double>(t - *last));
    }
    last = t;
  }
  if (gaps.size() < 8) {
    return c;
  }
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2),
                   gaps.end());
  c.checked = true;
  c.interval_us = gaps[gaps.size() / 2];
  c.expected_us = expected_interval_us(model, mode);
  c.fits = std::abs(c.interval_us / c.expected_us - 1.0) <= kTimingTolerance;
  for (const Model m : {Model::kVlp16, Model::kVlp16HiRes, Model::kVlp32c, Model::kHdl32e}) {
    if (std::abs(c.interval_us / expected_interval_us(m, mode) - 1.0) <= kTimingTolerance) {
      c.candidates += (c.candidates.empty() ? "" : ", ") + std::string(model_info(m).name);
    }
  }
  return c;
}

std::string mismatch_message(const CaptureSummary& s) {
  const ModelCheck& c = s.model_check;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the data do not fit %.*s (%s): its packets come every %.0f us, %.*s sends one "
                "every %.0f us; the timing fits %s. Give --model (or accept the mismatch "
                "explicitly)",
                static_cast<int>(model_info(s.model).name.size()), model_info(s.model).name.data(),
                s.model_overridden ? "--model" : "factory byte", c.interval_us,
                static_cast<int>(model_info(s.model).name.size()), model_info(s.model).name.data(),
                c.expected_us, c.candidates.empty() ? "no supported model" : c.candidates.c_str());
  return buf;
}

bool setup(const CaptureOptions& o, Model detected, PacketDecoder& dec, CaptureSummary& s,
           std::string* error) {
  s.model = o.model.value_or(detected);
  s.model_overridden = o.model.has_value();
  if (s.model == Model::kUnknown) {
    *error = "unknown or unsupported sensor model (factory byte); give --model";
    return false;
  }
  std::optional<Calibration> cal = o.calibration_path.empty()
                                       ? default_calibration(s.model)
                                       : load_calibration_file(o.calibration_path, error);
  if (!cal) {
    if (o.calibration_path.empty()) {
      *error = "no built-in calibration for this model; give --calibration";
    }
    return false;
  }
  DecoderConfig cfg;
  cfg.model = s.model;
  cfg.override_product_id = s.model_overridden;
  cfg.min_range_m = o.min_range_m;
  cfg.max_range_m = o.max_range_m;
  if (!dec.init(cfg, *cal)) {
    *error = "calibration does not fit the model (laser count or values)";
    return false;
  }
  return true;
}

bool check_model(const std::string& path, const CaptureOptions& o, CaptureSummary& s,
                 std::string* error) {
  s.model_check = measure_timing(path, s.model);
  if (s.model_check.fits || o.accept_model_mismatch) {
    return true;
  }
  *error = mismatch_message(s);
  return false;
}

// One accepted packet's points into the summary: scans, points, first and last point time.
void record_points(const DecodeResult& r, const std::vector<LidarPoint>& buf, CaptureSummary& s) {
  s.scans += r.has_boundary ? 1U : 0U;
  for (std::size_t i = 0; i < r.count; ++i) {
    s.first_point_ns =
        s.points == 0 && i == 0 ? buf[i].t_ns : std::min(s.first_point_ns, buf[i].t_ns);
    s.last_point_ns = std::max(s.last_point_ns, buf[i].t_ns);
  }
  s.points += r.count;
}

}  // namespace

bool decode_capture(const std::string& path, const CaptureOptions& options,
                    const PointsCallback& on_points, CaptureSummary* summary, std::string* error) {
  PcapReader reader;
  if (!reader.open(path, error)) {
    return false;
  }
  CaptureSummary& s = *summary;
  s = {};
  PacketDecoder dec;
  bool ready = false;
  TimeNs reference = 0;
  std::vector<LidarPoint> buf(PacketDecoder::max_points_per_packet());
  UdpDatagram d;
  while (reader.next(d)) {
    if (d.dst_port == kPositionPort) {
      note_position(d.payload, s, reference);
      continue;
    }
    if (d.dst_port != kDataPort) {
      ++s.other_datagrams;
      continue;
    }
    ++s.data_packets;
    if (d.payload.size() != kDataPacketSize) {
      ++s.wrong_size_datagrams;  // the decoder would count it too; no model from it
      continue;
    }
    if (!ready) {
      if (!setup(options, detect_model(d.payload), dec, s, error) ||
          !check_model(path, options, s, error)) {
        return false;
      }
      ready = true;
      s.scans = 1;
    }
    const TimeNs ref = s.gps_time ? reference : d.capture_time_ns;
    // Both references are UTC (GPRMC, the capture's realtime stamps): no leap seconds.
    const auto t = resolve_top_of_hour(data_packet_toh_us(d.payload), ref, 0);
    if (!t) {
      ++s.bad_stamps;
      continue;
    }
    const DecodeResult r = dec.decode(d.payload, *t, buf);
    if (!r.accepted) {
      continue;
    }
    s.return_mode = dec.return_mode();
    record_points(r, buf, s);
    if (on_points) {
      on_points({buf.data(), r.count}, r.has_boundary, r.boundary);
    }
  }
  s.decoder = dec.counters();
  s.pcap = reader.counters();
  if (!reader.error().empty()) {
    *error = reader.error();
    return false;
  }
  return true;
}

}  // namespace terrastat::hal::velodyne
