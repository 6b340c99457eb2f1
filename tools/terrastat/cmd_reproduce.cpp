// terrastat reproduce: the paper's experiments and the detector scoreboard on the world
// simulator, with fixed seeds; writes docs/reproduction.md and its figures.
#include <cstdio>

#include "tools/repro/report.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/report.hpp"

namespace {

int reproduce_body(std::span<const std::string_view> argv, terrastat::cli::Report& report) {
  terrastat::cli::Args a(argv, {"--out", "--worlds"}, {"--help", "--quick"});
  if (a.flag("--help")) {
    std::puts(
        "usage: terrastat reproduce [--out DOCS_DIR] [--worlds DIR] [--quick]\n"
        "Runs the paper's simulated experiments (sec. 4.2: terrain sigma simple vs weighted,\n"
        "obstacle counts vs confidence, the heuristic's counts) and the detector scoreboard\n"
        "(fine_step, paper, GESTALT, Stanley on several worlds and sensors: precision,\n"
        "recall, F1, average precision, calibration, by range band; rollover vs true roll)\n"
        "with fixed seeds, and writes DOCS_DIR/reproduction.md and DOCS_DIR/img/repro-*.png\n"
        "(default DOCS_DIR: docs). --quick: fewer scenarios, prints only.");
    return 0;
  }
  if (!a.ok()) {
    std::fprintf(stderr, "reproduce: %s\n", a.error().c_str());
    return 2;
  }
  terrastat::repro::ReportOptions o;
  o.docs_dir = std::string(a.value_or("--out", "docs"));
  o.worlds_dir = std::string(a.value_or("--worlds", TERRASTAT_WORLDS_DIR));
  o.quick = a.flag("--quick");
  std::string err;
  {
    // Minutes of simulation in one library call: an elapsed-time line on a terminal.
    const terrastat::cli::Activity busy(report, "reproduce: running the experiments");
    err = terrastat::repro::reproduce(o);
  }
  report.field("docs_dir", o.docs_dir);
  if (!err.empty()) {
    std::fprintf(stderr, "reproduce: %s\n", err.c_str());
    return 1;
  }
  return 0;
}

int run_reproduce(std::span<const std::string_view> argv) {
  return terrastat::cli::run_with_stdout_gate("reproduce", argv, &reproduce_body);
}

}  // namespace

TERRASTAT_COMMAND(reproduce, "reproduce the paper's experiments and the detector scoreboard",
                  run_reproduce)
