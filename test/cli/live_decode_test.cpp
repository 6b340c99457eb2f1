// terrastat decode --live on the host: the built binary listens on two free localhost UDP
// ports while this test sends it encoded VLP-16 data packets, position packets with a valid
// GPRMC fix and PPS locked, and datagrams of the wrong size. The report must name the
// model, the fix, the sync and count exactly the wrong-size drops; with nothing sent the
// command fails (exit 1), and options it does not take are usage errors (exit 2).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/encoder.hpp"
#include "test/cli/live_ready.hpp"
#include "test/support/free_udp_port.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace {

namespace vel = terrastat::hal::velodyne;

struct Run {
  pid_t pid = -1;
  std::filesystem::path out;
  std::filesystem::path err;
};

Run start(const std::vector<std::string>& args, const std::string& tag) {
  Run r;
  const auto dir = std::filesystem::temp_directory_path();
  r.out = dir / ("live-" + std::to_string(::getpid()) + "-" + tag + ".out");
  r.err = dir / ("live-" + std::to_string(::getpid()) + "-" + tag + ".err");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, r.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 2, r.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::vector<std::string> all = {TERRASTAT_BINARY, "decode", "--live"};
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

void send_to(int fd, std::uint16_t port, const std::uint8_t* data, std::size_t n) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::sendto(fd, data, n, 0, reinterpret_cast<sockaddr*>(&a), sizeof a) ==
          static_cast<ssize_t>(n));
}

}  // namespace

TEST_CASE("decode --live reports rates, drops, model, sync and the fix", "[cli][live]") {
  const auto ports = terrastat::test::free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t data_port = ports[0];
  const std::uint16_t pos_port = ports[1];
  const Run run = start({"--port", std::to_string(data_port), "--position-port",
                         std::to_string(pos_port), "--seconds", "2.5", "--json"},
                        "ok");
  REQUIRE(terrastat::test::wait_udp_bound(data_port, std::chrono::seconds(30)));
  REQUIRE(terrastat::test::wait_udp_bound(pos_port, std::chrono::seconds(30)));
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  vel::PacketEncoder enc;
  REQUIRE(enc.init(vel::Model::kVlp16, *vel::default_calibration(vel::Model::kVlp16),
                   vel::ReturnMode::kStrongest, 10.0, 0.0, 0));
  // 2020-01-01 12:34:56 UTC, in ns; a fix at 45.5 N, 75.25 W.
  const terrastat::TimeNs utc = 1577882096LL * 1'000'000'000LL;
  char nmea[96];
  const auto rmc = vel::make_gprmc(utc, 45.5, -75.25, true, nmea);
  const auto pos = vel::encode_position_packet(utc, vel::PpsStatus::kLocked, rmc);
  constexpr int kData = 600;
  constexpr int kWrongSize = 7;
  for (int k = 0; k < kData; ++k) {
    const auto p = enc.next_packet([](std::uint8_t, double, double) {
      return vel::SceneReturn{10.0, 1};
    });
    send_to(fd, data_port, p.data(), p.size());
    if (k % 100 == 0) {
      send_to(fd, pos_port, pos.data(), pos.size());
    }
    if (k < kWrongSize) {
      send_to(fd, data_port, p.data(), 100);  // a datagram no Velodyne sends on this port
    }
    if (k % 50 == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // stay within SO_RCVBUF
    }
  }
  ::close(fd);
  const int rc = finish(run);
  const std::string out = text(run.out);
  INFO(out << text(run.err));
  CHECK(rc == 0);
  CHECK(out.find("\"data_packets\":" + std::to_string(kData)) != std::string::npos);
  CHECK(out.find("\"position_packets\":6") != std::string::npos);
  CHECK(out.find("\"wrong_size\":" + std::to_string(kWrongSize)) != std::string::npos);
  CHECK(out.find("\"model\":\"VLP-16\"") != std::string::npos);
  CHECK(out.find("\"pps\":\"locked\"") != std::string::npos);
  CHECK(out.find("\"gprmc_valid\":true") != std::string::npos);
  std::filesystem::remove(run.out);
  std::filesystem::remove(run.err);
}

TEST_CASE("decode --live: plain lines once a second, with the fix", "[cli][live]") {
  const auto ports = terrastat::test::free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t data_port = ports[0];
  const std::uint16_t pos_port = ports[1];
  const Run run = start({"--port", std::to_string(data_port), "--position-port",
                         std::to_string(pos_port), "--seconds", "2.2"},
                        "text");
  REQUIRE(terrastat::test::wait_udp_bound(data_port, std::chrono::seconds(30)));
  REQUIRE(terrastat::test::wait_udp_bound(pos_port, std::chrono::seconds(30)));
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  char nmea[96];
  const terrastat::TimeNs utc = 1577882096LL * 1'000'000'000LL;
  const auto pos = vel::encode_position_packet(utc, vel::PpsStatus::kSynchronizing,
                                               vel::make_gprmc(utc, 45.5, -75.25, true, nmea));
  std::array<std::uint8_t, vel::kDataPacketSize> data{};
  data[vel::kReturnModeOffset] = 0x37;
  data[vel::kProductIdOffset] = 0x22;  // VLP-16's factory byte
  for (int k = 0; k < 100; ++k) {
    send_to(fd, data_port, data.data(), data.size());
  }
  send_to(fd, pos_port, pos.data(), pos.size());
  ::close(fd);
  const int rc = finish(run);
  const std::string out = text(run.out);
  INFO(out << text(run.err));
  CHECK(rc == 0);
  // Not a terminal: plain lines, no cursor movement; two whole seconds reported.
  CHECK(out.find('\033') == std::string::npos);
  CHECK(out.find("decode --live 1 s:") != std::string::npos);
  CHECK(out.find("decode --live 2 s:") != std::string::npos);
  CHECK(out.find("PPS synchronizing, GPRMC valid") != std::string::npos);
  CHECK(out.find("last fix: 45.500000, -75.250000 deg") != std::string::npos);
  CHECK(out.find("100 data packets, 1 position packets") != std::string::npos);
  std::filesystem::remove(run.out);
  std::filesystem::remove(run.err);
}

TEST_CASE("decode --live: nothing arrives -> exit 1; misuse -> exit 2", "[cli][live]") {
  const auto ports = terrastat::test::free_udp_ports<2>();  // distinct: bound together
  const std::uint16_t data_port = ports[0];
  const std::uint16_t pos_port = ports[1];
  const Run quiet = start({"--port", std::to_string(data_port), "--position-port",
                           std::to_string(pos_port), "--seconds", "0.3", "--quiet"},
                          "none");
  CHECK(finish(quiet) == 1);
  CHECK(text(quiet.out).empty());
  CHECK(text(quiet.err).find("no Velodyne data packet arrived") != std::string::npos);
  const Run empty_ok =
      start({"--port", std::to_string(data_port), "--position-port", std::to_string(pos_port),
             "--seconds", "0.3", "--allow-empty", "--quiet"},
            "allow");
  CHECK(finish(empty_ok) == 0);
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--seconds", "-1"},
                                             {"--port", "70000"},
                                             {"--port", "5000", "--position-port", "5000"},
                                             {"--csv", "x.csv"},
                                             {"capture.pcap"}}) {
    const Run bad = start(args, "bad");
    CHECK(finish(bad) == 2);
    std::filesystem::remove(bad.out);
    std::filesystem::remove(bad.err);
  }
  for (const auto* p : {&quiet, &empty_ok}) {
    std::filesystem::remove(p->out);
    std::filesystem::remove(p->err);
  }
}
