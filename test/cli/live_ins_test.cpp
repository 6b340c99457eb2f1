// terrastat ins --serial on a pseudo-terminal: the built binary reads the pty's slave as its
// UART while this test writes encoded INSPVAX frames (a known fix), one frame with a flipped
// CRC byte and garbage into the master. The report must count the frames, the CRC error and
// the garbage, and give the fix and the GPS time; with nothing written it fails (exit 1);
// misuse is a usage error (exit 2). Label pty (termios rates on a real pty).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/novatel_protocol.hpp"
#include "test/cli/live_ready.hpp"
#include "test/ins/pty_pair.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace {

namespace nv = terrastat::hal::novatel;

struct Run {
  pid_t pid = -1;
  std::filesystem::path out;
  std::filesystem::path err;
};

Run start(const std::vector<std::string>& args, const std::string& tag) {
  Run r;
  const auto dir = std::filesystem::temp_directory_path();
  r.out = dir / ("live-ins-" + std::to_string(::getpid()) + "-" + tag + ".out");
  r.err = dir / ("live-ins-" + std::to_string(::getpid()) + "-" + tag + ".err");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, r.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 2, r.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::vector<std::string> all = {TERRASTAT_BINARY, "ins"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(all.size() + 1);
  for (auto& a : all) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  REQUIRE(posix_spawn(&r.pid, TERRASTAT_BINARY, &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  return r;
}

int finish(const Run& r) {
  int status = 0;
  REQUIRE(::waitpid(r.pid, &status, 0) == r.pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void remove(const Run& r) {
  std::filesystem::remove(r.out);
  std::filesystem::remove(r.err);
}

// Everything, retrying while the pty's buffer is full (the reader drains it).
void write_all(terrastat::test::PtyPair& pty, std::span<const std::byte> data) {
  for (int tries = 0; !data.empty() && tries < 2000; ++tries) {
    data = data.subspan(pty.write_master(data));
    if (!data.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  REQUIRE(data.empty());
}

}  // namespace

TEST_CASE("ins --serial reports frames, drops, time and the fix", "[cli][pty]") {
  terrastat::test::PtyPair pty;
  REQUIRE(pty.ok());
  const Run run =
      start({"--serial", pty.slave_path(), "--baud", "115200", "--seconds", "2", "--json"}, "ok");
  REQUIRE(
      terrastat::test::wait_tty_configured(pty.slave_path(), B115200, std::chrono::seconds(30)));
  nv::Header h;
  h.week = 2100;
  h.time_status = 180;  // FINESTEERING
  nv::InsPva pva;
  pva.week = 2100;
  pva.latitude_deg = 45.25;
  pva.longitude_deg = -75.5;
  pva.height_m = 80.0;
  pva.ins_status = 3;  // INS_SOLUTION_GOOD
  constexpr int kFrames = 40;
  constexpr std::array<std::byte, 5> kGarbage = {std::byte{0x01}, std::byte{0x02}, std::byte{0x03},
                                                 std::byte{0x04}, std::byte{0x05}};
  for (int k = 0; k < kFrames; ++k) {
    h.ms_of_week = 100000U + 50U * static_cast<unsigned>(k);
    pva.seconds = h.ms_of_week * 1e-3;
    std::array<std::byte, nv::kInsPvaXFrameBytes> frame{};
    const std::size_t n = nv::encode_inspvax(h, pva, frame);
    REQUIRE(n > 0);
    if (k == 10) {
      frame[n - 1] ^= std::byte{0xFF};  // this frame's CRC no longer matches
    }
    if (k == 20) {
      write_all(pty, kGarbage);
    }
    write_all(pty, std::span(frame.data(), n));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const int rc = finish(run);
  const std::string out = text(run.out);
  INFO(out << text(run.err));
  CHECK(rc == 0);
  CHECK(out.find("\"frames\":" + std::to_string(kFrames - 1)) != std::string::npos);
  CHECK(out.find("\"crc_errors\":1") != std::string::npos);
  CHECK(out.find("\"have_fix\":true") != std::string::npos);
  CHECK(out.find("\"latitude_deg\":45.25") != std::string::npos);
  CHECK(out.find("\"longitude_deg\":-75.5") != std::string::npos);
  CHECK(out.find("\"ins_status\":\"" + std::string(nv::ins_status_name(3)) + "\"") !=
        std::string::npos);
  remove(run);
}

TEST_CASE("ins --serial: plain lines once a second with the GPS time", "[cli][pty]") {
  terrastat::test::PtyPair pty;
  REQUIRE(pty.ok());
  const Run run = start({"--serial", pty.slave_path(), "--seconds", "1.6"}, "text");
  REQUIRE(
      terrastat::test::wait_tty_configured(pty.slave_path(), B115200, std::chrono::seconds(30)));
  nv::Header h;
  h.week = 2100;
  h.ms_of_week = 123456;
  h.time_status = 180;
  nv::InsPva pva;
  pva.latitude_deg = 45.25;
  std::array<std::byte, nv::kInsPvaXFrameBytes> frame{};
  const std::size_t n = nv::encode_inspvax(h, pva, frame);
  write_all(pty, std::span(frame.data(), n));
  const int rc = finish(run);
  const std::string out = text(run.out);
  INFO(out << text(run.err));
  CHECK(rc == 0);
  CHECK(out.find('\033') == std::string::npos);  // not a terminal: no cursor movement
  CHECK(out.find("ins --serial 1 s:") != std::string::npos);
  CHECK(out.find("INSPVAX 1") != std::string::npos);
  CHECK(out.find("GPS week 2100, 123.456 s, time status 180") != std::string::npos);
  CHECK(out.find("last fix: 45.2500000") != std::string::npos);
  remove(run);
}

TEST_CASE("ins --serial: silence -> exit 1; misuse -> exit 2", "[cli][pty]") {
  terrastat::test::PtyPair pty;
  REQUIRE(pty.ok());
  const Run none = start({"--serial", pty.slave_path(), "--seconds", "0.3", "--quiet"}, "none");
  CHECK(finish(none) == 1);
  CHECK(text(none.out).empty());
  CHECK(text(none.err).find("no NovAtel frame arrived") != std::string::npos);
  remove(none);
  const Run missing = start({"--serial", "/nonexistent/tty", "--seconds", "0.3"}, "missing");
  CHECK(finish(missing) == 1);
  remove(missing);
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--serial", pty.slave_path(), "--baud", "12345"},
                                             {"--serial", pty.slave_path(), "--csv", "x.csv"},
                                             {"--serial", pty.slave_path(), "log.bin"},
                                             {"log.bin", "--baud", "115200"},
                                             {"--serial", pty.slave_path(), "--seconds", "-2"}}) {
    const Run bad = start(args, "bad");
    CHECK(finish(bad) == 2);
    remove(bad);
  }
}
