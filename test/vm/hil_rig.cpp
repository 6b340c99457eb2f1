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

namespace terrastat::test::hil {
namespace {

using vm::monotonic_now_ns;
using vm::read_text;
using vm::write_text;

std::string self_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

// The drive the scenario selected (select_drive), loaded once per folder.
std::string& selected_folder() {
  static std::string folder = "hil-drive";
  return folder;
}

const hal::replay::ReplayFeed& feed() {
  static std::map<std::string, hal::replay::ReplayFeed> loaded;
  const auto at = loaded.find(selected_folder());
  if (at != loaded.end()) {
    return at->second;
  }
  hal::replay::ReplayFeed& r = loaded[selected_folder()];
  std::string err;
  if (!r.load(drive().pcap, drive().ins, std::size_t{1} << 30U, &err)) {
    FAIL("cannot load the drive: " << err);
  }
  return r;
}

void sleep_until_mono(TimeNs t) {
  const timespec at{static_cast<time_t>(t / kNsPerS), static_cast<long>(t % kNsPerS)};
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr);
}

}  // namespace

void select_drive(const std::string& folder) { selected_folder() = folder; }

const Drive& drive() {
  static std::map<std::string, Drive> drives;
  const std::string& f = selected_folder();
  const auto at = drives.find(f);
  if (at != drives.end()) {
    return at->second;
  }
  return drives[f] =
             Drive{self_dir() + "/" + f + "/drive.pcap", self_dir() + "/" + f + "/drive-ins.bin"};
}

std::size_t drive_ins_frames() { return feed().ins_frames().size(); }

std::string scratch(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/hil-" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string sim_line(unsigned offset) {
  // Looked up once (the first call is on the test's main thread): the sampler thread then
  // only reads sysfs, with no assertion off the main thread.
  static const std::string base = [] {
    const std::string cfg = "/sys/kernel/config/gpio-sim/terrastat";
    const std::string dev = read_text(cfg + "/dev_name");
    const std::string chip = read_text(cfg + "/bank0/chip_name");
    REQUIRE_FALSE(dev.empty());
    return "/sys/devices/platform/" + dev + "/" + chip + "/sim_gpio";
  }();
  return base + std::to_string(offset);
}

bool drive_input(unsigned offset, bool high) {
  return write_text(sim_line(offset) + "/pull", high ? "pull-up" : "pull-down");
}

bool read_output(unsigned offset) { return read_text(sim_line(offset) + "/value") == "1"; }

std::string write_config(const std::string& path, std::uint16_t data_port,
                         std::uint16_t position_port, const std::string& extra, bool light) {
  std::ifstream in(TERRASTAT_DEFAULT_CONFIG);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto swap = [&text](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  swap("extent_x_m = 400.0\nextent_y_m = 400.0", "extent_x_m = 100.0\nextent_y_m = 100.0");
  swap("terrain_pool_tiles = 64", "terrain_pool_tiles = 8");
  swap("trav_pool_tiles = 64", "trav_pool_tiles = 8");
  swap("interface = \"can0\"", "interface = \"vcan0\"");
  if (light) {
    swap("method = \"fine_step\"", "method = \"paper\"");
  }
  // The [lidar], [ins] and [gpio] sections replaced by the rig's (the INS on the UART).
  for (const char* section : {"\n[lidar]", "\n[ins]", "\n[gpio]"}) {
    const auto at = text.find(section);
    REQUIRE(at != std::string::npos);
    const auto next = text.find("\n[", at + 1);
    text.erase(at, next == std::string::npos ? std::string::npos : next - at);
  }
  text +=
      "\n[lidar]\naddress = \"127.0.0.1\"\ninterface = \"lo\"\nsensor_address = "
      "\"127.0.0.1\"\ndata_port = " +
      std::to_string(data_port) + "\nposition_port = " + std::to_string(position_port) +
      "\nsectors_per_revolution = 1\n"
      // A whole VLP-16 revolution in dual return (what the config check sizes for) is
      // 58 292 returns; 8 buffers hold the waits of kVmTaskSet's map period.
      "scan_capacity_points = 65536\nscan_slots = 8\n[ins]\ndevice = \"" +
      ins_line().firmware_end +
      "\"\nbaud = 115200\n"
      "[gpio]\nheartbeat_chip = \"terrastat-sim\"\nheartbeat_line = \"heartbeat_out\"\n"
      "heartbeat_toggle_s = 0.05\nmap_valid_chip = \"terrastat-sim\"\n"
      "map_valid_line = \"ready_out\"\ninhibit_chip = \"terrastat-sim\"\n"
      "inhibit_line = \"estop_in\"\npps_chip = \"terrastat-sim\"\npps_line = \"pps_in\"\n" +
      extra;
  std::ofstream(path) << text;
  return path;
}

std::uint16_t free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  socklen_t len = sizeof a;
  REQUIRE(getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0);
  close(fd);
  return ntohs(a.sin_port);
}

InsLine ins_line() {
  const char* env = std::getenv("TERRASTAT_BENCHVM_PAIR");
  const std::string pair = env != nullptr ? env : "";
  const std::size_t colon = pair.find(':');
  REQUIRE(colon != std::string::npos);  // tools/benchvm/run.sh names the pair's two ends
  return {pair.substr(colon + 1), pair.substr(0, colon)};
}

Child spawn(const std::vector<std::string>& argv, const std::string& stdout_path) {
  int p[2];
  REQUIRE(pipe(p) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // The child starts at SCHED_OTHER whatever the harness runs at (terrastatd sets its
    // own tasks' priorities; its main thread and worker are not real-time).
    sched_param sp{};
    (void)sched_setscheduler(0, SCHED_OTHER, &sp);
    cpu_set_t all;
    CPU_ZERO(&all);
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      CPU_SET(static_cast<std::size_t>(c), &all);
    }
    (void)sched_setaffinity(0, sizeof all, &all);  // terrastatd places its own threads
    const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    close(p[0]);
    vm::exec_child(argv, out, p[1]);
  }
  close(p[1]);
  return {pid, p[0]};
}

std::string read_until(int fd, const std::string& what, double timeout_s, std::string& said) {
  const TimeNs end = monotonic_now_ns() + static_cast<TimeNs>(timeout_s * 1e9);
  while (said.find(what) == std::string::npos && monotonic_now_ns() < end) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) {
      continue;
    }
    char buf[512];
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    said.append(buf, static_cast<std::size_t>(n));
  }
  return said;
}

Child start_daemon(const std::vector<std::string>& argv, std::string& said,
                   const std::string& stdout_path) {
  const Child d = spawn(argv, stdout_path);
  read_until(d.err, "init complete", 120.0, said);
  const bool up = said.find("init complete") != std::string::npos;
  if (!up) {
    kill(d.pid, SIGKILL);
    (void)waitpid(d.pid, nullptr, 0);
  }
  INFO(said);
  REQUIRE(up);
  return d;
}

int wait_exit(pid_t pid, double timeout_s) {
  int status = 0;
  pid_t done = 0;
  const TimeNs end = monotonic_now_ns() + static_cast<TimeNs>(timeout_s * 1e9);
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 && monotonic_now_ns() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TimeNs realtime_ns() { return vm::realtime_now_ns(); }

bool step_realtime(TimeNs delta_ns) {
  const TimeNs t = realtime_ns() + delta_ns;
  const timespec ts{static_cast<time_t>(t / kNsPerS), static_cast<long>(t % kNsPerS)};
  return clock_settime(CLOCK_REALTIME, &ts) == 0;
}

FeedTimes feed_times() {
  const auto& f = feed();
  FeedTimes t;
  const auto gps = [](TimeNs rt) {
    return pipeline::gps_from_realtime(pipeline::RealtimeNs{rt}, pipeline::kDefaultLeapSeconds).ns;
  };
  t.first_pcap_gps = gps(f.datagrams().front().capture_realtime_ns);
  t.last_pcap_gps = gps(f.datagrams().back().capture_realtime_ns);
  t.first_ins_gps = f.ins_frames().front().t_gps_ns;
  t.last_ins_gps = f.ins_frames().back().t_gps_ns;
  return t;
}

namespace {
// One INS frame with the faults switched on now applied to it (bad status, corruption).
struct FaultDraws {
  std::mt19937_64 rng{12};  // fixed: the same draws every run
  std::uniform_real_distribution<double> u{0.0, 1.0};
  std::uniform_int_distribution<int> flip{1, 255};
};
void apply_faults(std::vector<std::byte>& own, InsFaults& faults, InsFed& n, FaultDraws& d) {
  // INS status: the first body word of INSPVAX (long header), the CRC over the rest.
  constexpr std::size_t kBody = hal::novatel::kLongHeaderBytes;
  if (faults.bad.load() &&
      own.size() == kBody + hal::novatel::kInsPvaXBody + hal::novatel::kCrcBytes) {
    std::memcpy(own.data() + kBody, &faults.bad_status, sizeof faults.bad_status);
    const std::uint32_t crc = crc32_novatel(std::span<const std::byte>(own.data(), own.size() - 4));
    std::memcpy(own.data() + own.size() - 4, &crc, sizeof crc);
    ++n.frames_bad_status;
  }
  if (faults.corrupt.load()) {
    bool corrupted = false;
    for (std::byte& b : own) {
      if (d.u(d.rng) < faults.corrupt_fraction) {
        b ^= static_cast<std::byte>(d.flip(d.rng));
        ++n.bytes_corrupted;
        corrupted = true;
      }
    }
    n.frames_corrupted += corrupted ? 1U : 0U;
  }
}
}  // namespace

void feed_ins(const std::string& device, TimeNs t0_mono, std::atomic<bool>& stop, InsFaults* faults,
              InsFed* fed) {
  InsFed local;
  InsFed& n = fed != nullptr ? *fed : local;
  FaultDraws draws;
  std::vector<std::byte> own;
  hal::serial::SerialPort port;
  // 115200 baud: the guest's 8250 (1.8432 MHz clock) goes no faster; 50 INSPVAX/s of
  // 158 bytes take 69 % of it.
  if (port.open({device, 115200}) != hal::serial::SerialError::kNone) {
    return;  // the run's checks then fail on the missing poses
  }
  const auto frames = feed().ins_frames();
  for (const auto& f : frames) {
    if (stop.load()) {
      break;
    }
    const TimeNs due = t0_mono + (f.t_gps_ns - frames[0].t_gps_ns);
    sleep_until_mono(due);
    n.last_frame_mono.store(due);
    n.max_late_ns.store(std::max(n.max_late_ns.load(), monotonic_now_ns() - due));
    if (faults != nullptr && faults->silent.load()) {
      ++n.frames_silenced;
      continue;
    }
    const auto src = feed().ins_bytes(f);
    own.assign(src.begin(), src.end());
    if (faults != nullptr) {
      apply_faults(own, *faults, n, draws);
    }
    ++n.frames_sent;
    n.bytes_sent += own.size();
    std::span<const std::byte> bytes(own);
    const TimeNs give_up = monotonic_now_ns() + kNsPerS;
    while (!bytes.empty() && monotonic_now_ns() < give_up) {
      const hal::serial::IoResult r = port.write(bytes);
      bytes = bytes.subspan(r.bytes);
      if (r.bytes == 0) {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      }
    }
  }
  // Let the UART drain before the port closes.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

void feed_lidar(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                FeedTimes& times, std::uint64_t max_datagrams) {
  sleep_until_mono(t0_mono + (times.first_pcap_gps - times.first_ins_gps));
  hal::velodyne::ReplayConfig rc;
  rc.capture_path = drive().pcap;
  rc.data_port = data_port;
  rc.position_port = position_port;
  rc.speed = 1.0;
  rc.max_datagrams = max_datagrams;
  hal::velodyne::ReplayStats st;
  std::string err;
  times.lidar_start_realtime = realtime_ns();
  if (!hal::velodyne::replay_capture(rc, &st, &err)) {
    std::fprintf(stderr, "hil: replayer: %s\n", err.c_str());  // off the main thread: no CHECK
  }
}

void feed_lidar_through(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                        FeedTimes& times, const hal::velodyne::ReplayConfig& net,
                        hal::velodyne::ReplayStats* sent) {
  sleep_until_mono(t0_mono + (times.first_pcap_gps - times.first_ins_gps));
  hal::velodyne::ReplayConfig rc = net;
  rc.capture_path = drive().pcap;
  rc.data_port = data_port;
  rc.position_port = position_port;
  rc.speed = 1.0;
  std::string err;
  times.lidar_start_realtime = realtime_ns();
  if (!hal::velodyne::replay_capture(rc, sent, &err)) {
    std::fprintf(stderr, "hil: replayer: %s\n", err.c_str());  // off the main thread: no CHECK
  }
}

void flood_lidar(std::uint16_t data_port, std::uint32_t source_ip, std::uint16_t source_port,
                 double speed, std::atomic<bool>& stop, std::atomic<std::uint64_t>* sent) {
  // The capture's data datagrams read once (re-reading it over the guest's 9p root costs
  // more than sending them), then sent round and round at `speed` times their rate.
  hal::velodyne::PcapReader reader;
  std::string err;
  if (!reader.open(drive().pcap, &err)) {
    std::fprintf(stderr, "hil: flood: %s\n", err.c_str());
    return;
  }
  std::vector<std::vector<std::uint8_t>> data;
  TimeNs first = -1;
  TimeNs last = 0;
  hal::velodyne::UdpDatagram d;
  while (reader.next(d)) {
    if (d.dst_port == hal::velodyne::kDataPort) {
      data.emplace_back(d.payload.begin(), d.payload.end());
      first = first < 0 ? d.capture_time_ns : first;
      last = d.capture_time_ns;
    }
  }
  if (data.size() < 2 || last <= first) {
    std::fprintf(stderr, "hil: flood: no data datagrams in the capture\n");
    return;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_port = htons(source_port);
  src.sin_addr.s_addr = htonl(source_ip);
  if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&src), sizeof src) != 0) {
    std::fprintf(stderr, "hil: flood: bind: %s\n", std::strerror(errno));
    if (fd >= 0) {
      close(fd);
    }
    return;
  }
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(data_port);
  dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Sent in bursts every 5 ms, as many as are due (sendmmsg): a wake-up per datagram at
  // 7.5 kHz is more than the emulated guest's timer and scheduler keep up with.
  const double per_ns =
      speed * static_cast<double>(data.size() - 1) / static_cast<double>(last - first);
  constexpr std::size_t kBurst = 256;
  std::array<mmsghdr, kBurst> msgs{};
  std::array<iovec, kBurst> iov{};
  const TimeNs start = monotonic_now_ns();
  std::uint64_t done = 0;
  std::size_t next = 0;
  while (!stop.load()) {
    sleep_until_mono(monotonic_now_ns() + 5 * kNsPerMs);
    const auto due =
        static_cast<std::uint64_t>(per_ns * static_cast<double>(monotonic_now_ns() - start));
    // Behind by more than a burst (the harness preempted): the rest is skipped, no pile-up.
    std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(due - done, kBurst));
    done = std::max(done, due - n);
    for (std::size_t k = 0; k < n; ++k) {
      auto& p = data[next++ % data.size()];
      iov[k] = {p.data(), p.size()};
      msgs[k] = {};
      msgs[k].msg_hdr.msg_name = &dst;
      msgs[k].msg_hdr.msg_namelen = sizeof dst;
      msgs[k].msg_hdr.msg_iov = &iov[k];
      msgs[k].msg_hdr.msg_iovlen = 1;
    }
    const int sent_now = n == 0 ? 0 : sendmmsg(fd, msgs.data(), static_cast<unsigned>(n), 0);
    if (sent_now > 0) {
      sent->fetch_add(static_cast<std::uint64_t>(sent_now));
    }
    done += n;
  }
  close(fd);
}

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

}  // namespace terrastat::test::hil

namespace terrastat::test::hil {
ChildGuard::~ChildGuard() {
  if (pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
}
}  // namespace terrastat::test::hil

namespace terrastat::test::hil {
TimeNs platform_wakeup_latency_ns(int wakeups) {
  TimeNs worst = -1;
  std::thread probe([&] {
    sched_param sp{};
    sp.sched_priority = 80;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
      return;
    }
    TimeNs next = monotonic_now_ns() + kNsPerMs;
    worst = 0;
    for (int i = 0; i < wakeups; ++i) {
      sleep_until_mono(next);
      worst = std::max(worst, monotonic_now_ns() - next);
      next += kNsPerMs;
    }
  });
  probe.join();
  return worst;
}
}  // namespace terrastat::test::hil

namespace terrastat::test::hil {
bool harness_realtime() {
  sched_param sp{};
  sp.sched_priority = 90;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
}
void harness_normal() {
  sched_param sp{};
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
}
}  // namespace terrastat::test::hil

namespace terrastat::test::hil {
bool harness_on_last_cpu() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  if (n < 2) {
    return false;
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(static_cast<std::size_t>(n - 1), &one);
  return sched_setaffinity(0, sizeof one, &one) == 0;
}
}  // namespace terrastat::test::hil

namespace terrastat::test::hil {
int raise_gpio_irq_threads(int priority) {
  int raised = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] < '0' || name[0] > '9') {
      continue;
    }
    const std::string comm = read_text(e.path().string() + "/comm");
    if (comm.rfind("irq/", 0) == 0 &&
        (comm.find("terra") != std::string::npos || comm.find("gpio") != std::string::npos)) {
      sched_param sp{};
      sp.sched_priority = priority;
      raised += sched_setscheduler(std::stoi(name), SCHED_FIFO, &sp) == 0 ? 1 : 0;
    }
  }
  return raised;
}
}  // namespace terrastat::test::hil

namespace terrastat::test::hil {
PlatformProbe::PlatformProbe() {
  const long cpus = std::clamp(sysconf(_SC_NPROCESSORS_ONLN), 1L, 8L);
  worst_.assign(static_cast<std::size_t>(cpus), -1);
  for (long cpu = 0; cpu < cpus; ++cpu) {
    threads_.emplace_back([this, cpu] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<std::size_t>(cpu), &set);
      sched_param sp{};
      sp.sched_priority = 95;
      if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0 ||
          pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
        return;
      }
      // 2 ms releases: a stall long enough to matter (half the VM's 5 ms monitor deadline)
      // still shows, at less of the emulated CPU than cyclictest's 1 ms.
      constexpr TimeNs kPeriod = 2 * kNsPerMs;
      TimeNs worst = 0;
      TimeNs next = monotonic_now_ns() + kPeriod;
      while (!stop_.load(std::memory_order_relaxed)) {
        sleep_until_mono(next);
        const TimeNs now = monotonic_now_ns();
        worst = std::max(worst, now - next);
        // Re-phased after a late wake-up: a probe that chased missed releases back to back
        // would spin above every task.
        next = std::max(next + kPeriod, now + kPeriod / 2);
      }
      worst_[static_cast<std::size_t>(cpu)] = worst;
    });
  }
}
PlatformProbe::~PlatformProbe() { (void)finish(); }
TimeNs PlatformProbe::finish() {
  stop_.store(true);
  for (std::thread& t : threads_) {
    if (t.joinable()) {
      t.join();
    }
  }
  return worst_.empty() ? -1 : *std::max_element(worst_.begin(), worst_.end());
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

long long thread_switches(pid_t pid, const std::string& comm) {
  const std::string base = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(base, ec)) {
    if (read_text(e.path().string() + "/comm") != comm) {
      continue;
    }
    std::istringstream in(read_text(e.path().string() + "/status"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0) {
        return std::stoll(line.substr(line.find(':') + 1));
      }
    }
  }
  return -1;
}
}  // namespace terrastat::test::hil
