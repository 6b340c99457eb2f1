// terrastat can-record: the CAN bus recorded as a candump -L log (can_recorder.hpp), for a
// machine without can-utils (the arm64 bench guest, the ECU). The log reads back with
// `terrastat can-decode`. Stops on SIGTERM or SIGINT with every queued frame written (exit 0).
#include <fcntl.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "tools/terrastat/args.hpp"
#include "tools/terrastat/can_recorder.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cli = terrastat::cli;
namespace hal = terrastat::hal;

int usage(bool help) {
  std::fprintf(
      help ? stdout : stderr,
      "usage: terrastat can-record IFACE [--out FILE] [--rcvbuf BYTES] [--count N]\n"
      "Records every frame on the SocketCAN interface IFACE as candump -L lines, stamped\n"
      "with the kernel's receive time (SO_TIMESTAMPNS, CLOCK_REALTIME, microseconds), into\n"
      "FILE (created; an existing file is refused) or standard output. Each batch of\n"
      "frames is written as soon as it is read, whole lines only. Ends on SIGTERM or SIGINT\n"
      "(exit 0, queued frames written) or after N frames. --rcvbuf: the socket's receive\n"
      "queue in bytes (default 2000000, as candump -r; as root past net.core.rmem_max).\n"
      "The counts (frames, drops the kernel reported, link-down reads, read errors, error\n"
      "frames) go to standard error at the end.\n");
  return help ? cli::kOk : cli::kUsage;
}

// SIGTERM and SIGINT as a descriptor the recorder polls: blocked from before the socket
// opens, so a stop sent at any moment is taken, never the default action mid-write.
int stop_descriptor() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  if (sigprocmask(SIG_BLOCK, &set, nullptr) != 0) {
    return -1;
  }
  return signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
}

void print_counts(const cli::CanRecorder& r, const char* ifname, cli::RecordEnd end) {
  const cli::CanRecordCounters& c = r.counters();
  std::fprintf(
      stderr,
      "can-record: %s: %s; %llu frames (%llu bytes), dropped %u, link down %llu, "
      "read errors %llu, error frames %llu, malformed %llu, unstamped %llu\n",
      ifname, cli::to_string(end), static_cast<unsigned long long>(c.frames),
      static_cast<unsigned long long>(c.bytes), c.dropped,
      static_cast<unsigned long long>(c.link_down), static_cast<unsigned long long>(c.read_errors),
      static_cast<unsigned long long>(c.error_frames), static_cast<unsigned long long>(c.malformed),
      static_cast<unsigned long long>(c.unstamped));
}

struct Setup {
  std::string ifname;
  std::string out;  // "-": standard output
  int rcvbuf = 0;
  std::uint64_t count = 0;
  bool quiet = false;
};

// After the run: the counts, the JSON fields, and the exit status by how it ended.
int conclude(const cli::CanRecorder& rec, const Setup& s, cli::RecordEnd end, bool closed,
             int close_errno, cli::Report& report) {
  if (!s.quiet) {
    print_counts(rec, s.ifname.c_str(), end);
  }
  const cli::CanRecordCounters& c = rec.counters();
  report.field("interface", s.ifname);
  report.field("frames", c.frames);
  report.field("dropped", static_cast<std::uint64_t>(c.dropped));
  report.field("link_down", c.link_down);
  report.field("read_errors", c.read_errors);
  report.field("error_frames", c.error_frames);
  if (end == cli::RecordEnd::write_failed || !closed) {
    return report.fail(cli::kFailed, "writing %s failed: %s", s.out.c_str(),
                       std::strerror(closed ? rec.last_errno() : close_errno));
  }
  if (end == cli::RecordEnd::interface_gone || end == cli::RecordEnd::read_failed) {
    return report.fail(cli::kFailed, "%s: %s (%s)", s.ifname.c_str(), cli::to_string(end),
                       std::strerror(rec.last_errno()));
  }
  return cli::kOk;
}

int record(const Setup& s, int stop_fd, cli::Report& report) {
  cli::CanRecorder rec;
  const hal::CanOpenStatus st = rec.open(s.ifname.c_str(), s.rcvbuf);
  if (st == hal::CanOpenStatus::name_too_long) {
    return report.usage("'%s' is no interface name (1 to 15 characters)", s.ifname.c_str());
  }
  if (st != hal::CanOpenStatus::ok) {
    return report.fail(cli::kFailed, "cannot open CAN interface '%s': %s (%s)", s.ifname.c_str(),
                       hal::to_string(st), std::strerror(rec.socket().last_errno()));
  }
  // Opened after the socket: a bad interface leaves no file; O_EXCL: nothing is overwritten.
  const bool to_stdout = s.out == "-";
  const int out_fd = to_stdout
                         ? STDOUT_FILENO
                         : ::open(s.out.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (out_fd < 0) {
    return report.fail(cli::kFailed, "cannot create %s: %s", s.out.c_str(), std::strerror(errno));
  }
  if (!s.quiet) {
    std::fprintf(stderr,
                 "can-record: recording %s (%s frames) into %s; receive queue %d bytes (asked "
                 "%d); stamps: kernel receive time, CLOCK_REALTIME\n",
                 s.ifname.c_str(), rec.socket().fd_enabled() ? "CAN FD and classic" : "classic",
                 to_stdout ? "standard output" : s.out.c_str(),
                 rec.socket().receive_buffer_granted(), s.rcvbuf);
  }
  const cli::RecordEnd end = rec.run(out_fd, stop_fd, s.count);
  const bool closed = to_stdout || ::close(out_fd) == 0;
  return conclude(rec, s, end, closed, errno, report);
}

int can_record_body(const cli::Args& args, cli::Report& report) {
  cli::Args a = args;
  if (a.flag("--help")) {
    return usage(true);
  }
  Setup s;
  s.rcvbuf = static_cast<int>(a.integer_in("--rcvbuf", 2'000'000, 0, 1LL << 30));
  s.count = static_cast<std::uint64_t>(a.integer_in("--count", 0, 0, 1LL << 40));
  s.quiet = a.quiet();
  if (!a.ok()) {
    return report.usage("%s", a.error().c_str());
  }
  if (a.positional().size() != 1) {
    return usage(false);
  }
  s.ifname = a.positional()[0];
  s.out = a.value_or("--out", "-");
  if (a.json() && s.out == "-") {
    return report.usage("--json needs --out FILE (standard output carries the log)");
  }
  const int stop_fd = stop_descriptor();
  if (stop_fd < 0) {
    return report.fail(cli::kFailed, "cannot take SIGTERM/SIGINT: %s", std::strerror(errno));
  }
  const int rc = record(s, stop_fd, report);
  ::close(stop_fd);
  return rc;
}

int can_record(std::span<const std::string_view> argv) {
  // Built first: in completion's describe mode this throws the option table.
  const cli::Args a(argv, {"--out", "--rcvbuf", "--count"}, {"--help"});
  cli::Report report("can-record", a.json(), a.quiet());
  return report.finish(can_record_body(a, report));
}

}  // namespace

// Registered by hand: the name has a hyphen, which TERRASTAT_COMMAND cannot paste.
namespace {
[[maybe_unused]] const bool kRegisteredCanRecord = cli::register_command(
    {"can-record", "record a CAN interface as a candump -L log (no can-utils needed)",
     &can_record});
}  // namespace
