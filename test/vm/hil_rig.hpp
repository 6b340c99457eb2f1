#pragma once
// The HIL rig inside the bench VM (docs/hil.md): terrastatd as a process against the guest's
// real kernel paths, and the test's side of each wire: the NovAtel stream into one end
// of the VM's null-modem pair of 8250 UARTs, the Velodyne capture over loopback UDP at 1x
// (hal/velodyne replayer), the gpio-sim lines driven and read through sysfs, terrastat
// can-record recording vcan0, and the bus log read back through the receiver library
// (core/cancost/rx). Test code: allocates freely.
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "core/common/time.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/velodyne/replayer.hpp"
#include "test/support/free_udp_port.hpp"
#include "test/vm/can_record_process.hpp"

namespace terrastat::test::hil {

// The drive hil_drive wrote on the host (next to this binary: hil-drive/).
struct Drive {
  std::string pcap;
  std::string ins;
};
// hil_run.sh writes two: "hil-drive" (6 m, 3 s of lidar, 4 s of INS: every scenario) and
// "hil-drive-long" (18 m, 9 s of lidar, 10 s of INS: the 5 s INS silence). A scenario
// selects one before it starts (default the first); the feeders and feed_times() follow.
void select_drive(const std::string& folder);
const Drive& drive();
std::size_t drive_ins_frames();  // the INS messages in it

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

using terrastat::test::free_udp_ports;  // test/support/free_udp_port.hpp
// The INS line: the bench VM's null-modem pair of 8250s (TERRASTAT_BENCHVM_PAIR), lossless
// however slowly the guest drains it (docs/benchvm.md). terrastatd reads one end, the
// feeder writes the other.
struct InsLine {
  std::string firmware_end;
  std::string feeder_end;
};
InsLine ins_line();

struct Child {
  pid_t pid = -1;
  int err = -1;  // its stderr (a pipe)
};
Child spawn(const std::vector<std::string>& argv, const std::string& stdout_path = "/dev/null");
// Reads the child's stderr until `what` appears, it closes, or timeout_s passes.
std::string read_until(int fd, const std::string& what, double timeout_s, std::string& said);
// terrastatd (or any child) started with `argv` and awaited until its stderr says "init
// complete" (120 s at most); `said` holds what it said. A child that does not get there is
// killed and the test fails with its words. The caller guards the pid (ChildGuard).
Child start_daemon(const std::vector<std::string>& argv, std::string& said,
                   const std::string& stdout_path = "/dev/null");
// Exit code, or -1 (killed after timeout_s, or ended by a signal).
int wait_exit(pid_t pid, double timeout_s);

TimeNs realtime_ns();
// CLOCK_REALTIME stepped by delta_ns (clock_settime; fault 7). False: refused.
bool step_realtime(TimeNs delta_ns);

// Feeders, each on its own thread, paced on the data's clock from t0 (CLOCK_MONOTONIC):
// the INS frames into the feeder's end of the INS line, the capture's datagrams to 127.0.0.1 (stop
// early: `stop`).
struct FeedTimes {
  TimeNs first_ins_gps = 0;
  TimeNs first_pcap_gps = 0;  // the first datagram's capture time on the GPS clock
  TimeNs last_pcap_gps = 0;
  TimeNs last_ins_gps = 0;
  TimeNs lidar_start_realtime = 0;  // when the replayer began sending
};
FeedTimes feed_times();
// Faults the INS feeder injects (issue 12 faults 1-3), switched by the test's main thread
// while it runs, so each is held until terrastatd has been seen to act on it: `silent`,
// frames due are not sent (the receiver silent); `bad`, frames carry INS status
// `bad_status` (CRC recomputed: a well-formed log of a receiver that lost its solution);
// `corrupt`, every byte sent is XOR-ed with a random non-zero value with probability
// corrupt_fraction (fixed seed: the same draws every run).
struct InsFaults {
  std::atomic<bool> silent{false};
  std::atomic<bool> bad{false};
  std::atomic<bool> corrupt{false};
  std::uint32_t bad_status = 1;  // INS_ALIGNING
  double corrupt_fraction = 0.01;
};
struct InsFed {
  std::atomic<std::uint64_t> frames_sent{0};
  std::atomic<std::uint64_t> frames_silenced{0};
  std::atomic<std::uint64_t> frames_bad_status{0};
  std::atomic<std::uint64_t> frames_corrupted{0};  // frames with at least one corrupted byte
  std::atomic<std::uint64_t> bytes_corrupted{0};
  std::atomic<TimeNs> last_frame_mono{0};    // when the last frame was due
  std::atomic<std::uint64_t> bytes_sent{0};  // written into the UART
  std::atomic<TimeNs> max_late_ns{0};        // the feeder's worst lateness behind its schedule
};
void feed_ins(const std::string& device, TimeNs t0_mono, std::atomic<bool>& stop,
              InsFaults* faults = nullptr, InsFed* fed = nullptr);
void feed_lidar(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                FeedTimes& times, std::uint64_t max_datagrams = 0);
// The same through a lossy network (issue 12 fault 5): `net` gives the replayer's faults and
// source (loss, reorder, duplicate, seed, source address and port); what it did goes to *sent.
void feed_lidar_through(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                        FeedTimes& times, const hal::velodyne::ReplayConfig& net,
                        hal::velodyne::ReplayStats* sent);
// Another host's traffic to the sensor's data port (fault 6): the drive's data datagrams,
// read once, sent round and round from source_ip:source_port (0: ephemeral) at `speed`
// times the capture's packet rate until `stop`; each datagram sent is added to *sent.
void flood_lidar(std::uint16_t data_port, std::uint32_t source_ip, std::uint16_t source_port,
                 double speed, std::atomic<bool>& stop, std::atomic<std::uint64_t>* sent);

// The bus recorded as a candump -L log: `terrastat can-record vcan0` (test/vm/
// can_record_process.hpp; no can-utils, so the same in both guests), SCHED_FIFO 85 on the
// harness's CPU, started and confirmed (a marker frame seen in the log; a recorder that
// does not start fails the test). stop(): SIGTERM, every frame queued by then written; a
// recorder that did not exit 0 is a failed check.
struct Candump {
  std::string path;
  vm::CanRecordProcess recorder;
  bool start(const std::string& file);
  void stop();
};

// Feeder threads joined if the test leaves early (a REQUIRE): a joinable std::thread
// destroyed would end the whole binary (std::terminate) and lose every later case.
struct JoinAtExit {
  std::atomic<bool>& stop;
  std::vector<std::thread*> threads;
  JoinAtExit(std::atomic<bool>& s, std::vector<std::thread*> t) : stop(s), threads(std::move(t)) {}
  JoinAtExit(const JoinAtExit&) = delete;
  JoinAtExit& operator=(const JoinAtExit&) = delete;
  JoinAtExit(JoinAtExit&&) = delete;
  JoinAtExit& operator=(JoinAtExit&&) = delete;
  ~JoinAtExit() {
    stop.store(true);
    for (std::thread* t : threads) {
      if (t->joinable()) {
        t->join();
      }
    }
  }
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

// The platform's wake-up latency during a run (test/firmware/threaded_replay_test.cpp's
// method): one SCHED_FIFO thread per CPU above every task (priority 95) on 2 ms absolute
// releases; finish() returns the worst lateness (-1: SCHED_FIFO refused). A stall of the
// vCPU or the host shows here whatever terrastatd does, since nothing of it runs above.
class PlatformProbe {
 public:
  PlatformProbe();
  PlatformProbe(const PlatformProbe&) = delete;
  PlatformProbe& operator=(const PlatformProbe&) = delete;
  PlatformProbe(PlatformProbe&&) = delete;
  PlatformProbe& operator=(PlatformProbe&&) = delete;
  ~PlatformProbe();
  TimeNs finish();

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
  std::vector<TimeNs> worst_;
};

// The status frames on vcan0 as the vehicle controller sees them, live, on their own
// SCHED_FIFO 90 thread (the bus's other node): each decoded by the receiver library, and
// the map-valid line read right after it arrived (ready_after). The inhibit check needs
// the order, not a time: the firmware drops the line before it sends the frame that says
// inhibited, so a read after that frame sees it low on any platform. vcan0 going down is
// survived (the socket stays bound). Test code: allocates; the lists behind a mutex.
struct LiveStatus {
  TimeNs mono_ns = 0;          // received (CLOCK_MONOTONIC)
  TimeNs kernel_rt_ns = 0;     // the kernel's receive stamp (CLOCK_REALTIME): ~ when sent
  TimeNs read_done_ns = 0;     // the map-valid read finished (CLOCK_MONOTONIC)
  TimeNs read_done_rt_ns = 0;  // the same on CLOCK_REALTIME
  bool ready_after = false;    // the map-valid line then
  cancost::rx::StatusInfo info;
};
class BusWatch {
 public:
  BusWatch() = default;
  BusWatch(const BusWatch&) = delete;
  BusWatch& operator=(const BusWatch&) = delete;
  BusWatch(BusWatch&&) = delete;
  BusWatch& operator=(BusWatch&&) = delete;
  ~BusWatch() { stop(); }
  bool start(std::uint32_t status_id = 0x600);
  void stop();
  [[nodiscard]] std::vector<LiveStatus> seen() const;
  [[nodiscard]] std::size_t count() const;
  // Waits until a status frame at index >= from satisfies `pred`; its index, or -1 after
  // timeout_s.
  template <class Pred>
  long wait_for(std::size_t from, Pred pred, double timeout_s) const {
    const TimeNs end = now_mono() + static_cast<TimeNs>(timeout_s * 1e9);
    while (now_mono() < end) {
      const std::vector<LiveStatus> s = seen();
      for (std::size_t i = from; i < s.size(); ++i) {
        if (pred(s[i])) {
          return static_cast<long>(i);
        }
      }
      nap();
    }
    return -1;
  }

 private:
  static TimeNs now_mono();
  static void nap();
  void run();
  mutable std::mutex mutex_;
  std::vector<LiveStatus> seen_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  hal::CanSocket sock_;
  std::uint32_t id_ = 0x600;
};

// Voluntary context switches of terrastatd's thread named `comm` (one per job that sleeps
// to its next release), or -1: how the test knows a task ran, counted in its own jobs.
long long thread_switches(pid_t pid, const std::string& comm);

// Reads candump -L logs, in order (marker and foreign frames skipped), through the receiver.
// fd: the log carries the CAN FD layout (identifiers base + 8 .. + 11).
BusLog read_bus_log(const std::vector<std::string>& paths, std::uint32_t base_id = 0x600,
                    bool fd = false);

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
    "[tasks.cost_tx]\ncpu = 0\n"
    // A healthy map job ran 3.1 s on the emulated guest (the ECU's 0.2 s stop bound then
    // left its thread behind: exit 1, no maps saved -- a HIL failure).
    "[executive]\nstop_timeout_s = 20.0\n";

}  // namespace terrastat::test::hil
