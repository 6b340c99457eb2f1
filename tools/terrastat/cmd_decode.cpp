// terrastat decode: summary of a Velodyne capture, optional point export (CSV or binary).
#include <cinttypes>
#include <cstdio>
#include <memory>

#include "hal/velodyne/capture_decoder.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

const char* mode_name(vel::ReturnMode m) {
  switch (m) {
    case vel::ReturnMode::kStrongest:
      return "strongest";
    case vel::ReturnMode::kLast:
      return "last";
    case vel::ReturnMode::kDual:
      return "dual";
    default:
      return "unknown";
  }
}

void write_points(std::FILE* csv, std::FILE* bin, std::span<const terrastat::LidarPoint> pts,
                  std::uint64_t scan) {
  for (const auto& p : pts) {
    if (csv != nullptr) {
      std::fprintf(csv, "%" PRIu64 ",%" PRId64 ",%.4f,%.4f,%.4f,%.0f,%u,%u,%u,%.6f\n", scan, p.t_ns,
                   static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z),
                   static_cast<double>(p.intensity), p.laser, p.ring, static_cast<unsigned>(p.kind),
                   static_cast<double>(p.azimuth_rad));
    }
  }
  // Binary: the 32-byte LidarPoint records as they are in memory (little-endian hosts).
  if (bin != nullptr)
    std::fwrite(pts.data(), sizeof(terrastat::LidarPoint), pts.size(), bin);
}

void print_summary(const std::string& path, const vel::CaptureSummary& s) {
  const auto& d = s.decoder;
  std::printf("file:          %s\n", path.c_str());
  std::printf("model:         %.*s%s\n", static_cast<int>(vel::model_info(s.model).name.size()),
              vel::model_info(s.model).name.data(),
              s.model_overridden ? " (from --model)" : " (factory byte)");
  std::printf("return mode:   %s\n", mode_name(s.return_mode));
  std::printf("packets:       %" PRIu64 " data, %" PRIu64 " position, %" PRIu64 " other\n",
              s.data_packets, s.position_packets, s.other_datagrams);
  std::printf("scans:         %" PRIu64 " (revolutions started, incl. the partial first)\n",
              s.scans);
  std::printf("points:        %" PRIu64 "\n", s.points);
  std::printf("time span:     %.6f s (%s clock)\n",
              terrastat::to_seconds(s.last_point_ns - s.first_point_ns),
              s.gps_time ? "GPRMC-referenced" : "capture-referenced");
  std::printf("gps:           PPS absent/sync/locked/error %" PRIu64 "/%" PRIu64 "/%" PRIu64
              "/%" PRIu64 ", GPRMC valid %" PRIu64 " void %" PRIu64 ", empty NMEA %" PRIu64
              ", bad %" PRIu64 "\n",
              s.pps[0], s.pps[1], s.pps[2], s.pps[3], s.gprmc_valid, s.gprmc_invalid, s.nmea_empty,
              s.nmea_errors + s.position_errors);
  if (s.first_fix) {
    std::printf("first fix:     %.6f %.6f at %.3f s UTC\n", s.first_fix->latitude_deg,
                s.first_fix->longitude_deg, terrastat::to_seconds(s.first_fix->utc_ns));
  }
  std::printf("dropped:       size %" PRIu64 ", product %" PRIu64 ", flag %" PRIu64
              ", azimuth %" PRIu64 ", rate %" PRIu64 ", range %" PRIu64 ", dual-dup %" PRIu64
              ", no-return %" PRIu64 "\n",
              d.wrong_size, d.product_mismatch, d.bad_block_flag, d.azimuth_out_of_range,
              d.azimuth_rate_invalid, d.out_of_range, d.dual_duplicate, d.no_return);
}

void usage() {
  std::puts(
      "usage: terrastat decode FILE.pcap[ng] [--model "
      "VLP-16|VLP-16-HiRes|VLP-32C|HDL-32E|HDL-64E]\n"
      "       [--calibration FILE.xml|.yaml] [--csv OUT.csv] [--bin OUT.bin]\n"
      "       [--min-range M] [--max-range M]\n"
      "Prints model, return mode, packets, scans, points, time span and GPS status.\n"
      "--csv: scan,t_ns,x,y,z,intensity,laser,ring,kind,azimuth_rad; x, y, z in the sensor\n"
      "frame (REP-103: x forward, y left, z up); azimuth_rad as the sensor reports it,\n"
      "clockwise from forward seen from above (not REP-103's counter-clockwise yaw).\n"
      "--bin: raw 32-byte terrastat::LidarPoint records (core/common/point.hpp).\n"
      "--model overrides the factory byte (old VLP-16 firmware reports HDL-32E).");
}

int run_decode(std::span<const std::string_view> argv) {
  terrastat::cli::Args a(
      argv, {"--model", "--calibration", "--csv", "--bin", "--min-range", "--max-range"},
      {"--help"});
  if (a.flag("--help") || a.positional().size() != 1) {
    usage();
    return a.flag("--help") ? 0 : 2;
  }
  vel::CaptureOptions o;
  o.min_range_m = a.number_or("--min-range", 0.0);
  o.max_range_m = a.number_or("--max-range", 500.0);
  if (const auto m = a.value("--model")) {
    o.model = vel::model_from_name(*m);
    if (!o.model) {
      std::fprintf(stderr, "decode: unknown model %s\n", m->c_str());
      return 2;
    }
  }
  o.calibration_path = a.value_or("--calibration", "");
  if (!a.ok()) {
    std::fprintf(stderr, "decode: %s\n", a.error().c_str());
    return 2;
  }
  File csv;
  File bin;
  if (const auto p = a.value("--csv"))
    csv.reset(std::fopen(p->c_str(), "w"));
  if (const auto p = a.value("--bin"))
    bin.reset(std::fopen(p->c_str(), "wb"));
  if ((a.value("--csv") && !csv) || (a.value("--bin") && !bin)) {
    std::fprintf(stderr, "decode: cannot open output file\n");
    return 1;
  }
  if (csv)
    std::fputs("scan,t_ns,x,y,z,intensity,laser,ring,kind,azimuth_rad\n", csv.get());
  std::uint64_t scan = 0;
  auto on_points = [&](std::span<const terrastat::LidarPoint> pts, bool boundary, std::size_t at) {
    if (!csv && !bin)
      return;
    const std::size_t cut = boundary ? at : pts.size();
    write_points(csv.get(), bin.get(), pts.first(cut), scan);
    if (boundary)
      write_points(csv.get(), bin.get(), pts.subspan(cut), ++scan);
  };
  vel::CaptureSummary s;
  std::string error;
  if (!vel::decode_capture(a.positional()[0], o, on_points, &s, &error)) {
    std::fprintf(stderr, "decode: %s\n", error.c_str());
    return 1;
  }
  print_summary(a.positional()[0], s);
  return 0;
}

}  // namespace

TERRASTAT_COMMAND(decode, "summarise a Velodyne pcap/pcapng capture, export points", run_decode)
