// `terrastat ins --can IF` against a real kernel (bench VM): the built binary watches vcan0
// while this test sends a known trajectory as INSPVACMP/INSPVASDCMP fast packets (the
// repository's INS CAN encoder, test/firmware/can_ins_script.hpp) from another CAN_RAW
// socket. The report must count every frame and solution and give the last fix; --json
// must carry the same. Negative controls: the same view on vcan2 (another bus) sees nothing
// and fails; lo is refused as not CAN.
#include <stdio.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/can/socketcan.hpp"
#include "test/firmware/can_ins_script.hpp"
#include "test/vm/vm_support.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::test::can_ins;

struct Result {
  int exit = -1;
  std::string out;
};

// Runs `terrastat ins ARGS 2>&1`; `on_ready` is called once the first line arrived (the
// view says it is reading, so its socket is bound), then the rest is read to the end.
template <typename F>
Result run_ins(const std::string& args, F on_ready) {
  const std::string cmd = std::string(TERRASTAT_BINARY) + " ins " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  Result r;
  char buf[4096];
  bool ready = false;
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
    r.out += buf;
    if (!ready) {
      ready = true;
      on_ready();
    }
  }
  const int status = ::pclose(p);
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

hal::CanSocket open_tx() {
  hal::CanSocket tx;
  hal::CanSocketOptions o;
  o.fd = false;
  o.error_frames = false;  // so the receivers of error frames on vcan0 are the view's only
  REQUIRE(tx.open("vcan0", o) == hal::CanOpenStatus::ok);
  return tx;
}

// Sockets on vcan0 that receive error frames, as the kernel lists them
// (/proc/net/can/rcvlist_err: one row "vcan0 <can_id> <mask> <function> <userdata> ..." per
// socket). The view asks for error frames, so its row appears when its socket is bound.
int error_receivers_on_vcan0() {
  std::ifstream in("/proc/net/can/rcvlist_err");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string device;
    std::string can_id;
    if (words >> device >> can_id && device == "vcan0" && can_id != "no") {
      ++n;
    }
  }
  return n;
}

// A message (5 frames) every 5 ms: the INS's 200 Hz, so no socket buffer overflows.
std::size_t send_paced(hal::CanSocket& tx, const std::vector<hal::CanFrame>& frames) {
  std::size_t sent = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    sent += tx.send(frames[i]) == hal::CanIo::ok ? 1U : 0U;
    if (i % 5 == 4) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  return sent;
}

}  // namespace

TEST_CASE("ins --can on vcan0 counts the encoder's frames and gives the fix", "[vm][can][cli]") {
  const auto traj = trajectory();
  const std::vector<hal::CanFrame> frames = can_frames(traj);
  hal::CanSocket tx = open_tx();
  std::size_t sent = 0;
  const Result r = run_ins("--can vcan0 --seconds 4", [&] { sent = send_paced(tx, frames); });
  INFO(r.out);
  CHECK(r.exit == 0);
  CHECK(sent == frames.size());
  CHECK(r.out.find("ins --can: reading vcan0") != std::string::npos);
  CHECK(r.out.find("ins --can: " + std::to_string(frames.size()) + " frames, " +
                   std::to_string(kSolutions) + " INS solutions") != std::string::npos);
  // The last fix, as the encoder's CMP steps keep it (7 decimals shown).
  CHECK(r.out.find("last fix: 45.3500199, -75.9199363 deg, 100.05 m, INS 3") != std::string::npos);
  CHECK(r.out.find("GPS week 2400, 216000.995 s") != std::string::npos);
  CHECK(r.out.find("drops: 0 in this second; 0 error frames, 0 fast-packet sequence errors") !=
        std::string::npos);
}

TEST_CASE("ins --can --json on vcan0 carries the totals and the fix", "[vm][can][cli]") {
  const auto traj = trajectory();
  const std::vector<hal::CanFrame> frames = can_frames(traj);
  hal::CanSocket tx = open_tx();
  // --json prints nothing until the end: send once the kernel lists the view's socket.
  const int before = error_receivers_on_vcan0();
  std::thread sender([&] {
    for (int i = 0; i < 400 && error_receivers_on_vcan0() == before; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    (void)send_paced(tx, frames);
  });
  const Result r = run_ins("--can vcan0 --seconds 4 --json", [] {});
  sender.join();
  INFO(r.out);
  CHECK(r.exit == 0);
  CHECK(r.out.find("\"ok\":true") != std::string::npos);
  CHECK(r.out.find("\"solutions\":" + std::to_string(kSolutions)) != std::string::npos);
  CHECK(r.out.find("\"frames\":" + std::to_string(frames.size())) != std::string::npos);
  CHECK(r.out.find("\"latitude_deg\":45.35001") != std::string::npos);
  CHECK(r.out.find("\"ins_status\":3") != std::string::npos);
}

TEST_CASE("ins --can: another bus sees nothing, lo is not CAN", "[vm][can][cli]") {
  const auto traj = trajectory();
  const std::vector<hal::CanFrame> frames = can_frames(traj);
  hal::CanSocket tx = open_tx();
  const Result other = run_ins("--can vcan2 --seconds 1.5", [&] {
    (void)send_paced(tx, std::vector<hal::CanFrame>(frames.begin(), frames.begin() + 100));
  });
  INFO(other.out);
  CHECK(other.exit == 1);
  CHECK(other.out.find("no INS solution arrived (0 frames") != std::string::npos);
  const Result lo = run_ins("--can lo", [] {});
  INFO(lo.out);
  CHECK(lo.exit == 1);
  CHECK(lo.out.find("not a CAN interface") != std::string::npos);
  const Result none = run_ins("--can nosuch0", [] {});
  CHECK(none.exit == 1);
  CHECK(none.out.find("no such network interface") != std::string::npos);
}
