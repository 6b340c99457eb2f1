// systemd's notification protocol without libsystemd: the watchdog gate's rule on
// hand-worked passes; the notifier against real unix datagram sockets (a path and the
// abstract namespace, no listener, a full queue, malformed variables, no allocation per
// send); and terrastatd as a process under a fake systemd: a socket the test binds, named in
// NOTIFY_SOCKET, with WATCHDOG_USEC set — READY=1 after "init complete", WATCHDOG=1
// repeating, STOPPING=1 last. Controls: without WATCHDOG_USEC no ping is sent, and without
// NOTIFY_SOCKET nothing is sent and the run still succeeds. A stuck task withholding the
// pings: notify_stuck_test.cpp.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "firmware/sd_notify.hpp"
#include "firmware/watchdog_gate.hpp"
#include "test/firmware/notify_support.hpp"
#include "test/firmware/wire_fixture.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/child_process.hpp"

using terrastat::firmware::SdNotifier;
using terrastat::firmware::WatchdogBeat;
using terrastat::firmware::WatchdogGate;

using terrastat::test::count_prefix;
using terrastat::test::Listener;
using terrastat::test::scratch_socket;
using terrastat::test::starts_with;

TEST_CASE("watchdog gate: a ping per healthy interval, withheld for a late task or misses",
          "[firmware][notify]") {
  WatchdogGate g;
  g.start(100, 0, 1000, 7);  // interval 100 ns from t = 1000, 7 misses before the start
  CHECK(g.pass(1050, 7, 0) == WatchdogBeat::kNotDue);
  CHECK(g.pass(1099, 7, 0) == WatchdogBeat::kNotDue);
  CHECK(g.pass(1100, 7, 0) == WatchdogBeat::kPing);      // due, clean (the 7 are older)
  CHECK(g.pass(1150, 8, 0) == WatchdogBeat::kNotDue);    // a miss inside the next interval
  CHECK(g.pass(1200, 8, 0) == WatchdogBeat::kWithhold);  // ... withholds its ping
  CHECK(g.last_window_misses() == 1);
  CHECK(g.pass(1300, 8, 1) == WatchdogBeat::kWithhold);  // no miss, but a task late now
  CHECK(g.pass(1400, 8, 0) == WatchdogBeat::kPing);      // each interval judged on its own
  CHECK(g.pings() == 2);
  CHECK(g.withheld() == 2);
  // A monitor far behind (10 intervals): one verdict, then the grid restarts from now.
  CHECK(g.pass(2450, 8, 0) == WatchdogBeat::kPing);
  CHECK(g.pass(2549, 8, 0) == WatchdogBeat::kNotDue);
  CHECK(g.pass(2550, 8, 0) == WatchdogBeat::kPing);
  // A bound of 2 misses per interval: 2 pass, 3 do not.
  WatchdogGate b;
  b.start(100, 2, 0, 0);
  CHECK(b.pass(100, 2, 0) == WatchdogBeat::kPing);
  CHECK(b.pass(200, 5, 0) == WatchdogBeat::kWithhold);
  // Disabled (no WATCHDOG_USEC): never due.
  WatchdogGate off;
  off.start(0, 0, 0, 0);
  CHECK(off.pass(1'000'000'000, 0, 0) == WatchdogBeat::kNotDue);
}

TEST_CASE("sd_notify: datagrams to a path and to the abstract namespace, failures counted",
          "[firmware][notify]") {
  SECTION("path, with the watchdog interval at half of WATCHDOG_USEC") {
    const std::string path = scratch_socket("path");
    Listener l(path);
    SdNotifier n;
    CHECK(n.open(path, "200000", "").empty());
    REQUIRE(n.enabled());
    CHECK(n.watchdog_interval_ns() == 100'000'000);  // 200 ms / 2
    {
      terrastat::test::AllocationScope scope;
      CHECK(n.send("READY=1\nSTATUS=test"));
      CHECK(n.send("WATCHDOG=1"));
      CHECK(scope.count() == 0);
    }
    CHECK(l.drain() == std::vector<std::string>{"READY=1\nSTATUS=test", "WATCHDOG=1"});
    CHECK(n.counts().sent == 2);
  }
  SECTION("abstract namespace ('@')") {
    const std::string name = "@terrastat-notify-test-" + std::to_string(::getpid());
    Listener l(name);
    SdNotifier n;
    CHECK(n.open(name, "", "").empty());
    CHECK(n.watchdog_interval_ns() == 0);  // no WATCHDOG_USEC: no pings wanted
    CHECK(n.send("READY=1"));
    CHECK(l.drain() == std::vector<std::string>{"READY=1"});
    // Control: the same name as a path is another address, which nobody bound.
    SdNotifier as_path;
    CHECK(as_path.open("/" + name.substr(1), "", "").empty());
    CHECK_FALSE(as_path.send("READY=1"));
    CHECK(as_path.counts().no_listener == 1);
    CHECK(l.drain().empty());
  }
  SECTION("no listener, a full queue: counted, never fatal") {
    SdNotifier n;
    CHECK(n.open(scratch_socket("nobody"), "", "").empty());
    CHECK_FALSE(n.send("READY=1"));
    CHECK(n.counts().no_listener == 1);
    const std::string path = scratch_socket("full");
    Listener l(path);  // never read until the end
    SdNotifier f;
    CHECK(f.open(path, "", "").empty());
    int sent = 0;
    for (int i = 0; i < 100000 && f.counts().queue_full == 0; ++i) {
      sent += f.send("WATCHDOG=1") ? 1 : 0;
    }
    CHECK(f.counts().queue_full == 1);  // the first refusal ends the loop: it did not block
    CHECK(f.counts().sent == static_cast<std::uint64_t>(sent));
    CHECK(l.drain().size() == static_cast<std::size_t>(sent));
  }
  SECTION("malformed or foreign variables") {
    SdNotifier rel;
    CHECK(rel.open("relative.sock", "", "").find("neither a path nor") != std::string::npos);
    CHECK_FALSE(rel.enabled());
    CHECK_FALSE(rel.send("READY=1"));
    SdNotifier bad_usec;
    CHECK(bad_usec.open(scratch_socket("x"), "2s", "").find("WATCHDOG_USEC '2s'") !=
          std::string::npos);
    CHECK(bad_usec.enabled());  // notifications still go, without pings
    CHECK(bad_usec.watchdog_interval_ns() == 0);
    SdNotifier zero;
    CHECK_FALSE(zero.open(scratch_socket("x"), "0", "").empty());
    CHECK(zero.watchdog_interval_ns() == 0);
    // WATCHDOG_PID of another process: that process's watchdog, silently not ours.
    SdNotifier other;
    CHECK(other.open(scratch_socket("x"), "200000", std::to_string(::getpid() + 1)).empty());
    CHECK(other.watchdog_interval_ns() == 0);
    SdNotifier mine;
    CHECK(mine.open(scratch_socket("x"), "200000", std::to_string(::getpid())).empty());
    CHECK(mine.watchdog_interval_ns() == 100'000'000);
    SdNotifier off;
    CHECK(off.open("", "200000", "").empty());  // no NOTIFY_SOCKET: off, nothing to say
    CHECK_FALSE(off.enabled());
  }
}

namespace {

struct NotifiedRun {
  int exit_code = -1;
  std::string stderr_text;
  std::string summary;
  std::vector<std::string> messages;  // in arrival order
  bool ready_after_init = false;      // "init complete" had been read when READY=1 arrived
};

// The shipped configuration with a miss bound the shared machine cannot exceed: the gate's
// bound is tested above; here the protocol, on a machine whose non-real-time threads may
// miss deadlines.
std::string notify_config(const std::string& path) {
  std::ifstream in(TERRASTAT_DEFAULT_CONFIG);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "\n[executive]\nwatchdog_max_misses = 1000000\n";
  std::ofstream(path) << text;
  return path;
}

// terrastatd on the fixture's replay (threaded, 1x, 1 s of data) with the given variables
// (empty: unset), reading its stderr and the listener until it exits.
NotifiedRun run_notified(const std::string& name, const Listener& l, const std::string& socket,
                         const std::string& watchdog_usec) {
  const auto& d = terrastat::test::wire_drive();
  const std::string out = d.dir + "/" + name;
  const std::string cfg = notify_config(d.dir + "/" + name + ".toml");
  // The variables given (empty: unset); WATCHDOG_PID always unset.
  const terrastat::test::ChildProcess child = terrastat::test::spawn_with_stderr(
      {TERRASTATD_PATH, "--replay", d.pcap, "--ins", d.ins, "--config", cfg, "--out", out,
       "--allow-non-rt", "--no-progress", "--stop-after", "1.0"},
      {{"NOTIFY_SOCKET", socket}, {"WATCHDOG_USEC", watchdog_usec}, {"WATCHDOG_PID", ""}});
  const pid_t pid = child.pid;
  REQUIRE(fcntl(child.err, F_SETFL, O_NONBLOCK) == 0);
  NotifiedRun r;
  bool open_err = true;
  const auto t0 = std::chrono::steady_clock::now();
  while (open_err && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    pollfd fds[2] = {{child.err, POLLIN, 0}, {l.fd(), POLLIN, 0}};
    (void)::poll(fds, 2, 100);
    // stderr first: terrastatd writes "init complete" before it sends READY=1, so once the
    // datagram is readable the line is in the pipe and is read in this same round.
    // All of it (the pipe is non-blocking), so no line waits for a later round.
    if ((fds[0].revents & (POLLIN | POLLHUP)) != 0) {
      char buf[512];
      ssize_t n = 0;
      while ((n = read(child.err, buf, sizeof buf)) > 0) {
        r.stderr_text.append(buf, static_cast<std::size_t>(n));
      }
      open_err = n < 0 && errno == EAGAIN;  // 0: closed (the child exited)
    }
    for (std::string& m : l.drain()) {
      if (starts_with(m, "READY=1") && r.messages.empty()) {
        r.ready_after_init = r.stderr_text.find("init complete") != std::string::npos;
      }
      r.messages.push_back(std::move(m));
    }
  }
  close(child.err);
  int status = 0;
  waitpid(pid, &status, 0);
  for (std::string& m : l.drain()) {
    r.messages.push_back(std::move(m));
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream summary(out + "/summary.txt");
  r.summary.assign(std::istreambuf_iterator<char>(summary), std::istreambuf_iterator<char>());
  return r;
}

}  // namespace

TEST_CASE("terrastatd under a fake systemd: READY, repeated WATCHDOG, STOPPING last",
          "[firmware][notify][process]") {
  const std::string path = scratch_socket("daemon");
  Listener l(path);
  const NotifiedRun r = run_notified("notify", l, path, "100000");  // pings every 50 ms
  INFO(r.stderr_text);
  INFO(r.summary);
  CHECK(r.exit_code == 0);
  REQUIRE(r.messages.size() >= 2);
  CHECK(starts_with(r.messages.front(), "READY=1\nSTATUS=running"));
  CHECK(r.ready_after_init);
  CHECK(starts_with(r.messages.back(), "STOPPING=1\nSTATUS=stopping"));
  const std::size_t pings = count_prefix(r.messages, "WATCHDOG=1\nSTATUS=healthy");
  const std::size_t withheld = count_prefix(r.messages, "STATUS=UNHEALTHY");
  INFO(pings << " pings, " << withheld << " withheld");
  // 1 s of data at 50 ms: about 20 beats; a loaded machine may lose a few to lateness.
  CHECK(pings >= 3);
  CHECK(count_prefix(r.messages, "WATCHDOG=1") == pings);  // every ping carries its health
  CHECK(r.messages.size() == 2 + pings + withheld);        // nothing else was sent
  CHECK(r.summary.find("systemd: " + std::to_string(r.messages.size()) +
                       " notifications sent, 0 queue full, 0 no listener, 0 other errors") !=
        std::string::npos);
  CHECK(r.summary.find(std::to_string(pings) + " pings, " + std::to_string(withheld) +
                       " withheld") != std::string::npos);
  CHECK(r.summary.find(" 0 heap allocations after init complete") != std::string::npos);
}

TEST_CASE("terrastatd without WATCHDOG_USEC sends no ping; without NOTIFY_SOCKET nothing",
          "[firmware][notify][process]") {
  SECTION("abstract socket, no watchdog") {
    const std::string name = "@terrastat-notify-daemon-" + std::to_string(::getpid());
    Listener l(name);
    const NotifiedRun r = run_notified("notify-nowd", l, name, "");
    INFO(r.stderr_text);
    CHECK(r.exit_code == 0);
    REQUIRE(r.messages.size() == 2);
    CHECK(starts_with(r.messages[0], "READY=1"));
    CHECK(starts_with(r.messages[1], "STOPPING=1"));
    CHECK(count_prefix(r.messages, "WATCHDOG=1") == 0);
  }
  SECTION("no NOTIFY_SOCKET") {
    const std::string path = scratch_socket("silent");
    Listener l(path);  // bound, but not named to the child
    const NotifiedRun r = run_notified("notify-off", l, "", "100000");
    INFO(r.stderr_text);
    CHECK(r.exit_code == 0);
    CHECK(r.messages.empty());
    CHECK(r.summary.find("systemd: off (no NOTIFY_SOCKET)") != std::string::npos);
    CHECK(r.summary.find(" 0 heap allocations after init complete") != std::string::npos);
  }
}
