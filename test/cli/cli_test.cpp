// The command-line rule of docs/cli.md, tested on the built binary over the bad-input
// classes: empty, truncated, random, bit-flipped, wrong kind, directory, device, unwritable
// output, full output (/dev/full, RLIMIT_FSIZE) and existing output preserved. Inputs are
// made by the tool itself (no capture needed); the real captures are in cli_data_test.cpp.
#include <catch2/catch.hpp>

#include "test/cli/cli_fixture.hpp"

namespace {

using terrastat::test::CliCase;
using terrastat::test::CliFixture;
using terrastat::test::run_terrastat;
using terrastat::test::RunOptions;

RunOptions tiny_files(long long bytes) {
  RunOptions o;
  o.fsize_limit = bytes;
  return o;
}
RunOptions stdout_full() {
  RunOptions o;
  o.stdout_path = "/dev/full";
  return o;
}
const RunOptions kTinyFiles = tiny_files(2000);
const RunOptions kStdoutFull = stdout_full();

}  // namespace

TEST_CASE("every command: usage errors name the option, help checks its writes", "[cli]") {
  CliFixture fx;
  std::vector<CliCase> cases = {
      {"no command", {}, 2, "usage"},
      {"unknown command", {"frobnicate"}, 2, "unknown command 'frobnicate'"},
      {"top-level help to a full disk",
       {"--help"},
       1,
       "writing standard output failed",
       kStdoutFull},
  };
  for (const char* cmd : {"decode", "ins", "map", "render", "simulate"}) {
    const std::string c(cmd);
    cases.push_back({c + " unknown option", {c, "--bogus", "x"}, 2, "--bogus"});
    cases.push_back({c + " --json takes no value", {c, "--json=1", "x"}, 2, "--json"});
    cases.push_back({c + " help to /dev/full",
                     {c, "--help"},
                     1,
                     "writing standard output failed",
                     kStdoutFull});
  }
  terrastat::test::check_cases(fx, cases);
}

TEST_CASE("simulate: bad options, unwritable and full outputs", "[cli]") {
  CliFixture fx;
  terrastat::test::check_cases(
      fx,
      {
          {"no --out", {"simulate"}, 2, "--out FILE is required"},
          {"negative length", {"simulate", "--out", "{W}/x.tsq", "--length", "-1"}, 2, "--length"},
          {"huge seed", {"simulate", "--out", "{W}/x.tsq", "--seed", "1e308"}, 2, "--seed"},
          {"NaN sigma",
           {"simulate", "--out", "{W}/x.tsq", "--attitude-sigma-deg", "nan"},
           2,
           "--attitude-sigma-deg"},
          {"folder under a file", {"simulate", "--out", "{W}/afile/x.tsq"}, 1, "cannot write"},
          {"output is a folder", {"simulate", "--out", "{W}/adir"}, 1, "is a directory"},
          {"full disk (RLIMIT_FSIZE), existing kept",
           {"simulate", "--out", "{W}/out/old.tsq", "--length", "0.3"},
           1,
           "File too large",
           kTinyFiles},
          {"/dev/full", {"simulate", "--out", "/dev/full", "--length", "0.3"}, 1, "No space left"},
      });
}

TEST_CASE("replay: damaged sequences are refused, outputs checked first", "[cli]") {
  CliFixture fx;
  std::vector<CliCase> cases = {
      {"empty", {"replay", "{W}/empty", "--out", "{W}/o"}, 1, "not a terrastat sequence"},
      {"random", {"replay", "{W}/random.bin", "--out", "{W}/o"}, 1, "not a terrastat sequence"},
      {"truncated", {"replay", "{W}/seq-truncated.tsq", "--out", "{W}/o"}, 1, "truncated"},
      {"cut at a batch boundary",
       {"replay", "{W}/seq-cut.tsq", "--out", "{W}/o"},
       1,
       "without its end record"},
      {"mount bit flipped",
       {"replay", "{W}/seq-header-flip.tsq", "--out", "{W}/o"},
       1,
       "header checksum"},
      {"batch bit flipped",
       {"replay", "{W}/seq-batch-flip.tsq", "--out", "{W}/o"},
       1,
       "checksum mismatch"},
      {"wrong kind (map file)",
       {"replay", "{W}/terrain.tstat", "--out", "{W}/o"},
       1,
       "not a terrastat sequence"},
      {"directory", {"replay", "{W}/adir", "--out", "{W}/o"}, 1, "not a regular file"},
      {"device", {"replay", "/dev/zero", "--out", "{W}/o"}, 1, "not a regular file"},
      {"output folder under a file",
       {"replay", "{W}/seq.tsq", "--out", "{W}/afile/sub"},
       1,
       "--out"},
      {"output folder in /proc", {"replay", "{W}/seq.tsq", "--out", "/proc/terrastat"}, 1, "--out"},
  };
#if !defined(__SANITIZE_ADDRESS__)
  // An allocatable-looking configuration the machine cannot hold: "needs N MiB" before any
  // allocation (not under ASan, whose shadow memory an address-space limit forbids).
  cases.push_back({"configuration larger than memory",
                   {"replay", "{W}/seq.tsq", "--out", "{W}/o", "--config", "{W}/big.toml"},
                   1,
                   "needs about",
                   {.stdout_path = "", .fsize_limit = -1, .as_limit = 1LL << 30, .timeout_s = 60}});
#endif
  terrastat::test::check_cases(fx, cases);
}

TEST_CASE("render: damaged map files, unwritable and full outputs", "[cli]") {
  CliFixture fx;
  const std::string out = "{W}/out/old";
  terrastat::test::check_cases(
      fx, {
              {"no --out", {"render", "{W}/terrain.tstat"}, 2, "--out PREFIX is required"},
              {"bad --px", {"render", "{W}/terrain.tstat", "--out", out, "--px", "0"}, 2, "--px"},
              {"empty", {"render", "{W}/empty", "--out", out}, 1, "render: "},
              {"random", {"render", "{W}/random.bin", "--out", out}, 1, "render: "},
              {"truncated", {"render", "{W}/map-truncated.tstat", "--out", out}, 1, "render: "},
              {"bit flipped", {"render", "{W}/map-flip.tstat", "--out", out}, 1, "render: "},
              {"wrong kind (sequence)", {"render", "{W}/seq.tsq", "--out", out}, 1, "render: "},
              {"directory", {"render", "{W}/adir", "--out", out}, 1, "is a directory"},
              {"device", {"render", "/dev/zero", "--out", out}, 1, "not a regular file"},
              {"output under a file",
               {"render", "{W}/terrain.tstat", "--out", "{W}/afile/x"},
               1,
               "render: "},
              {"full disk (RLIMIT_FSIZE), existing kept",
               {"render", "{W}/terrain.tstat", "--out", out, "--px", "8"},
               1,
               "render: ",
               tiny_files(200)},
          });
}

TEST_CASE("ins and decode: garbage, folders, devices and wrong kinds fail", "[cli]") {
  CliFixture fx;
  terrastat::test::check_cases(
      fx,
      {
          {"ins empty", {"ins", "{W}/empty"}, 1, "no NovAtel frame"},
          {"ins random", {"ins", "{W}/random.bin"}, 1, "no NovAtel frame"},
          {"ins wrong kind", {"ins", "{W}/seq.tsq"}, 1, "no NovAtel frame"},
          {"ins directory", {"ins", "{W}/adir"}, 1, "is a directory"},
          {"ins device without --device", {"ins", "/dev/zero"}, 1, "not a regular file"},
          {"ins device, bounded",
           {"ins", "/dev/zero", "--device", "--max-bytes", "100000"},
           1,
           "stopped after 100000 bytes"},
          {"ins bad status list", {"ins", "{W}/empty", "--good-status", "3,x"}, 2, "--good-status"},
          {"ins --max-bytes without --device",
           {"ins", "{W}/empty", "--max-bytes", "10"},
           2,
           "--max-bytes"},
          {"ins csv into a folder under a file",
           {"ins", "{W}/random.bin", "--csv", "{W}/afile/x.csv"},
           1,
           "ins: "},
          // ins --can: the interface is checked before any CAN socket (the host has no CAN;
          // the bench VM test vm_cli_ins_can_tests reads vcan0).
          {"ins --can no such interface",
           {"ins", "--can", "nosuch0"},
           1,
           "--can nosuch0: no such network interface"},
          {"ins --can not CAN", {"ins", "--can", "lo"}, 1, "--can lo: not a CAN interface"},
          {"ins --can with --baud", {"ins", "--can", "lo", "--baud", "9600"}, 2, "--baud"},
          {"ins --can with a FILE", {"ins", "--can", "lo", "{W}/empty"}, 2, "takes no FILE"},
          {"decode empty", {"decode", "{W}/empty"}, 1, "decode: "},
          {"decode random",
           {"decode", "{W}/random.bin", "--csv", "{W}/out/old.csv"},
           1,
           "decode: "},
          {"decode wrong kind",
           {"decode", "{W}/seq.tsq", "--bin", "{W}/out/old.bin"},
           1,
           "decode: "},
          {"decode directory", {"decode", "{W}/adir"}, 1, "is a directory"},
          {"decode device", {"decode", "/dev/zero"}, 1, "not a regular file"},
          {"decode negative range",
           {"decode", "{W}/empty", "--max-range", "-5"},
           2,
           "--max-range must be in [0, 500]"},
          {"decode min above max",
           {"decode", "{W}/empty", "--min-range", "10", "--max-range", "5"},
           2,
           "--min-range must be less than --max-range"},
          {"decode unknown model",
           {"decode", "{W}/empty", "--model", "VLS-128"},
           2,
           "--model: unknown model"},
          {"map without --out", {"map", "{W}/empty"}, 2, "--out DIR is required"},
          {"map directory", {"map", "{W}/adir", "--out", "{W}/m"}, 1, "is a directory"},
          {"map random", {"map", "{W}/random.bin", "--out", "{W}/out"}, 1, "map: "},
          {"map output folder under a file",
           {"map", "{W}/random.bin", "--out", "{W}/afile/m"},
           1,
           "--out"},
      });
}

TEST_CASE("success: outputs replaced whole, --json and --quiet", "[cli]") {
  CliFixture fx;
  const auto r = run_terrastat(
      fx.expand({"simulate", "--length", "0.3", "--out", "{W}/out/old.tsq", "--json", "--quiet"}));
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.rfind("{\"command\":\"simulate\",\"exit\":0,\"ok\":true", 0) == 0);
  CHECK(r.out.back() == '\n');
  CHECK(terrastat::test::read_text(fx.dir / "out/old.tsq") ==
        terrastat::test::read_text(fx.dir / "seq.tsq"));  // same seed: the same bytes
  const auto q =
      run_terrastat(fx.expand({"render", "{W}/terrain.tstat", "--out", "{W}/out/old", "--quiet"}));
  CHECK(q.exit_code == 0);
  CHECK(q.out.empty());
  CHECK(terrastat::test::read_text(fx.dir / "out/old-elevation.png").substr(1, 3) == "PNG");
  // No temporary file is left next to the outputs.
  for (const auto& [name, _] : terrastat::test::snapshot(fx.dir)) {
    CHECK(name.find(".tmp.") == std::string::npos);
  }
  // A failed run reports in JSON too, with the error.
  const auto f = run_terrastat(fx.expand({"ins", "{W}/empty", "--json"}));
  CHECK(f.exit_code == 1);
  CHECK(f.out.find("\"ok\":false") != std::string::npos);
  CHECK(f.out.find("\"error\":\"") != std::string::npos);
}
