// terrastat ins FILE: summarise a NovAtel byte stream (what the serial port delivered: a
// raw capture, a *.gps terminal log, a *_stream.bin) and optionally export the trajectory
// the INS gate accepted, in the ENU map frame, as CSV.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hal/ins/ins_gate.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/serial/serial_port.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/ins_summary.hpp"
#include "tools/terrastat/live_can_ins.hpp"
#include "tools/terrastat/live_ins.hpp"
#include "tools/terrastat/novatel_capture.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace ins = terrastat::hal::ins;
namespace nv = terrastat::hal::novatel;

namespace cli = terrastat::cli;

constexpr std::uint64_t kMaxLogBytes = 1024 * cli::kMiB;
constexpr std::uint64_t kDefaultDeviceBytes = 64 * cli::kMiB;

constexpr const char* kHelp =
    "usage: terrastat ins FILE [--csv OUT.csv] [--good-status LIST] [--max-bad-percent P]\n"
    "       [--device [--max-bytes N]] [--allow-empty] [--json] [--quiet]\n"
    "  Frames and decodes a NovAtel byte stream (binary and ASCII logs) and reports message\n"
    "  counts, framing/CRC errors, duration, horizontal distance travelled, INS status\n"
    "  changes and sigma ranges of the poses the INS gate accepted.\n"
    "  --csv OUT.csv       write the accepted trajectory (ENU map frame, SI units); written\n"
    "                      to a temporary file and renamed when complete\n"
    "  --good-status L     INS status values accepted, comma separated (default 3)\n"
    "  --max-bad-percent P fail when more than P %% of the candidate frames fail their CRC or\n"
    "                      length check (default 1)\n"
    "  --device            FILE may be a character device or FIFO (read up to --max-bytes,\n"
    "                      default 64 MiB); otherwise only regular files are read\n"
    "  --allow-empty       succeed even when no frame (or, with --csv, no pose) was found\n"
    "  FILE may also be a packet capture (pcap, pcapng, either gzip-compressed) of the\n"
    "  receiver's Ethernet output: the TCP payload from --port (default 3001, ICOM1) in\n"
    "  sequence order, or UDP payload to or from it, is read as the stream.\n"
    "       terrastat ins --serial DEV [--baud N] [--seconds N] [--allow-empty] [--json]\n"
    "  watches a receiver on a serial port (bench bring-up): once a second the bytes and\n"
    "  frames per second, the logs seen, framing drops, the GPS time and time status and\n"
    "  the last INS fix; redrawn in place on a terminal, one line a second otherwise.\n"
    "  --baud N (default 115200), until Ctrl-C or --seconds N; fails when no frame arrived.\n"
    "       terrastat ins --can IF [--seconds N] [--allow-empty] [--json]\n"
    "  watches an INS on a SocketCAN interface (NovAtel INSPVACMP/INSPVASDCMP or NMEA 2000\n"
    "  127257 + 129025/129029, fast packets reassembled as terrastatd does): once a second\n"
    "  the frames per second by PGN, INS solutions, error frames and drops by cause, the GPS\n"
    "  time and latency, the last fix and its sigmas; fails when IF does not exist or is\n"
    "  not CAN, or no solution arrived.\n"
    "  Exit 0 success, 1 bad input or failed write, 2 usage error.\n";

using ull = unsigned long long;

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

// Exit status from what was decoded: nothing at all, or mostly damaged frames, is a failure.
int judge(cli::Report& r, const cli::Args& a, const std::string& path, const cli::InsSummary& s,
          const nv::FramerStats& f, double max_bad_percent, bool want_poses) {
  const std::uint64_t good = f.frames_binary + f.frames_ascii;
  const std::uint64_t bad = f.crc_errors + f.length_errors + f.ascii_format_errors;
  const bool allow_empty = a.flag("--allow-empty");
  if (good == 0 && !allow_empty) {
    return r.fail(cli::kFailed,
                  "%s: no NovAtel frame found (%llu bytes, %llu failed frames); not a NovAtel "
                  "log? (--allow-empty accepts that)",
                  path.c_str(), static_cast<ull>(f.bytes_in), static_cast<ull>(bad));
  }
  const double bad_percent =
      good + bad == 0 ? 0.0 : 100.0 * static_cast<double>(bad) / static_cast<double>(good + bad);
  if (bad_percent > max_bad_percent) {
    return r.fail(cli::kFailed,
                  "%s: %.1f %% of the frames failed their CRC or length check (%llu of %llu), "
                  "more than --max-bad-percent %g",
                  path.c_str(), bad_percent, static_cast<ull>(bad),
                  static_cast<ull>(good) + static_cast<ull>(bad), max_bad_percent);
  }
  if (want_poses && s.poses == 0 && !allow_empty) {
    return r.fail(cli::kFailed,
                  "%s: no pose passed the INS gate, the --csv trajectory would be empty "
                  "(--allow-empty accepts that)",
                  path.c_str());
  }
  return cli::kOk;
}

struct Options {
  ins::InsGateConfig gate;
  double max_bad_percent = 1.0;
  bool device = false;
  std::uint64_t max_bytes = kMaxLogBytes;
  std::uint16_t port = 3001;  // a capture's receiver port (NovAtel ICOM1)
};

// The options, or a usage error recorded in `a`.
Options parse_options(cli::Args& a) {
  Options o;
  if (const auto list = a.value("--good-status");
      a.ok() && list && !parse_status_list(*list, o.gate.good_status_mask)) {
    a.error("option --good-status expects status numbers 0..31, comma separated, got '" + *list +
            "'");
  }
  o.max_bad_percent = a.number_in("--max-bad-percent", 1.0, 0.0, 100.0);
  o.port = static_cast<std::uint16_t>(a.integer_in("--port", 3001, 1, 65535));
  o.device = a.flag("--device");
  o.max_bytes = static_cast<std::uint64_t>(a.integer_in(
      "--max-bytes", static_cast<long long>(o.device ? kDefaultDeviceBytes : kMaxLogBytes), 1,
      static_cast<long long>(kMaxLogBytes)));
  if (a.ok() && a.value("--max-bytes") && !o.device) {
    a.error("option --max-bytes applies to --device only");
  }
  if (a.ok() && a.positional().size() != 1) {
    a.error("needs exactly one FILE, got " + std::to_string(a.positional().size()) + " arguments");
  }
  return o;
}

// Reads the input (bounded); a packet capture (pcap, pcapng, gzip-compressed or not) is
// replaced by the receiver's byte stream in it. kOk or the reported exit status.
int read_stream(cli::Report& r, const std::string& path, const Options& o,
                std::vector<std::byte>& bytes, bool& truncated) {
  if (auto err = cli::read_input(path, o.max_bytes, o.device, bytes, &truncated); !err.empty()) {
    return r.fail(cli::kFailed, "%s", err.c_str());
  }
  if (cli::looks_like_pcap(bytes) || cli::looks_like_gzip(bytes)) {
    cli::CaptureStream cap;
    if (auto err = cli::capture_payload(std::move(bytes), o.port, kMaxLogBytes, cap);
        !err.empty()) {
      return r.fail(cli::kFailed, "%s: %s", path.c_str(), err.c_str());
    }
    r.say(
        "capture: %llu records, %llu with payload to or from port %u, %llu bytes (%llu "
        "retransmitted dropped, %llu gaps)\n",
        static_cast<ull>(cap.packets), static_cast<ull>(cap.payload_packets), o.port,
        static_cast<ull>(cap.bytes.size()), static_cast<ull>(cap.retransmitted_bytes),
        static_cast<ull>(cap.gaps));
    if (cap.bytes.empty()) {
      return r.fail(cli::kFailed,
                    "%s is a packet capture with no TCP or UDP payload to or from port %u (the "
                    "receiver's port: --port)",
                    path.c_str(), o.port);
    }
    r.field("capture_records", cap.packets);
    r.field("capture_gaps", cap.gaps);
    bytes = std::move(cap.bytes);
  }
  if (truncated) {
    r.warn("%s: stopped after %llu bytes (--max-bytes)", path.c_str(),
           static_cast<ull>(bytes.size()));
  }
  return cli::kOk;
}

int run(cli::Args& a, cli::Report& r) {
  const Options o = parse_options(a);
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  const std::string& path = a.positional()[0];
  std::vector<std::byte> bytes;
  bool truncated = false;
  if (const int rc = read_stream(r, path, o, bytes, truncated); rc != cli::kOk) {
    return rc;
  }
  std::unique_ptr<cli::OutputFile> csv;
  if (const auto out = a.value("--csv")) {
    csv = std::make_unique<cli::OutputFile>(*out);
    if (!csv->ok()) {
      return r.fail(cli::kFailed, "--csv: %s", csv->error().c_str());
    }
    csv->print(
        "t_gps_ns,x_east_m,y_north_m,z_up_m,roll_rad,pitch_rad,yaw_rad,sigma_east_m,"
        "sigma_north_m,sigma_up_m,sigma_roll_rad,sigma_pitch_rad,sigma_yaw_rad\n");
  }
  nv::FramerStats framing;
  ins::InsGateStats gating;
  const cli::InsSummary s = cli::summarise_ins(bytes, o.gate, csv.get(), r, framing, gating);
  cli::print_ins_summary(r, s, framing, gating);
  r.field("input_truncated", truncated);
  if (const int rc = judge(r, a, path, s, framing, o.max_bad_percent, csv != nullptr);
      rc != cli::kOk) {
    return rc;
  }
  if (csv) {
    if (auto err = csv->commit(); !err.empty()) {
      return r.fail(cli::kFailed, "%s", err.c_str());
    }
    r.say("wrote %s\n", csv->path().c_str());
  }
  return cli::kOk;
}

int run_serial(cli::Args& a, cli::Report& r) {
  cli::LiveInsOptions o;
  o.device = *a.value("--serial");
  o.baud = static_cast<std::uint32_t>(a.integer_in("--baud", 115200, 1, 4000000));
  o.seconds = a.number_in("--seconds", 0.0, 0.0, 1e7);
  o.allow_empty = a.flag("--allow-empty");
  if (a.ok() && !terrastat::hal::serial::baud_supported(o.baud)) {
    a.error("option --baud: " + std::to_string(o.baud) +
            " is not a rate this system's termios "
            "supports (e.g. 9600, 115200, 230400, 460800, 921600)");
  }
  for (const char* file_only :
       {"--csv", "--good-status", "--max-bad-percent", "--max-bytes", "--port"}) {
    if (a.ok() && a.value(file_only)) {
      a.error(std::string("option ") + file_only + " applies to a FILE, not --serial");
    }
  }
  if (a.ok() && (!a.positional().empty() || a.flag("--device"))) {
    a.error("--serial takes no FILE and no --device");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  return cli::run_live_ins(o, r);
}

int run_can(cli::Args& a, cli::Report& r) {
  cli::LiveCanInsOptions o;
  o.interface = *a.value("--can");
  o.seconds = a.number_in("--seconds", 0.0, 0.0, 1e7);
  o.allow_empty = a.flag("--allow-empty");
  for (const char* other : {"--csv", "--good-status", "--max-bad-percent", "--max-bytes", "--port",
                            "--serial", "--baud"}) {
    if (a.ok() && a.value(other)) {
      a.error(std::string("option ") + other + " does not apply to --can");
    }
  }
  if (a.ok() && (!a.positional().empty() || a.flag("--device"))) {
    a.error("--can takes no FILE and no --device");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  return cli::run_live_can_ins(o, r);
}

int run_ins(std::span<const std::string_view> args) {
  cli::Args a(args,
              {"--csv", "--good-status", "--max-bad-percent", "--max-bytes", "--serial", "--baud",
               "--seconds", "--port", "--can"},
              {"--device", "--allow-empty"});
  cli::Report r("ins", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  if (a.value("--can")) {
    return r.finish(run_can(a, r));
  }
  if (a.value("--serial")) {
    return r.finish(run_serial(a, r));
  }
  for (const char* live_only : {"--baud", "--seconds"}) {
    if (a.ok() && a.value(live_only)) {
      a.error(std::string("option ") + live_only + " applies to --serial or --can only");
    }
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(ins, "summarise a NovAtel INS log, export its trajectory", run_ins)
