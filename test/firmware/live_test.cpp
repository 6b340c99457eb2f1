// terrastatd in live mode (--config alone) as a process: the Velodyne packets of a
// simulated drive sent over loopback UDP by the HAL replayer, the drive's NovAtel stream
// written into a pseudo-terminal whose slave terrastatd opens as its INS serial port, both
// paced at 1x on their own data clocks; then SIGTERM. The lidar's times come from the
// packets' top-of-hour stamps resolved against the kernel receive stamps, the INS's from
// the logs, and the executive's clock from the INS clock mapping, so poses cover scans only
// if every clock conversion is right. No timing is asserted.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/replay/replay_feed.hpp"
#include "hal/velodyne/replayer.hpp"
#include "pipeline/clock_domains.hpp"
#include "test/ins/pty_pair.hpp"
#include "test/support/summary_counts.hpp"
#include "tools/sim/wire_writer.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using terrastat::TimeNs;

struct LiveDrive {
  std::string dir;
  std::string pcap;
  std::string ins;
};

// A drive of `length_m` at 2 m/s starting at the host's present GPS time: the lidar's
// top-of-hour stamps resolve only within 30 minutes of the receive stamp (the shared
// fixture's fixed date would not).
LiveDrive make_drive(double length_m) {
  {
    char tmpl[] = "/tmp/terrastat-live-XXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (dir == nullptr) {
      throw std::runtime_error("mkdtemp failed");
    }
    LiveDrive w{dir, std::string(dir) + "/drive.pcap", std::string(dir) + "/drive.bin"};
    timespec rt{};
    clock_gettime(CLOCK_REALTIME, &rt);
    terrastat::sim::WireConfig c;
    c.drive.length_m = length_m;
    c.start_gps_ns = terrastat::pipeline::gps_from_realtime(
                         terrastat::pipeline::RealtimeNs{rt.tv_sec * terrastat::kNsPerS},
                         terrastat::pipeline::kDefaultLeapSeconds)
                         .ns;
    const auto r =
        terrastat::sim::write_wire_drive(terrastat::sim::Scene::demo(), c, w.pcap, w.ins);
    if (!r.error.empty()) {
      throw std::runtime_error(r.error);
    }
    return w;
  }
}

const LiveDrive& live_drive() {
  static const LiveDrive d = make_drive(3.0);  // 1.5 s of lidar at 2 m/s, 2.5 s of INS
  return d;
}

// A UDP port free on loopback now (bound to 0, read back, released).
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

// What a live run's [lidar] section says beyond its ports.
struct LidarKeys {
  std::string sensor_address = "127.0.0.1";  // the replayer sends from 127.0.0.1
  std::string interface = "lo";              // SO_BINDTODEVICE (unprivileged since Linux 5.7)
};

// The default configuration, a 100 m global extent (a fast checkpoint), and live input: the
// shipped [lidar] section is replaced by the test's.
std::string live_config(const std::string& path, std::uint16_t data_port,
                        std::uint16_t position_port, const std::string& device,
                        const LidarKeys& keys = {}) {
  std::ifstream in(TERRASTAT_DEFAULT_CONFIG);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "extent_x_m = 400.0\nextent_y_m = 400.0";
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), "extent_x_m = 100.0\nextent_y_m = 100.0");
  // No SocketCAN on the host: the cost cells go to OUT/cost.candump (the bench VM's HIL
  // test runs the live socket, docs/hil.md).
  const auto sock = text.find("live_socket = true");
  REQUIRE(sock != std::string::npos);
  text.replace(sock, 18, "live_socket = false");
  // The shipped [lidar] and [ins] sections give way to the test's own.
  const auto drop_section = [&text](const char* header) {
    const auto at_header = text.find(header);
    if (at_header == std::string::npos) {
      return false;
    }
    const auto next = text.find("\n[", at_header + 1);
    text.erase(at_header, next == std::string::npos ? std::string::npos : next - at_header);
    return true;
  };
  REQUIRE(drop_section("\n[lidar]"));
  (void)drop_section("\n[ins]");
  text += "\n[lidar]\naddress = \"127.0.0.1\"\ninterface = \"" + keys.interface +
          "\"\nsensor_address = \"" + keys.sensor_address +
          "\"\ndata_port = " + std::to_string(data_port) +
          "\nposition_port = " + std::to_string(position_port) + "\n[ins]\ndevice = \"" + device +
          "\"\nbaud = 460800\n";
  std::ofstream(path) << text;
  return path;
}

struct Child {
  pid_t pid = -1;
  int err = -1;  // its stderr
};

Child spawn(const std::string& cfg, const std::string& out) {
  int p[2];
  REQUIRE(pipe(p) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(p[1], STDERR_FILENO);
    close(p[0]);
    execl(TERRASTATD_PATH, "terrastatd", "--config", cfg.c_str(), "--out", out.c_str(),
          "--allow-non-rt", "--no-progress", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(p[1]);
  return {pid, p[0]};
}

// Reads the child's stderr until `what` appears or it closes (bounded by a wall deadline).
std::string read_until(int fd, const std::string& what) {
  std::string said;
  const auto t0 = Clock::now();
  while (said.find(what) == std::string::npos && Clock::now() - t0 < std::chrono::seconds(60)) {
    char buf[256];
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    said.append(buf, static_cast<std::size_t>(n));
  }
  return said;
}

int wait_exit(pid_t pid) {
  int status = 0;
  pid_t done = 0;
  const auto t0 = Clock::now();
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 &&
         Clock::now() - t0 < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// INS frames withheld: those in [from_s, to_s) of the stream's own time; when the first
// was withheld and the first after it sent (CLOCK_REALTIME, the CAN log's clock).
struct InsSilence {
  double from_s = -1.0;
  double to_s = -1.0;
  TimeNs began_realtime = 0;
  TimeNs ended_realtime = 0;
};

TimeNs realtime_now() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * terrastat::kNsPerS + ts.tv_nsec;
}

// The NovAtel frames into the pty at their own pace from `t0` (a full pty buffer: retry).
void feed_ins(terrastat::test::PtyPair& pty, const terrastat::hal::replay::ReplayFeed& feed,
              Clock::time_point t0, InsSilence* silence = nullptr) {
  const auto frames = feed.ins_frames();
  for (const auto& f : frames) {
    std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(f.t_gps_ns - frames[0].t_gps_ns));
    if (silence != nullptr) {
      const double at_s = 1e-9 * static_cast<double>(f.t_gps_ns - frames[0].t_gps_ns);
      if (at_s >= silence->from_s && at_s < silence->to_s) {
        if (silence->began_realtime == 0) {
          silence->began_realtime = realtime_now();
        }
        continue;
      }
      if (silence->began_realtime != 0 && silence->ended_realtime == 0) {
        silence->ended_realtime = realtime_now();
      }
    }
    auto bytes = feed.ins_bytes(f);
    const auto give_up = Clock::now() + std::chrono::seconds(2);
    while (!bytes.empty() && Clock::now() < give_up) {
      const std::size_t n = pty.write_master(bytes);
      bytes = bytes.subspan(n);
      if (n == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  }
}

// `first number before label` in the summary (e.g. "scans ingested"), or -1.
using terrastat::test::count_before;
using terrastat::test::slurp;

struct LiveOutcome {
  int exit_code = -1;
  std::string stderr_text;
  std::string summary;
};

// terrastatd live on loopback and a pty; the INS stream is left out when !with_ins.
LiveOutcome run_live(const std::string& name, bool with_ins, const LidarKeys& keys = {},
                     const LiveDrive& d = live_drive(), InsSilence* silence = nullptr) {
  terrastat::hal::replay::ReplayFeed feed;
  std::string err;
  REQUIRE(feed.load(d.pcap, d.ins, std::size_t{1} << 30U, &err));
  terrastat::test::PtyPair pty;
  REQUIRE(pty.ok());
  const std::uint16_t data_port = free_udp_port();
  const std::uint16_t position_port = free_udp_port();
  const std::string out = d.dir + "/" + name;
  const std::string cfg =
      live_config(d.dir + "/" + name + ".toml", data_port, position_port, pty.slave_path(), keys);
  const Child c = spawn(cfg, out);
  LiveOutcome r;
  r.stderr_text = read_until(c.err, "init complete");
  REQUIRE(r.stderr_text.find("init complete") != std::string::npos);
  // The capture starts ins_lead_s after the INS stream in data time: start it that much
  // later, so both arrive on one data clock.
  const auto lead = std::chrono::nanoseconds(
      terrastat::pipeline::gps_from_realtime(
          terrastat::pipeline::RealtimeNs{feed.datagrams().front().capture_realtime_ns},
          terrastat::pipeline::kDefaultLeapSeconds)
          .ns -
      feed.first_ins_gps_ns());
  const auto t0 = Clock::now() + std::chrono::milliseconds(100);
  std::thread ins;
  if (with_ins) {
    ins = std::thread([&] { feed_ins(pty, feed, t0, silence); });
  }
  std::this_thread::sleep_until(t0 + lead);
  terrastat::hal::velodyne::ReplayConfig rc;
  rc.capture_path = d.pcap;
  rc.data_port = data_port;
  rc.position_port = position_port;
  terrastat::hal::velodyne::ReplayStats rs;
  CHECK(terrastat::hal::velodyne::replay_capture(rc, &rs, &err));
  CHECK(rs.sent_data > 0);
  if (ins.joinable()) {
    ins.join();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last scans through
  REQUIRE(kill(c.pid, SIGTERM) == 0);
  r.exit_code = wait_exit(c.pid);
  r.stderr_text += read_until(c.err, "\n\n\n");  // the rest, up to its close
  close(c.err);
  std::ifstream summary(out + "/summary.txt");
  r.summary.assign(std::istreambuf_iterator<char>(summary), std::istreambuf_iterator<char>());
  return r;
}

}  // namespace

TEST_CASE("terrastatd live: loopback UDP and a pty INS line map the drive", "[firmware][live]") {
  const LiveOutcome r = run_live("live", true);
  INFO(r.stderr_text);
  INFO(r.summary);
  CHECK(r.exit_code == 0);
  CHECK(r.summary.find("input:      live:") != std::string::npos);
  CHECK(count_before(r.summary, "data packets") > 0);
  CHECK(count_before(r.summary, "poses accepted") > 0);
  CHECK(count_before(r.summary, "scans ingested") > 0);
  CHECK(count_before(r.summary, "valid,") > 0);  // valid snapshots to the publisher
  CHECK(count_before(r.summary, "heap allocations after init complete") == 0);
  // Every datagram came from the configured sensor address over "lo": none dropped.
  CHECK(count_before(r.summary, "datagrams,") > 0);
  CHECK(count_before(r.summary, "wrong source") == 0);
}

// Event time end to end: a live run (kernel receive stamps, the pty's pace, the executive's
// releases on the host's clock) and the offline replay of the same two files on the
// virtual clock ingest the same scans with the same poses, so when the live run lost
// nothing its global maps equal the replay's byte for byte (docs/firmware.md, "Event
// time"). The control: the replay stopped early (--stop-after) gives other maps.
TEST_CASE("terrastatd live equals its offline replay of the same inputs, map for map",
          "[firmware][live]") {
  const LiveOutcome r = run_live("equal", true);
  INFO(r.stderr_text);
  INFO(r.summary);
  REQUIRE(r.exit_code == 0);
  const LiveDrive& d = live_drive();
  const auto replay = [&d](const std::string& name, const char* stop_after) {
    const std::string out = d.dir + "/" + name;
    std::string cmd =
        std::string(TERRASTATD_PATH) + " --replay " + d.pcap + " --ins " + d.ins + " --config " +
        d.dir + "/equal.toml --virtual-clock --no-progress --out " + out +
        (stop_after != nullptr ? std::string(" --stop-after ") + stop_after : "") + " 2>/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream summary(out + "/summary.txt");
    return std::string(std::istreambuf_iterator<char>(summary), std::istreambuf_iterator<char>());
  };
  const std::string off = replay("equal-offline", nullptr);
  INFO(off);
  // Nothing lost live: the same packets, poses and scans as the replay, none without pose.
  for (const char* what : {"data packets", "poses accepted", "scans ingested"}) {
    INFO(what);
    CHECK(count_before(r.summary, what) == count_before(off, what));
  }
  CHECK(count_before(r.summary, "dropped without pose") == 0);
  CHECK(count_before(r.summary, "scans ingested") > 5);
  for (const char* map : {"/terrain.tstat", "/traversability.tstat"}) {
    INFO(map);
    const std::string live = slurp(d.dir + "/equal" + map);
    REQUIRE(live.size() > 1000);
    CHECK(live == slurp(d.dir + "/equal-offline" + map));
  }
  const std::string part = replay("equal-partial", "1.0");
  CHECK(count_before(part, "scans ingested") < count_before(off, "scans ingested"));
  CHECK(slurp(d.dir + "/equal-partial/traversability.tstat") !=
        slurp(d.dir + "/equal/traversability.tstat"));
}

namespace {
// The status frames of a cost-cell candump log, decoded by the receiver library as the
// vehicle controller would: when each was logged (CLOCK_REALTIME), its state and reasons.
struct StatusAt {
  TimeNs realtime_ns = 0;
  terrastat::cancost::rx::StatusInfo info;
};
std::vector<StatusAt> status_frames(const std::string& candump_path) {
  terrastat::cancost::rx::CostReceiver rx;
  rx.init({.base_id = 0x600, .extended_ids = false, .fd = false, .max_age_ms = 3'600'000});
  std::ifstream in(candump_path);
  std::vector<StatusAt> out;
  std::string line;
  while (std::getline(in, line)) {
    terrastat::hal::CandumpRecord rec;
    if (!terrastat::hal::parse_candump_line(line, rec) || rec.frame.extended) {
      continue;
    }
    (void)rx.on_frame(rec.frame.id, false, false, rec.frame.data.data(), rec.frame.len,
                      static_cast<std::uint32_t>(rec.realtime_ns / 1'000'000));
    if (rec.frame.id == 0x600) {
      out.push_back({rec.realtime_ns, rx.status()});
    }
  }
  return out;
}
}  // namespace

// Fault 1 of the HIL matrix at its long length, on the host where 1x is real rate: the INS
// silent for 5 s of its stream while the lidar goes on. The gap is never bridged (the pose
// history interpolates across at most max_gap_s), so the scans in it are dropped and
// counted, the output says InsStale and is never valid while the INS is away, and it
// recovers once the INS is back. (The bench VM runs the 0.5 s case; its 4 s drive cannot
// hold this one, and its emulated CPU cannot decide the recovery.)
TEST_CASE("terrastatd live: the INS silent for 5 s: no bridged gap, InsStale, recovery",
          "[firmware][live]") {
  static const LiveDrive d = make_drive(18.0);  // 9 s of lidar, 10 s of INS
  InsSilence silence{2.0, 7.0};
  const LiveOutcome r = run_live("silent", true, {}, d, &silence);
  INFO(r.stderr_text);
  INFO(r.summary);
  REQUIRE(r.exit_code == 0);
  REQUIRE(silence.began_realtime > 0);  // the feeder withheld frames, then sent again
  REQUIRE(silence.ended_realtime > silence.began_realtime);
  // Every scan accounted for: mapped, dropped without pose, or empty.
  const long long assembled = count_before(r.summary, "assembled;");
  const long long ingested = count_before(r.summary, "scans ingested");
  const long long no_pose = count_before(r.summary, "dropped without pose");
  CHECK(assembled == ingested + no_pose + count_before(r.summary, "empty,"));
  // The scan buffers, sized at start-up for the pose wait (pipeline/scan_buffers.hpp), held
  // every scan that waited for a pose: no packet lost for want of one. With the 16 buffers
  // this default had before that check, 1 548-2 873 packets a run were.
  CHECK(count_before(r.summary, "packets with no free scan buffer") == 0);
  CHECK(count_before(r.summary, "with the scan ring full") == 0);
  // ~100 scans a second (10 sectors a revolution): 5 s less the pose wait and the gap
  // the history bridges (0.2 s each) is ~460 without pose; half of it is plenty of margin
  // for a loaded host and still far above a 0.5 s silence's ~10.
  CHECK(no_pose > 230);
  CHECK(ingested > 200);
  const auto status = status_frames(d.dir + "/silent/cost.candump");
  REQUIRE(status.size() > 50);  // 10 Hz over ~10 s
  using terrastat::cancost::OutputState;
  const auto ins_stale = [](const StatusAt& s) {
    return (s.info.reasons & terrastat::cancost::kReasonInsStale) != 0;
  };
  // Judged in the frames' order, one status frame a 100 ms cycle (the log's stamps are on
  // the data's clock, which the INS mapping moves, so they are not a wall clock here).
  const auto first = std::find_if(status.begin(), status.end(), ins_stale);
  REQUIRE(first != status.end());
  const auto after = std::find_if_not(first, status.end(), ins_stale);
  const auto valid = [](const StatusAt& s) { return s.info.state == OutputState::valid; };
  // The control: valid before the fault.
  CHECK(std::any_of(status.begin(), first, valid));
  // One unbroken InsStale stretch for the silence (5 s less the pose wait and a cost cycle,
  // ~47 frames; 35 leaves room for a loaded host's slipped cycles), never valid in it.
  const auto stretch = after - first;
  CHECK(stretch >= 35);
  CHECK(stretch <= 60);  // and not long past the silence (the INS back 5 s after it left)
  CHECK(std::none_of(first, after, valid));
  // Recovery: valid again once the INS is back, within 2 s (20 cycles) of the stretch's
  // end. (InsStale comes back at the very end, when the drive's INS stream ends.)
  const auto back = std::find_if(after, status.end(), valid);
  REQUIRE(back != status.end());
  CHECK(back - after <= 20);
}

// The source filter end to end: the same run with lidar.sensor_address = 127.0.0.2 (a
// second loopback host that sends nothing) drops every datagram from 127.0.0.1 before the
// decoder, counts each as wrong source, and so maps nothing although the INS is there.
TEST_CASE("terrastatd live: datagrams not from the sensor address are dropped and counted",
          "[firmware][live]") {
  LidarKeys keys;
  keys.sensor_address = "127.0.0.2";
  const LiveOutcome r = run_live("wrong-source", true, keys);
  INFO(r.stderr_text);
  INFO(r.summary);
  CHECK(r.exit_code == 0);
  const long long datagrams = count_before(r.summary, "datagrams,");
  CHECK(datagrams > 0);
  CHECK(count_before(r.summary, "wrong source") == datagrams);
  CHECK(count_before(r.summary, "wrong size") == 0);
  CHECK(count_before(r.summary, "data packets") == 0);
  CHECK(count_before(r.summary, "poses accepted") > 0);
  CHECK(count_before(r.summary, "scans ingested") == 0);
}

// Negative control: the same run without the INS stream must map nothing and never
// publish a valid snapshot (no pose: ingest stops), so the checks above can fail.
TEST_CASE("terrastatd live without INS: no scan ingested, no valid snapshot", "[firmware][live]") {
  const LiveOutcome r = run_live("no-ins", false);
  INFO(r.stderr_text);
  INFO(r.summary);
  CHECK(r.exit_code == 0);
  CHECK(count_before(r.summary, "data packets") > 0);
  CHECK(count_before(r.summary, "poses accepted") == 0);
  CHECK(count_before(r.summary, "scans ingested") == 0);
  CHECK(count_before(r.summary, "valid,") == 0);
}

TEST_CASE("terrastatd live: a missing INS device, interface or a bad address refuses to start",
          "[firmware][live]") {
  const LiveDrive& d = live_drive();
  const std::uint16_t data_port = free_udp_port();
  const std::uint16_t position_port = free_udp_port();
  SECTION("missing device") {
    const std::string cfg =
        live_config(d.dir + "/missing.toml", data_port, position_port, d.dir + "/no-such-tty");
    const std::string out = d.dir + "/missing";
    const Child c = spawn(cfg, out);
    const std::string said = read_until(c.err, "\n\n\n");
    close(c.err);
    CHECK(wait_exit(c.pid) == 1);
    CHECK(said.find("no-such-tty") != std::string::npos);
    CHECK(said.find("init complete") == std::string::npos);  // nothing started
    CHECK_FALSE(std::ifstream(out + "/summary.txt").good());
    // Nothing left behind: the folder this run created (with its maps/ and the map
    // folder's lock, made before the devices are opened) is gone.
    CHECK_FALSE(std::filesystem::exists(out));
  }
  SECTION("missing device, existing output folder: its contents kept, no maps/ left") {
    const std::string cfg =
        live_config(d.dir + "/missing2.toml", data_port, position_port, d.dir + "/no-such-tty");
    const std::string out = d.dir + "/existing-out";
    std::filesystem::create_directories(out);
    std::ofstream(out + "/keep.txt") << "an earlier run's file";
    const Child c = spawn(cfg, out);
    (void)read_until(c.err, "\n\n\n");
    close(c.err);
    CHECK(wait_exit(c.pid) == 1);
    CHECK(std::ifstream(out + "/keep.txt").good());
    CHECK_FALSE(std::filesystem::exists(out + "/maps"));
  }
  SECTION("missing interface") {
    LidarKeys keys;
    keys.interface = "nosuch0";  // a valid name no interface has: refused when binding
    const std::string cfg =
        live_config(d.dir + "/noif.toml", data_port, position_port, "/dev/null", keys);
    const std::string out = d.dir + "/noif";
    const Child c = spawn(cfg, out);
    const std::string said = read_until(c.err, "\n\n\n");
    close(c.err);
    CHECK(wait_exit(c.pid) == 1);
    CHECK(said.find("interface nosuch0") != std::string::npos);
    CHECK(said.find("init complete") == std::string::npos);
    CHECK_FALSE(std::ifstream(out + "/summary.txt").good());
  }
  SECTION("bad address") {
    std::string cfg_path = d.dir + "/badaddr.toml";
    live_config(cfg_path, data_port, position_port, "/dev/null");
    std::ifstream in(cfg_path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("\"127.0.0.1\""), 11, "\"127.0.0.300\"");
    std::ofstream(cfg_path) << text;
    const Child c = spawn(cfg_path, d.dir + "/badaddr");
    const std::string said = read_until(c.err, "\n\n\n");
    close(c.err);
    CHECK(wait_exit(c.pid) != 0);
    CHECK(said.find("127.0.0.300") != std::string::npos);
    CHECK(said.find("init complete") == std::string::npos);
  }
}
