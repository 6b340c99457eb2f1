#pragma once
// The HIL rig inside the bench VM (docs/hil.md): terrastatd as a process against the guest's
// real kernel paths, and the test's side of each wire: the NovAtel stream into the second
// 8250 UART, the Velodyne capture over loopback UDP at 1x (hal/velodyne replayer), the
// gpio-sim lines driven and read through sysfs, candump -L recording vcan0, and the bus log
// read back through the receiver library (core/cancost/rx). Test code: allocates freely.
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "core/common/time.hpp"
#include "hal/can/candump_log.hpp"

namespace terrastat::test::hil {

// The drive hil_drive wrote on the host (next to this binary: hil-drive/).
struct Drive {
  std::string pcap;
  std::string ins;
};
const Drive& drive();

// A scratch folder in the guest's RAM (TMPDIR), fresh per call.
std::string scratch(const std::string& name);

// gpio-sim line `offset` of the chip init.sh made: its sysfs folder (value, pull).
std::string sim_line(unsigned offset);
inline constexpr unsigned kEstopIn = 0;  // the inhibit role's line
inline constexpr unsigned kPpsIn = 1;
inline constexpr unsigned kHeartbeatOut = 2;
inline constexpr unsigned kReadyOut = 3;       // the map-valid role's line
bool drive_input(unsigned offset, bool high);  // false: the sysfs write failed
bool read_output(unsigned offset);

// The shipped configuration made for the VM: a 100 m global extent and small tile pools
// (512 MiB of guest RAM under mlockall), live input on loopback UDP and the UART, the CAN
// output on vcan0, the GPIO roles on gpio-sim; `extra` appended verbatim. light: the
// pipeline made light enough for the emulated CPU (about 50x slower than the host here):
// the paper's step detector (an order cheaper than fine_step) and whole revolutions as
// scans (10 traversability updates a second instead of 100). Same code paths, less work.
std::string write_config(const std::string& path, std::uint16_t data_port,
                         std::uint16_t position_port, const std::string& extra = "",
                         bool light = true);

std::uint16_t free_udp_port();
std::string uart_device();

struct Child {
  pid_t pid = -1;
  int err = -1;  // its stderr (a pipe)
};
Child spawn(const std::vector<std::string>& argv, const std::string& stdout_path = "/dev/null");
// Reads the child's stderr until `what` appears, it closes, or timeout_s passes.
std::string read_until(int fd, const std::string& what, double timeout_s, std::string& said);
// Exit code, or -1 (killed after timeout_s, or ended by a signal).
int wait_exit(pid_t pid, double timeout_s);

TimeNs realtime_ns();

// Feeders, each on its own thread, paced on the data's clock from t0 (CLOCK_MONOTONIC):
// the INS frames into the UART, the capture's datagrams to 127.0.0.1 (stop early: `stop`).
struct FeedTimes {
  TimeNs first_ins_gps = 0;
  TimeNs first_pcap_gps = 0;  // the first datagram's capture time on the GPS clock
  TimeNs last_pcap_gps = 0;
  TimeNs last_ins_gps = 0;
  TimeNs lidar_start_realtime = 0;  // when the replayer began sending
};
FeedTimes feed_times();
void feed_ins(const std::string& device, TimeNs t0_mono, std::atomic<bool>& stop);
void feed_lidar(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                FeedTimes& times, std::uint64_t max_datagrams = 0);

// candump -L vcan0 into a file, started and confirmed (a marker frame seen) or skipped.
struct Candump {
  pid_t pid = -1;
  std::string path;
  Candump() = default;
  Candump(const Candump&) = delete;
  Candump& operator=(const Candump&) = delete;
  ~Candump() { stop(); }
  bool start(const std::string& file);
  void stop();
};

// A child process killed (SIGKILL) and reaped if the test leaves early.
struct ChildGuard {
  pid_t& pid;
  ~ChildGuard();
};

// Status frames and commits of a bus log as the receiver library saw them.
struct StatusSeen {
  TimeNs realtime_ns = 0;
  cancost::rx::StatusInfo info;
};
struct CommitSeen {
  TimeNs realtime_ns = 0;
  cancost::rx::RegionHeader header;
  std::vector<std::uint8_t> codes;  // i fastest
  std::int64_t cycle_worst_ns = 0;  // worst-case bus time from its status frame to it
};
struct BusLog {
  std::vector<hal::CandumpRecord> frames;
  std::vector<StatusSeen> status;
  std::vector<CommitSeen> commits;
  std::vector<TimeNs> cell_frames;  // stamps of every cell frame
  cancost::rx::RxCounters counters;
  std::int64_t worst_ns_total = 0;  // worst-case bus time of our frames
};
// The harness stands for the sensors and the bus's other nodes, which on a bench are their
// own hardware: on the VM's one emulated CPU its threads run SCHED_FIFO 90, above
// terrastatd's tasks (80 and below), or terrastatd's load would starve the very inputs it
// is judged on. Threads started after harness_realtime() inherit it; spawn() resets the
// children to SCHED_OTHER. False: SCHED_FIFO refused.
bool harness_realtime();
void harness_normal();
// harness_normal() when the scope ends (an early REQUIRE included).
class NormalAtExit {
 public:
  NormalAtExit() = default;
  NormalAtExit(const NormalAtExit&) = delete;
  NormalAtExit& operator=(const NormalAtExit&) = delete;
  NormalAtExit(NormalAtExit&&) = delete;
  NormalAtExit& operator=(NormalAtExit&&) = delete;
  ~NormalAtExit() { harness_normal(); }
};
// With two guest CPUs (hil_run.sh): the calling thread, and what it starts afterwards, on
// the last CPU; terrastatd's real-time tasks are pinned to CPU 0 (kVmTaskSet). False: one CPU.
bool harness_on_last_cpu();

// The kernel's threaded handlers of the GPIO edge interrupts (irq/N-<consumer>, SCHED_FIFO 50
// by default) raised to `priority`: below terrastatd's tasks (76..80) they wait until every
// task is idle, so an inhibit edge reached the monitor 23 s late on the saturated guest. On
// the ECU the same setting belongs to bring-up (docs/hil.md). Returns how many were raised.
int raise_gpio_irq_threads(int priority);

// The guest's own timer wake-up latency, as cyclictest measures it: a SCHED_FIFO thread
// at priority 80 sleeping to absolute 1 ms releases, the worst lateness over `wakeups`
// (nothing of terrastat running). -1: no SCHED_FIFO.
TimeNs platform_wakeup_latency_ns(int wakeups);

// Reads candump -L logs, in order (marker and foreign frames skipped), through the receiver.
BusLog read_bus_log(const std::vector<std::string>& paths, std::uint32_t base_id = 0x600);

// The VM's task set: the shipped periods at 1 ms cost most of an emulated CPU in wake-ups
// alone (TCG), starving every non-real-time thread; five times longer periods leave it room.
// The pipeline made light enough for the emulated CPU (about 50x slower than the host here):
// the paper's step detector (an order cheaper than fine_step) and whole revolutions as
// scans (10 traversability updates a second instead of 100). Same code paths, less work.
inline constexpr const char* kVmTaskSet =
    "[tasks.monitor]\nperiod_s = 0.005\nbudget_s = 0.001\ncpu = 0\n"
    "[tasks.lidar_rx]\nperiod_s = 0.005\nbudget_s = 0.004\ncpu = 0\n"
    "[tasks.ins_rx]\nperiod_s = 0.01\nbudget_s = 0.005\ncpu = 0\n"
    "[tasks.map]\nperiod_s = 0.02\nbudget_s = 0.016\ncpu = 0\n"
    "[tasks.cost_tx]\ncpu = 0\n";

}  // namespace terrastat::test::hil
