// terrastatd in live mode (--config alone) as a process (the rig: live_rig.hpp): the Velodyne
// packets of a simulated drive sent over loopback UDP by the HAL replayer, the drive's NovAtel
// stream written into a pseudo-terminal whose slave terrastatd opens as its INS serial port, both
// paced at 1x on their own data clocks; then SIGTERM. The lidar's times come from the
// packets' top-of-hour stamps resolved against the kernel receive stamps, the INS's from
// the logs, and the executive's clock from the INS clock mapping, so poses cover scans only
// if every clock conversion is right. No timing is asserted.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "test/firmware/live_rig.hpp"
#include "test/support/summary_counts.hpp"

using namespace terrastat::test::live;  // NOLINT(google-build-using-namespace)
using terrastat::TimeNs;
using terrastat::test::count_before;
using terrastat::test::slurp;

TEST_CASE("terrastatd live: loopback UDP and a pty INS line map the drive", "[firmware][live]") {
  const TimeNs before_rt = realtime_now();
  const LiveOutcome r = run_live("live", true);
  const TimeNs after_rt = realtime_now();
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
  // The cost log is stamped on the host's CLOCK_REALTIME live, as a kernel stamps a bus
  // frame: every status frame within the run's wall-clock window, in order, one a 100 ms
  // cycle. (Stamped on the data's clock, as a replay's is, they fell behind the window by
  // the drive's age once the INS clock mapping took over, then advanced by bus time alone.)
  const auto status = status_frames(live_drive().dir + "/live/cost.candump");
  REQUIRE(status.size() > 10);
  CHECK(status.front().realtime_ns >= before_rt);
  CHECK(status.back().realtime_ns <= after_rt);
  bool ordered = true;
  for (std::size_t i = 1; i < status.size(); ++i) {
    ordered = ordered && status[i].realtime_ns >= status[i - 1].realtime_ns;
  }
  CHECK(ordered);
  // The cycles' span: (n - 1) periods, less what a loaded host's late releases take off
  // the first and last (half the span is plenty of margin; compressed stamps were ~1 %).
  const TimeNs span = status.back().realtime_ns - status.front().realtime_ns;
  CHECK(span >= static_cast<TimeNs>(status.size() - 1) * 50 * terrastat::kNsPerMs);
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
  // Judged in the frames' order, one status frame a 100 ms cycle (the log's stamps are
  // CLOCK_REALTIME, firmware/host_clock.hpp, but the silence is known here by the frames'
  // order only). The silence's stretch is the first InsStale after the output was first
  // valid: the frames before that may say InsStale too, when the first cost cycles ran before
  // the INS's first frames were in (a loaded host's start; seen once in a ctest run, a single
  // stale frame before any valid one).
  const auto valid = [](const StatusAt& s) { return s.info.state == OutputState::valid; };
  const auto first_valid = std::find_if(status.begin(), status.end(), valid);
  // The control: valid before the fault, within the first second (10 cycles) of the run.
  REQUIRE(first_valid != status.end());
  CHECK(first_valid - status.begin() <= 10);
  const auto first = std::find_if(first_valid, status.end(), ins_stale);
  REQUIRE(first != status.end());
  const auto after = std::find_if_not(first, status.end(), ins_stale);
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
  const auto ports = terrastat::test::free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t data_port = ports[0];
  const std::uint16_t position_port = ports[1];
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
