#pragma once
// The host's live rig for terrastatd (live_test.cpp): a simulated drive in wire formats,
// terrastatd started as a process with --config alone, its Velodyne packets sent over
// loopback UDP by the HAL replayer and its NovAtel stream written into a pseudo-terminal
// whose slave terrastatd opens as its INS serial port, both paced at 1x on their own data
// clocks, then SIGTERM. Test code: allocates, blocks, REQUIREs on failure.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "core/common/time.hpp"
#include "hal/replay/replay_feed.hpp"
#include "test/ins/pty_pair.hpp"
#include "test/support/child_process.hpp"
#include "test/support/free_udp_port.hpp"

namespace terrastat::test::live {

using Clock = std::chrono::steady_clock;

struct LiveDrive {
  std::string dir;
  std::string pcap;
  std::string ins;
};

// What a live run's [lidar] section says beyond its ports.
struct LidarKeys {
  std::string sensor_address = "127.0.0.1";  // the replayer sends from 127.0.0.1
  std::string interface = "lo";              // SO_BINDTODEVICE (unprivileged since Linux 5.7)
};

using Child = ChildProcess;  // test/support/child_process.hpp

// INS frames withheld: those in [from_s, to_s) of the stream's own time; when the first
// was withheld and the first after it sent (CLOCK_REALTIME, the CAN log's clock).
struct InsSilence {
  double from_s = -1.0;
  double to_s = -1.0;
  TimeNs began_realtime = 0;
  TimeNs ended_realtime = 0;
};

struct LiveOutcome {
  int exit_code = -1;
  std::string stderr_text;
  std::string summary;
};

// The status frames of a cost-cell candump log, decoded by the receiver library as the
// vehicle controller would: when each was logged (CLOCK_REALTIME), its state and reasons.
struct StatusAt {
  TimeNs realtime_ns = 0;
  cancost::rx::StatusInfo info;
};

// A drive of `length_m` at 2 m/s starting at the host's present GPS time, in a fresh
// /tmp folder: the lidar's top-of-hour stamps resolve only within 30 minutes of the receive
// stamp (the shared fixture's fixed date would not).
LiveDrive make_drive(double length_m);
// The 3 m drive most cases share (1.5 s of lidar, 2.5 s of INS), made once.
const LiveDrive& live_drive();
// CLOCK_REALTIME now (the CAN log's clock live).
TimeNs realtime_now();
using terrastat::test::free_udp_ports;  // test/support/free_udp_port.hpp
// The default configuration, a 100 m global extent (a fast checkpoint), no CAN socket
// (cells to OUT/cost.candump), and live input: the shipped [lidar] and [ins] sections
// replaced by the test's. Written to `path`, which is returned.
std::string live_config(const std::string& path, std::uint16_t data_port,
                        std::uint16_t position_port, const std::string& device,
                        const LidarKeys& keys = {});
// terrastatd --config cfg --out out --allow-non-rt --no-progress, its stderr a pipe.
Child spawn(const std::string& cfg, const std::string& out);
// The child's stderr read until `what` appears or it closes (60 s at most).
std::string read_until(int fd, const std::string& what);
// Exit code, or -1 (killed after 20 s, or ended by a signal).
int wait_exit(pid_t pid);
// The NovAtel frames into the pty at their own pace from `t0`, those in `silence` withheld.
void feed_ins(PtyPair& pty, const hal::replay::ReplayFeed& feed, Clock::time_point t0,
              InsSilence* silence = nullptr);
// terrastatd live on loopback and a pty from `d`, into d.dir/name; the INS stream left out
// when !with_ins.
LiveOutcome run_live(const std::string& name, bool with_ins, const LidarKeys& keys = {},
                     const LiveDrive& d = live_drive(), InsSilence* silence = nullptr);
// The status frames of OUT/cost.candump as the receiver library decodes them.
std::vector<StatusAt> status_frames(const std::string& candump_path);

}  // namespace terrastat::test::live
