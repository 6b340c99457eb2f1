// `terrastat can-record` (tools/terrastat/can_recorder.hpp) against the guest's kernel, in
// either bench VM: the frames sent on vcan0 through the project's SocketCAN wrapper come
// back from its log, parsed by hal/can/candump_log, exactly and in order, with kernel
// stamps that never go back and fall inside the sender's own clock reads; frames on
// another bus are not in it; a stop mid-burst leaves whole lines; the kernel's drop count
// adds up with what was written; the bad cases fail with a message and harm no file. In
// the x86-64 guest, can-utils' candump records the same burst beside it: an independent
// implementation of the format and of the stamps.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/can/candump_log.hpp"
#include "hal/can/socketcan.hpp"
#include "test/vm/can_record_process.hpp"
#include "test/vm/vm_support.hpp"

using terrastat::TimeNs;
using terrastat::hal::CandumpRecord;
using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;
using terrastat::hal::CanOpenStatus;
using terrastat::hal::CanSocket;
using terrastat::hal::CanSocketOptions;
using terrastat::test::vm::CanRecordProcess;
using terrastat::test::vm::kRecordMarkerId;
using terrastat::test::vm::read_text;
using terrastat::test::vm::realtime_now_ns;
using terrastat::test::vm::run_to_end;

namespace {

std::string scratch(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = std::string(tmp != nullptr ? tmp : "/tmp") + "/can-record-" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void open_or_fail(CanSocket& s, const char* ifname, bool fd) {
  CanSocketOptions o;
  o.fd = fd;
  const CanOpenStatus st = s.open(ifname, o);
  INFO("open " << ifname << ": " << to_string(st) << " (errno " << s.last_errno() << ")");
  REQUIRE(st == CanOpenStatus::ok);
}

// Every kind the log format has: 11- and 29-bit ids, classic lengths 0..8, remote
// requests, FD lengths up to 64 with and without BRS. Contents from a fixed LCG.
std::vector<CanFrame> known_frames(std::size_t n) {
  std::vector<CanFrame> out;
  std::uint32_t x = 12345;
  auto next = [&x] {
    x = x * 1664525U + 1013904223U;
    return x >> 8U;
  };
  constexpr std::uint8_t kFdLengths[] = {0, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::size_t i = 0; i < n; ++i) {
    CanFrame f;
    f.extended = i % 3 == 1;
    f.id = f.extended ? next() & 0x1FFFFFFFU : next() % 0x7FFU;  // 0x7FF: the marker
    switch (i % 5) {
      case 0:
      case 1:
        f.len = static_cast<std::uint8_t>(next() % 9U);
        break;
      case 2:
        f.rtr = true;
        break;
      default:
        f.fd = true;
        f.brs = i % 2 == 0;
        f.len = kFdLengths[next() % 9U];
    }
    for (std::size_t b = 0; b < (f.rtr ? 0U : f.len); ++b) {
      f.data[b] = static_cast<std::uint8_t>(next());
    }
    out.push_back(f);
  }
  return out;
}

bool same_frame(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.extended != b.extended || a.fd != b.fd || a.rtr != b.rtr ||
      a.len != b.len || (a.fd && a.brs != b.brs)) {
    return false;
  }
  for (std::size_t i = 0; i < a.len && !a.rtr; ++i) {
    if (a.data[i] != b.data[i]) {
      return false;
    }
  }
  return true;
}

struct Parsed {
  std::vector<CandumpRecord> records;  // markers dropped
  std::size_t bad_lines = 0;
  bool ends_with_newline = true;
};

Parsed parse_log(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Parsed p;
  p.ends_with_newline = text.empty() || text.back() == '\n';
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    CandumpRecord r;
    if (!terrastat::hal::parse_candump_line(line, r)) {
      ++p.bad_lines;
    } else if (!(r.frame.id == kRecordMarkerId && !r.frame.extended)) {
      p.records.push_back(r);
    }
  }
  return p;
}

// The counts in the recorder's summary line on stderr: "... dropped N ...".
long long summary_count(const std::string& text, const std::string& label) {
  const auto at = text.find(label + " ");
  return at == std::string::npos ? -1 : std::stoll(text.substr(at + label.size() + 1));
}

// The recorder on vcan0 into DIR/bus.log, its stderr in DIR/stderr.txt; started and seen
// writing (a marker frame in the log), or the case fails.
void start_on_vcan0(CanRecordProcess& rec, const std::string& dir,
                    const std::vector<std::string>& extra = {}) {
  REQUIRE(rec.start(TERRASTAT_BINARY, "vcan0", dir + "/bus.log", extra, dir + "/stderr.txt"));
}

}  // namespace

TEST_CASE("can-record writes exactly the frames on its bus, in order, kernel-stamped",
          "[vm][can-record]") {
  const std::string dir = scratch("exact");
  CanRecordProcess rec;
  start_on_vcan0(rec, dir);
  CanSocket tx;
  CanSocket other;
  open_or_fail(tx, "vcan0", true);
  open_or_fail(other, "vcan2", false);
  const std::vector<CanFrame> sent = known_frames(600);
  const TimeNs before = realtime_now_ns();
  for (std::size_t i = 0; i < sent.size(); ++i) {
    REQUIRE(tx.send(sent[i]) == CanIo::ok);
    if (i % 50 == 0) {
      // Negative control: a frame on another bus, the same id and data: not recorded.
      CanFrame f = sent[i];
      f.fd = false;
      f.brs = false;
      f.len = std::min<std::uint8_t>(f.len, 8);
      REQUIRE(other.send(f) == CanIo::ok);
    }
  }
  const TimeNs after = realtime_now_ns();
  CHECK(rec.stop() == 0);
  const Parsed log = parse_log(dir + "/bus.log");
  INFO(read_text(dir + "/stderr.txt"));
  CHECK(log.bad_lines == 0);
  CHECK(log.ends_with_newline);
  REQUIRE(log.records.size() == sent.size());  // nothing lost, nothing from vcan2
  std::size_t mismatched = 0;
  TimeNs previous = 0;
  std::size_t backwards = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const CandumpRecord& r = log.records[i];
    mismatched += same_frame(r.frame, sent[i]) && std::string(r.ifname) == "vcan0" ? 0U : 1U;
    backwards += r.realtime_ns < previous ? 1 : 0;
    previous = r.realtime_ns;
  }
  CHECK(mismatched == 0);
  CHECK(backwards == 0);
  // The kernel stamps each frame inside the send call that queues it (vcan delivers on
  // transmit), so every stamp lies between the sender's realtime reads around the burst;
  // the log keeps microseconds (truncated), hence `before` truncated too.
  CHECK(log.records.front().realtime_ns >= before / 1000 * 1000);
  CHECK(log.records.back().realtime_ns <= after);
  const std::string err = read_text(dir + "/stderr.txt");
  CHECK(summary_count(err, "dropped") == 0);
  CHECK(summary_count(err, "read errors") == 0);
  CHECK(err.find("CLOCK_REALTIME") != std::string::npos);  // the clock domain it says
}

TEST_CASE("can-record keeps recording through link down and up, and counts it",
          "[vm][can-record]") {
  const std::string dir = scratch("link");
  CanRecordProcess rec;
  start_on_vcan0(rec, dir);
  CanSocket tx;
  open_or_fail(tx, "vcan0", false);
  CanFrame f;
  f.id = 0x101;
  f.len = 1;
  REQUIRE(tx.send(f) == CanIo::ok);
  REQUIRE(terrastat::test::vm::set_link_up("vcan0", false));
  CHECK(tx.send(f) == CanIo::link_down);  // refused: not on the bus, not in the log
  REQUIRE(terrastat::test::vm::set_link_up("vcan0", true));
  f.id = 0x102;
  REQUIRE(tx.send(f) == CanIo::ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the recorder reads both
  CHECK(rec.stop() == 0);
  const Parsed log = parse_log(dir + "/bus.log");
  REQUIRE(log.records.size() == 2);
  CHECK(log.records[0].frame.id == 0x101);
  CHECK(log.records[1].frame.id == 0x102);
  CHECK(summary_count(read_text(dir + "/stderr.txt"), "link down") >= 1);
}

TEST_CASE("can-record: a queue overflow is counted, and written + dropped = sent",
          "[vm][can-record]") {
  const std::string dir = scratch("drops");
  CanRecordProcess rec;
  // The smallest receive queue the kernel allows (a few frames), and the recorder stopped
  // (SIGSTOP) while a burst goes out: the queue overflows.
  start_on_vcan0(rec, dir, {"--rcvbuf", "1"});
  CanSocket tx;
  open_or_fail(tx, "vcan0", false);
  REQUIRE(kill(rec.pid(), SIGSTOP) == 0);
  constexpr std::uint32_t kBurst = 200;
  CanFrame f;
  f.len = 8;
  for (std::uint32_t i = 0; i < kBurst; ++i) {
    f.id = i;
    REQUIRE(tx.send(f) == CanIo::ok);  // vcan never refuses: the loss is the reader's queue
  }
  REQUIRE(kill(rec.pid(), SIGCONT) == 0);
  // The kernel reports its drop count with the next frame it queues: one more, after the
  // overflow, carries the total.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  f.id = kBurst;
  REQUIRE(tx.send(f) == CanIo::ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(rec.stop() == 0);
  const Parsed log = parse_log(dir + "/bus.log");
  const std::string err = read_text(dir + "/stderr.txt");
  INFO(err);
  const long long dropped = summary_count(err, "dropped");
  CHECK(dropped > 0);  // the control: the overflow did happen
  CHECK(static_cast<long long>(log.records.size()) + dropped == kBurst + 1);
  REQUIRE(!log.records.empty());
  CHECK(log.records.back().frame.id == kBurst);
  // What was written is in the order sent.
  for (std::size_t i = 1; i < log.records.size(); ++i) {
    CHECK(log.records[i].frame.id > log.records[i - 1].frame.id);
  }
}

TEST_CASE("can-record stopped mid-burst leaves only whole lines", "[vm][can-record]") {
  const std::string dir = scratch("stop");
  CanRecordProcess rec;
  start_on_vcan0(rec, dir);
  CanSocket tx;
  open_or_fail(tx, "vcan0", true);
  const std::vector<CanFrame> frames = known_frames(1000);
  std::vector<CanFrame> sent;  // those the kernel took (a full send queue may refuse some)
  sent.reserve(frames.size());
  std::thread sender([&] {
    for (const CanFrame& f : frames) {
      if (tx.send(f) == CanIo::ok) {
        sent.push_back(f);
      }
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const int rc = rec.stop();  // SIGINT's twin: SIGTERM while frames pour in
  sender.join();
  CHECK(rc == 0);
  const Parsed log = parse_log(dir + "/bus.log");
  CHECK(log.bad_lines == 0);
  CHECK(log.ends_with_newline);
  // A prefix of what was sent, frame for frame.
  REQUIRE(log.records.size() <= sent.size());
  std::size_t mismatched = 0;
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    mismatched += same_frame(log.records[i].frame, sent[i]) ? 0U : 1U;
  }
  CHECK(mismatched == 0);
}

TEST_CASE("can-record refuses a bad interface or an existing file, and harms nothing",
          "[vm][can-record]") {
  const std::string dir = scratch("bad");
  const std::string out = dir + "/out.txt";
  const std::string log = dir + "/never.log";
  CHECK(run_to_end({TERRASTAT_BINARY, "can-record", "nosuch9", "--out", log}, out, 10) == 1);
  CHECK(read_text(out).find("'nosuch9'") != std::string::npos);
  CHECK(::access(log.c_str(), F_OK) != 0);  // no file left for a bus that is not there
  CHECK(run_to_end({TERRASTAT_BINARY, "can-record", "a-name-over-15-chars", "--out", log}, out,
                   10) == 2);
  CHECK(::access(log.c_str(), F_OK) != 0);
  // An existing log is refused, untouched.
  const std::string kept = dir + "/kept.log";
  REQUIRE(terrastat::test::vm::write_text(kept, "(1.000000) vcan0 123#00\n"));
  CHECK(run_to_end({TERRASTAT_BINARY, "can-record", "vcan0", "--out", kept}, out, 10) == 1);
  CHECK(read_text(out).find("exists") != std::string::npos);
  CHECK(read_text(kept) == "(1.000000) vcan0 123#00");
}

#ifdef TERRASTAT_CANDUMP_REFERENCE
// can-utils' candump (x86-64 guest only: the host root's binaries) records the same burst
// beside can-record: the same lines, stamps included (both read the one kernel stamp the
// frame's skb carries, taken once as vcan delivered it), in the same order.
TEST_CASE("can-record and candump -L record the same log", "[vm][can-record]") {
  const std::string dir = scratch("candump");
  const std::string ref = dir + "/candump.log";
  const pid_t dump = fork();
  REQUIRE(dump >= 0);
  if (dump == 0) {
    const int o = open(ref.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, STDOUT_FILENO);
    execl("/usr/bin/candump", "candump", "-L", "-r", "2000000", "vcan0",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  CanRecordProcess rec;
  // The marker frames start() sends also reach candump: once can-record has one, wait for
  // candump to have one too, so both see the whole burst.
  start_on_vcan0(rec, dir);
  CanSocket tx;
  open_or_fail(tx, "vcan0", true);
  CanFrame marker;
  marker.id = kRecordMarkerId;
  for (int i = 0; i < 200 && read_text(ref).empty(); ++i) {
    (void)tx.send(marker);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE(!read_text(ref).empty());
  const std::vector<CanFrame> sent = known_frames(300);
  for (const CanFrame& f : sent) {
    REQUIRE(tx.send(f) == CanIo::ok);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // candump's stdout flushed
  CHECK(rec.stop() == 0);
  kill(dump, SIGTERM);
  waitpid(dump, nullptr, 0);
  const Parsed ours = parse_log(dir + "/bus.log");
  const Parsed theirs = parse_log(ref);
  CHECK(theirs.bad_lines == 0);  // our parser reads candump's own output
  REQUIRE(ours.records.size() >= sent.size());
  REQUIRE(theirs.records.size() >= sent.size());
  // The last sent.size() records of each (the burst, after every marker).
  const std::size_t o0 = ours.records.size() - sent.size();
  const std::size_t t0 = theirs.records.size() - sent.size();
  std::size_t frame_diff = 0;
  std::size_t stamp_diff = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    frame_diff += same_frame(ours.records[o0 + i].frame, theirs.records[t0 + i].frame) ? 0U : 1U;
    stamp_diff += ours.records[o0 + i].realtime_ns == theirs.records[t0 + i].realtime_ns ? 0U : 1U;
  }
  CHECK(frame_diff == 0);
  CHECK(stamp_diff == 0);
}
#endif
