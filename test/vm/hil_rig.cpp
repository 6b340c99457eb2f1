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
#include "test/support/child_process.hpp"
#include "test/vm/can_record_process.hpp"
#include "test/vm/hil_rig_detail.hpp"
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

}  // namespace

namespace detail {

const hal::replay::ReplayFeed& selected_feed() {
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

}  // namespace detail

using detail::selected_feed;
using detail::sleep_until_mono;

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

std::size_t drive_ins_frames() { return selected_feed().ins_frames().size(); }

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

InsLine ins_line() {
  const char* env = std::getenv("TERRASTAT_BENCHVM_PAIR");
  const std::string pair = env != nullptr ? env : "";
  const std::size_t colon = pair.find(':');
  REQUIRE(colon != std::string::npos);  // tools/benchvm/run.sh names the pair's two ends
  return {pair.substr(colon + 1), pair.substr(0, colon)};
}

Child spawn(const std::vector<std::string>& argv, const std::string& stdout_path) {
  const vm::ExecArgv args(argv);  // before fork: the child may not allocate
  int p[2];
  // Close-on-exec: a later child must not inherit this one's read end (the write end is
  // dup2'd onto the child's stderr, which clears the flag there).
  REQUIRE(pipe2(p, O_CLOEXEC) == 0);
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
    const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    vm::exec_child(args, out, p[1]);
  }
  close(p[1]);
  return {pid, p[0]};
}

std::string read_until(int fd, const std::string& what, double timeout_s, std::string& said) {
  (void)test::read_until(fd, what, timeout_s, said);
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

int wait_exit(pid_t pid, double timeout_s) { return test::wait_exit(pid, timeout_s); }

TimeNs realtime_ns() { return vm::realtime_now_ns(); }

bool step_realtime(TimeNs delta_ns) {
  const TimeNs t = realtime_ns() + delta_ns;
  const timespec ts{static_cast<time_t>(t / kNsPerS), static_cast<long>(t % kNsPerS)};
  return clock_settime(CLOCK_REALTIME, &ts) == 0;
}

ChildGuard::~ChildGuard() {
  if (pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
}

}  // namespace terrastat::test::hil
