#include "test/firmware/live_rig.hpp"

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
#include "tools/sim/wire_writer.hpp"

namespace terrastat::test::live {
TimeNs realtime_now() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * terrastat::kNsPerS + ts.tv_nsec;
}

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

// The default configuration, a 100 m global extent (a fast checkpoint), and live input: the
// shipped [lidar] section is replaced by the test's.
std::string live_config(const std::string& path, std::uint16_t data_port,
                        std::uint16_t position_port, const std::string& device,
                        const LidarKeys& keys) {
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

Child spawn(const std::string& cfg, const std::string& out) {
  return spawn_with_stderr(
      {TERRASTATD_PATH, "--config", cfg, "--out", out, "--allow-non-rt", "--no-progress"});
}

std::string read_until(int fd, const std::string& what) {
  std::string said;
  (void)terrastat::test::read_until(fd, what, 60.0, said);
  return said;
}

int wait_exit(pid_t pid) { return terrastat::test::wait_exit(pid, 20.0); }

// The NovAtel frames into the pty at their own pace from `t0` (a full pty buffer: retry).
void feed_ins(terrastat::test::PtyPair& pty, const terrastat::hal::replay::ReplayFeed& feed,
              Clock::time_point t0, InsSilence* silence) {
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

// terrastatd live on loopback and a pty; the INS stream is left out when !with_ins.
LiveOutcome run_live(const std::string& name, bool with_ins, const LidarKeys& keys,
                     const LiveDrive& d, InsSilence* silence) {
  terrastat::hal::replay::ReplayFeed feed;
  std::string err;
  REQUIRE(feed.load(d.pcap, d.ins, std::size_t{1} << 30U, &err));
  terrastat::test::PtyPair pty;
  REQUIRE(pty.ok());
  const auto ports = free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t data_port = ports[0];
  const std::uint16_t position_port = ports[1];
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

}  // namespace terrastat::test::live
