// The HIL rig's bus side (hil_rig.hpp): the recorder, the recorded log read back through
// the receiver library, the live status-frame watcher.
#include "test/vm/hil_rig.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "core/cancost/bus_time.hpp"
#include "core/common/crc.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/ins/novatel_protocol.hpp"
#include "hal/replay/replay_feed.hpp"
#include "hal/serial/serial_port.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "hal/velodyne/replayer.hpp"
#include "pipeline/clock_domains.hpp"
#include "test/vm/can_record_process.hpp"
#include "test/vm/vm_support.hpp"

#include "test/vm/hil_rig_detail.hpp"

namespace terrastat::test::hil {

using vm::monotonic_now_ns;
using vm::read_text;

bool Candump::start(const std::string& file) {
  path = file;
  // The recorder stands for another node on the bus (its own hardware): real time on the
  // harness's CPU, or it drops frames behind terrastatd's load and commits go incomplete.
  // A large receive queue (candump's -r 2000000): a refresh cycle is ~150 frames in one
  // burst. Its summary (frames, drops, link-down reads) goes to the test's stderr.
  const bool started =
      recorder.start(TERRASTAT_BINARY, "vcan0", file, {"--rcvbuf", "2000000"}, "", 85);
  INFO("terrastat can-record vcan0: exit " << recorder.exit_status());
  REQUIRE(started);
  return started;
}

void Candump::stop() {
  if (recorder.pid() > 0) {
    const int rc = recorder.stop();  // SIGTERM: what is queued is written, then exit 0
    CHECK(rc == 0);
  }
}

BusLog read_bus_log(const std::vector<std::string>& paths, std::uint32_t base_id, bool fd) {
  BusLog log;
  cancost::rx::CostReceiver rx;
  // The header's clock is the data's (GPS, from the INS), seconds behind the guest's wall
  // clock: the receiver's clock follows the stamps on the GPS scale with a wide age limit,
  // so every complete snapshot is published (freshness is the status frame's business here).
  rx.init({.base_id = base_id, .extended_ids = false, .fd = fd, .max_age_ms = 3'600'000});
  const std::uint32_t first_id = base_id + (fd ? cancost::kFdIdOffset : 0U);
  std::string line;
  std::int64_t cycle_ns = 0;
  const cancost::BusRates rates{500000, 2000000};
  std::string all;
  for (const std::string& p : paths) {
    all += read_text(p) + "\n";
  }
  std::istringstream in(all);
  while (std::getline(in, line)) {
    hal::CandumpRecord rec;
    if (!hal::parse_candump_line(line, rec) || rec.frame.id < first_id ||
        rec.frame.id > first_id + 3 || rec.frame.extended || rec.frame.fd != fd) {
      continue;  // markers, other nodes
    }
    log.frames.push_back(rec);
    const std::uint32_t kind = rec.frame.id - first_id;
    // Bus time counted for classic frames only (the live bus); an FD log is a reference.
    const std::int64_t t =
        fd ? 0
           : cancost::bus_time_ns(
                 cancost::WireBits{cancost::classic_worst_bits(rec.frame.len, false), 0}, rates);
    log.worst_ns_total += t;
    cycle_ns = kind == 0 ? t : cycle_ns + t;
    const TimeNs gps_ms = pipeline::gps_from_realtime(pipeline::RealtimeNs{rec.realtime_ns},
                                                      pipeline::kDefaultLeapSeconds)
                              .ns /
                          kNsPerMs;
    const auto now_ms = static_cast<std::uint32_t>(static_cast<std::uint64_t>(gps_ms));
    const cancost::rx::FrameResult r =
        rx.on_frame(rec.frame.id, false, fd, rec.frame.data.data(), rec.frame.len, now_ms);
    if (kind == 0) {
      log.status.push_back({rec.realtime_ns, rx.status()});
    } else if (kind == 2) {
      log.cell_frames.push_back(rec.realtime_ns);
    } else if (kind == 3 && r == cancost::rx::FrameResult::committed) {
      CommitSeen c;
      c.realtime_ns = rec.realtime_ns;
      c.header = rx.header();
      c.cycle_worst_ns = cycle_ns;
      for (std::uint32_t j = 0; j < c.header.ny; ++j) {
        for (std::uint32_t i = 0; i < c.header.nx; ++i) {
          c.codes.push_back(rx.code(i, j));
        }
      }
      log.commits.push_back(std::move(c));
    }
  }
  log.counters = rx.counters();
  return log;
}

TimeNs BusWatch::now_mono() { return monotonic_now_ns(); }
void BusWatch::nap() { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }

bool BusWatch::start(std::uint32_t status_id) {
  id_ = status_id;
  const hal::CanFilterRule only_status[] = {{status_id, 0x7FF}};
  hal::CanSocketOptions o;
  o.fd = false;
  o.error_frames = false;
  o.filters = only_status;
  o.timestamps = true;
  if (sock_.open("vcan0", o) != hal::CanOpenStatus::ok) {
    return false;
  }
  (void)sim_line(0);  // the sysfs paths found on the caller's thread
  thread_ = std::thread([this] { run(); });
  return true;
}

void BusWatch::stop() {
  stop_.store(true);
  if (thread_.joinable()) {
    thread_.join();
  }
}

void BusWatch::run() {
  sched_param sp{};
  sp.sched_priority = 90;
  (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  cancost::rx::CostReceiver rx;
  rx.init({.base_id = id_, .extended_ids = false, .fd = false, .max_age_ms = 3'600'000});
  while (!stop_.load()) {
    // Any event, not only POLLIN: with vcan0 down the socket reports POLLERR (ENETDOWN)
    // until a read clears it; a loop that waited for POLLIN alone spun at SCHED_FIFO 90 and
    // starved the test's own main thread (a hung run).
    pollfd p{sock_.native_handle(), POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) {
      continue;
    }
    hal::CanFrame f;
    TimeNs kernel_rt = 0;
    const hal::CanIo r = sock_.receive(f, kernel_rt);
    if (r != hal::CanIo::ok) {
      nap();  // ENETDOWN while vcan0 is down: the socket stays bound
      continue;
    }
    LiveStatus s;
    s.mono_ns = monotonic_now_ns();
    (void)rx.on_frame(f.id, f.extended, f.fd, f.data.data(), f.len, 0);
    s.info = rx.status();
    s.ready_after = read_output(kReadyOut);
    s.read_done_ns = monotonic_now_ns();
    s.read_done_rt_ns = realtime_ns();
    s.kernel_rt_ns = kernel_rt;
    const std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(s);
  }
}

std::vector<LiveStatus> BusWatch::seen() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return seen_;
}
std::size_t BusWatch::count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return seen_.size();
}

}  // namespace terrastat::test::hil
