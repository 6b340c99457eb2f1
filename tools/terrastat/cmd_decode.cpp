// terrastat decode: summary of a Velodyne capture, optional point export (CSV or binary).
#include <cinttypes>
#include <cstdio>

#include "hal/velodyne/capture_decoder.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/live_lidar.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;
namespace cli = terrastat::cli;

constexpr std::uint64_t kMaxCaptureBytes = std::uint64_t{16} * 1024 * cli::kMiB;
constexpr double kMaxRangeLimitM = 500.0;  // beyond any supported sensor's reach

constexpr const char* kHelp =
    "usage: terrastat decode FILE.pcap[ng] [--model VLP-16|VLP-16-HiRes|VLP-32C|HDL-32E|HDL-64E]\n"
    "       [--calibration FILE.xml|.yaml] [--csv OUT.csv] [--bin OUT.bin]\n"
    "       [--min-range M] [--max-range M] [--accept-model-mismatch] [--allow-empty]\n"
    "       [--json] [--quiet]\n"
    "Prints model, return mode, packets, scans, points, time span and GPS status.\n"
    "--csv: scan,t_ns,x,y,z,intensity,laser,ring,kind,azimuth_rad; x, y, z in the sensor\n"
    "frame (REP-103: x forward, y left, z up); azimuth_rad as the sensor reports it,\n"
    "clockwise from forward seen from above (not REP-103's counter-clockwise yaw).\n"
    "--bin: raw 32-byte terrastat::LidarPoint records (core/common/point.hpp).\n"
    "--model overrides the factory byte (old VLP-16 firmware reports HDL-32E). The packet\n"
    "timing is checked against the model; a mismatch is refused unless\n"
    "--accept-model-mismatch. A capture without any decoded point fails unless --allow-empty.\n"
    "Outputs are written to a temporary file and renamed when complete.\n"
    "       terrastat decode --live [--iface IF] [--port 2368] [--position-port 8308]\n"
    "       [--seconds N] [--allow-empty] [--json] [--quiet]\n"
    "watches a sensor on its UDP ports (bench bring-up): once a second the data and position\n"
    "packet rates, drops by cause, the model the factory byte names, time sync (PPS, GPRMC,\n"
    "the data stamp) and the last GPS fix; redrawn in place on a terminal, one line a second\n"
    "otherwise. Until Ctrl-C or --seconds N; fails when no data packet arrived.\n"
    "Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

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

void write_points(cli::OutputFile* csv, cli::OutputFile* bin,
                  std::span<const terrastat::LidarPoint> pts, std::uint64_t scan) {
  if (csv != nullptr) {
    for (const auto& p : pts) {
      csv->print("%" PRIu64 ",%" PRId64 ",%.4f,%.4f,%.4f,%.0f,%u,%u,%u,%.6f\n", scan, p.t_ns,
                 static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z),
                 static_cast<double>(p.intensity), p.laser, p.ring, static_cast<unsigned>(p.kind),
                 static_cast<double>(p.azimuth_rad));
    }
  }
  // Binary: the 32-byte LidarPoint records as they are in memory (little-endian hosts).
  if (bin != nullptr) {
    bin->write(std::as_bytes(pts));
  }
}

std::string_view model_name(vel::Model m) { return vel::model_info(m).name; }

void print_summary(cli::Report& r, const std::string& path, const vel::CaptureSummary& s) {
  const auto& d = s.decoder;
  const auto name = model_name(s.model);
  r.say("file:          %s\n", path.c_str());
  r.say("model:         %.*s%s\n", static_cast<int>(name.size()), name.data(),
        s.model_overridden ? " (from --model)" : " (factory byte)");
  if (s.model_check.checked) {
    r.say("packet timing: every %.0f us (%.*s: %.0f us)%s\n", s.model_check.interval_us,
          static_cast<int>(name.size()), name.data(), s.model_check.expected_us,
          s.model_check.fits ? "" : "  MISMATCH (accepted)");
  }
  r.say("return mode:   %s\n", mode_name(s.return_mode));
  r.say("packets:       %" PRIu64 " data (%" PRIu64 " of the wrong size), %" PRIu64
        " position, %" PRIu64 " other\n",
        s.data_packets, s.wrong_size_datagrams, s.position_packets, s.other_datagrams);
  r.say("scans:         %" PRIu64 " (revolutions started, incl. the partial first)\n", s.scans);
  r.say("points:        %" PRIu64 "\n", s.points);
  r.say("time span:     %.6f s (%s clock)\n",
        terrastat::to_seconds(s.last_point_ns - s.first_point_ns),
        s.gps_time ? "GPRMC-referenced" : "capture-referenced");
  r.say("gps:           PPS absent/sync/locked/error %" PRIu64 "/%" PRIu64 "/%" PRIu64 "/%" PRIu64
        ", GPRMC valid %" PRIu64 " void %" PRIu64 ", empty NMEA %" PRIu64 ", bad %" PRIu64 "\n",
        s.pps[0], s.pps[1], s.pps[2], s.pps[3], s.gprmc_valid, s.gprmc_invalid, s.nmea_empty,
        s.nmea_errors + s.position_errors);
  if (s.first_fix) {
    r.say("first fix:     %.6f %.6f at %.3f s UTC\n", s.first_fix->latitude_deg,
          s.first_fix->longitude_deg, terrastat::to_seconds(s.first_fix->utc_ns));
  }
  r.say("dropped:       size %" PRIu64 ", product %" PRIu64 ", flag %" PRIu64 ", azimuth %" PRIu64
        ", rate %" PRIu64 ", range %" PRIu64 ", dual-dup %" PRIu64 ", no-return %" PRIu64 "\n",
        d.wrong_size, d.product_mismatch, d.bad_block_flag, d.azimuth_out_of_range,
        d.azimuth_rate_invalid, d.out_of_range, d.dual_duplicate, d.no_return);
  r.field("file", path);
  r.field("model", std::string(name));
  r.field("model_from_option", s.model_overridden);
  r.field("model_timing_fits", s.model_check.fits);
  r.field("return_mode", mode_name(s.return_mode));
  r.field("data_packets", s.data_packets);
  r.field("wrong_size_datagrams", s.wrong_size_datagrams);
  r.field("position_packets", s.position_packets);
  r.field("other_datagrams", s.other_datagrams);
  r.field("scans", s.scans);
  r.field("points", s.points);
  r.field("time_span_s", terrastat::to_seconds(s.last_point_ns - s.first_point_ns));
  r.field("gps_time", s.gps_time);
  r.field("gprmc_valid", s.gprmc_valid);
  r.field("dropped_azimuth", d.azimuth_out_of_range);
  r.field("dropped_range", d.out_of_range);
  r.field("dropped_flag", d.bad_block_flag);
}

// Parses the options into `o`; false after a usage error was reported.
bool read_options(cli::Args& a, vel::CaptureOptions& o, cli::Report& r) {
  o.min_range_m = a.number_in("--min-range", 0.0, 0.0, kMaxRangeLimitM);
  o.max_range_m = a.number_in("--max-range", kMaxRangeLimitM, 0.0, kMaxRangeLimitM);
  if (a.ok() && !(o.min_range_m < o.max_range_m)) {
    a.error("option --min-range must be less than --max-range");
  }
  if (const auto m = a.value("--model"); m && a.ok()) {
    o.model = vel::model_from_name(*m);
    if (!o.model) {
      a.error("option --model: unknown model '" + *m +
              "' (VLP-16, VLP-16-HiRes, VLP-32C, HDL-32E, HDL-64E)");
    }
  }
  o.calibration_path = a.value_or("--calibration", "");
  o.accept_model_mismatch = a.flag("--accept-model-mismatch");
  if (!a.ok()) {
    r.usage("%s", a.error().c_str());
    return false;
  }
  return true;
}

// Opens --csv / --bin before any decoding (an unwritable destination fails at once, an
// existing file is replaced only when the new one is complete). kOk or the exit status.
int open_outputs(const cli::Args& a, cli::Report& r, std::unique_ptr<cli::OutputFile>& csv,
                 std::unique_ptr<cli::OutputFile>& bin) {
  if (const auto p = a.value("--csv")) {
    csv = std::make_unique<cli::OutputFile>(*p);
    if (!csv->ok()) {
      return r.fail(cli::kFailed, "--csv: %s", csv->error().c_str());
    }
    csv->print("scan,t_ns,x,y,z,intensity,laser,ring,kind,azimuth_rad\n");
  }
  if (const auto p = a.value("--bin")) {
    bin = std::make_unique<cli::OutputFile>(*p);
    if (!bin->ok()) {
      return r.fail(cli::kFailed, "--bin: %s", bin->error().c_str());
    }
  }
  return cli::kOk;
}

// Inputs exist and are regular files of a sane size. kOk or the exit status.
int check_inputs(cli::Report& r, const std::string& path, const vel::CaptureOptions& o) {
  if (auto err = cli::check_input(path, kMaxCaptureBytes, false); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  if (!o.calibration_path.empty()) {
    if (auto err = cli::check_input(o.calibration_path, 16 * cli::kMiB, false); !err.empty()) {
      return r.fail(cli::kFailed, "--calibration: %s", err.c_str());
    }
  }
  return cli::kOk;
}

int run(cli::Args& a, cli::Report& r) {
  if (a.ok() && a.positional().size() != 1) {
    a.error("needs exactly one capture FILE, got " + std::to_string(a.positional().size()) +
            " arguments");
  }
  vel::CaptureOptions o;
  if (!read_options(a, o, r)) {
    return cli::kUsage;
  }
  const std::string& path = a.positional()[0];
  std::unique_ptr<cli::OutputFile> csv;
  std::unique_ptr<cli::OutputFile> bin;
  if (const int rc = check_inputs(r, path, o); rc != cli::kOk) {
    return rc;
  }
  if (const int rc = open_outputs(a, r, csv, bin); rc != cli::kOk) {
    return rc;
  }
  std::uint64_t scan = 0;
  auto on_points = [&](std::span<const terrastat::LidarPoint> pts, bool boundary, std::size_t at) {
    if (!csv && !bin) {
      return;
    }
    const std::size_t cut = boundary ? at : pts.size();
    write_points(csv.get(), bin.get(), pts.first(cut), scan);
    if (boundary) {
      write_points(csv.get(), bin.get(), pts.subspan(cut), ++scan);
    }
  };
  vel::CaptureSummary s;
  std::string error;
  bool decoded = false;
  {
    // A capture of many GiB decodes for minutes in one call: an elapsed-time line on a tty.
    const cli::Activity busy(r, "decode: decoding");
    decoded = vel::decode_capture(path, o, on_points, &s, &error);
  }
  if (!decoded) {
    return r.fail(cli::kFailed, "%s: %s", path.c_str(), error.c_str());
  }
  if (!s.model_check.fits) {
    r.warn("the packet timing does not fit %.*s; decoded as told (--accept-model-mismatch)",
           static_cast<int>(model_name(s.model).size()), model_name(s.model).data());
  }
  print_summary(r, path, s);
  if (s.points == 0 && !a.flag("--allow-empty")) {
    return r.fail(cli::kFailed,
                  "%s: no Velodyne points decoded (%" PRIu64 " data packets, %" PRIu64
                  " of the wrong size, %" PRIu64 " other datagrams); --allow-empty accepts that",
                  path.c_str(), s.data_packets, s.wrong_size_datagrams, s.other_datagrams);
  }
  for (cli::OutputFile* f : {csv.get(), bin.get()}) {
    if (f != nullptr) {
      if (auto err = f->commit(); !err.empty()) {
        return r.fail(cli::kFailed, "%s", err.c_str());
      }
      r.say("wrote %s\n", f->path().c_str());
    }
  }
  return cli::kOk;
}

int run_live(cli::Args& a, cli::Report& r) {
  cli::LiveLidarOptions o;
  o.receiver.bind_interface = a.value_or("--iface", "");
  o.receiver.data_port = static_cast<std::uint16_t>(a.integer_in("--port", 2368, 1, 65535));
  o.receiver.position_port =
      static_cast<std::uint16_t>(a.integer_in("--position-port", 8308, 1, 65535));
  o.seconds = a.number_in("--seconds", 0.0, 0.0, 1e7);
  o.allow_empty = a.flag("--allow-empty");
  for (const char* file_only :
       {"--model", "--calibration", "--csv", "--bin", "--min-range", "--max-range"}) {
    if (a.ok() && a.value(file_only)) {
      a.error(std::string("option ") + file_only + " applies to a capture file, not --live");
    }
  }
  if (a.ok() && !a.positional().empty()) {
    a.error("--live takes no FILE");
  }
  if (a.ok() && o.receiver.data_port == o.receiver.position_port) {
    a.error("option --port and --position-port must differ");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  return cli::run_live_lidar(o, r);
}

int run_decode(std::span<const std::string_view> argv) {
  cli::Args a(argv,
              {"--model", "--calibration", "--csv", "--bin", "--min-range", "--max-range",
               "--iface", "--port", "--position-port", "--seconds"},
              {"--accept-model-mismatch", "--allow-empty", "--live"});
  cli::Report r("decode", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  if (a.flag("--live")) {
    return r.finish(run_live(a, r));
  }
  for (const char* live_only : {"--iface", "--port", "--position-port", "--seconds"}) {
    if (a.ok() && a.value(live_only)) {
      a.error(std::string("option ") + live_only + " applies to --live only");
    }
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(decode, "summarise a Velodyne pcap/pcapng capture, export points", run_decode)
