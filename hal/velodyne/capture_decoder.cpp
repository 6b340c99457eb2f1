#include "hal/velodyne/capture_decoder.hpp"

#include <algorithm>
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
  if (!s.first_fix)
    s.first_fix = rmc;
  reference = rmc->utc_ns;
  s.gps_time = true;
}

bool setup(const CaptureOptions& o, Model detected, PacketDecoder& dec, CaptureSummary& s,
           std::string* error) {
  s.model = o.model.value_or(detected);
  s.model_overridden = o.model.has_value();
  if (s.model == Model::kUnknown) {
    *error = "unknown sensor model (factory byte); give --model";
    return false;
  }
  std::optional<Calibration> cal = o.calibration_path.empty()
                                       ? default_calibration(s.model)
                                       : load_calibration_file(o.calibration_path, error);
  if (!cal) {
    if (o.calibration_path.empty())
      *error = "no built-in calibration for this model; give --calibration";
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

}  // namespace

bool decode_capture(const std::string& path, const CaptureOptions& options,
                    const PointsCallback& on_points, CaptureSummary* summary, std::string* error) {
  PcapReader reader;
  if (!reader.open(path, error))
    return false;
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
    if (!ready) {
      if (!setup(options, detect_model(d.payload), dec, s, error))
        return false;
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
    if (!r.accepted)
      continue;
    s.return_mode = dec.return_mode();
    s.scans += r.has_boundary ? 1U : 0U;
    for (std::size_t i = 0; i < r.count; ++i) {
      s.first_point_ns =
          s.points == 0 && i == 0 ? buf[i].t_ns : std::min(s.first_point_ns, buf[i].t_ns);
      s.last_point_ns = std::max(s.last_point_ns, buf[i].t_ns);
    }
    s.points += r.count;
    if (on_points)
      on_points({buf.data(), r.count}, r.has_boundary, r.boundary);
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
