// The watchdog gate wired to the real monitor on the threaded executive: a stuck task
// withholds the pings. Its own executable (label rt, run serially, off under the
// sanitizers) like the stuck-task test it borrows the fault injection from: whether a task
// is late depends on real-time scheduling, which a loaded or instrumented build disturbs.
#include <poll.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cstddef>
#include <string>
#include <thread>
#include <vector>

#include "config/config.hpp"
#include "firmware/daemon_run.hpp"
#include "firmware/sd_notify.hpp"
#include "firmware/task_set.hpp"
#include "test/firmware/notify_support.hpp"
#include "test/firmware/wire_fixture.hpp"

using terrastat::firmware::SdNotifier;
using terrastat::test::count_prefix;
using terrastat::test::Listener;
using terrastat::test::scratch_socket;
using terrastat::test::starts_with;

// The gate wired to the real monitor: a map job stalled for 300 ms (the fault injection of
// the stuck-task test) is late at several 50 ms due times, so those pings are withheld and
// the health line lists the map task among the late ones; pings come before and after. The miss
// bound is set out of reach, so what withholds them is the late task alone.
TEST_CASE("a stuck map job withholds the watchdog ping and names the late task",
          "[firmware][notify][threaded]") {
  auto loaded = terrastat::config::load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(loaded.error.empty());
  terrastat::firmware::RunOptions o;
  o.pcap_path = terrastat::test::wire_drive().pcap;
  o.ins_path = terrastat::test::wire_drive().ins;
  o.allow_non_rt = true;
  o.pipeline = loaded.config.firmware.pipeline;
  o.tasks = terrastat::firmware::task_params(loaded.config.firmware.tasks);
  o.stall_map_job = 50;  // 0.5 s in
  o.stall_map_ns = 300 * terrastat::kNsPerMs;
  o.watchdog_max_misses = 1000000;
  const std::string path = scratch_socket("stuck");
  Listener l(path);
  SdNotifier n;
  REQUIRE(n.open(path, "100000", "").empty());
  o.notify = &n;
  // systemd reads as messages come: so does the test (the socket's queue is short).
  std::vector<std::string> m;
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done.load()) {
      pollfd pfd{l.fd(), POLLIN, 0};
      (void)::poll(&pfd, 1, 10);
      for (std::string& x : l.drain()) {
        m.push_back(std::move(x));
      }
    }
  });
  const terrastat::firmware::RunReport rep = terrastat::firmware::run_daemon(o);
  done.store(true);
  reader.join();
  for (std::string& x : l.drain()) {
    m.push_back(std::move(x));
  }
  REQUIRE(rep.error.empty());
  CHECK(n.counts().queue_full == 0);
  REQUIRE(m.size() >= 3);
  CHECK(starts_with(m.front(), "READY=1"));
  CHECK(starts_with(m.back(), "STOPPING=1"));
  // Every withheld ping says which tasks were late; the stall's name the map task, and pings
  // come before and after those. Other
  // intervals may be withheld too, naming other tasks, where the platform wakes a task late
  // (a shared VM without PREEMPT_RT: the threaded replay test measures that latency).
  std::size_t first_withheld = m.size();
  std::size_t last_withheld = 0;
  std::size_t naming_map = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (starts_with(m[i], "STATUS=UNHEALTHY")) {
      CAPTURE(m[i]);
      const auto list = m[i].find("tasks late:");
      REQUIRE(list != std::string::npos);
      if ((m[i] + " ").find(" map ", list) != std::string::npos) {
        ++naming_map;
        first_withheld = std::min(first_withheld, i);
        last_withheld = i;
      }
    }
  }
  CHECK(naming_map >= 1);
  INFO(rep.watchdog_pings << " pings, " << rep.watchdog_withheld << " withheld");
  CHECK(rep.watchdog_withheld >= 1);
  REQUIRE(first_withheld < m.size());
  CHECK(count_prefix({m.begin(), m.begin() + static_cast<std::ptrdiff_t>(first_withheld)},
                     "WATCHDOG=1") >= 1);  // healthy before the stall
  CHECK(count_prefix({m.begin() + static_cast<std::ptrdiff_t>(last_withheld), m.end()},
                     "WATCHDOG=1") >= 1);  // and again after it
  CHECK(rep.watchdog_pings == count_prefix(m, "WATCHDOG=1"));
}
