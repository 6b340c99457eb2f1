// terrastat reproduce: the paper's experiments and the detector scoreboard on the world
// simulator, with fixed seeds; writes docs/reproduction.md and its figures.
#include <array>
#include <cstdio>
#include <string>

#include "tools/repro/prior_fit.hpp"
#include "tools/repro/report.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/report.hpp"

namespace {

// `--fit-prior`: the weight grid of docs/traversability.md ("Prior on the rise").
int fit_prior(const std::string& worlds, terrastat::cli::Report& report) {
  const std::array<double, 9> weights = {0.0, 0.5, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.999};
  terrastat::repro::PriorFit fit;
  {
    const terrastat::cli::Activity busy(report, "reproduce: fitting the rise prior");
    fit = terrastat::repro::fit_rise_prior(worlds, terrastat::TravConfig{}, weights);
  }
  if (!fit.error.empty()) {
    std::fprintf(stderr, "reproduce: %s\n", fit.error.c_str());
    return 1;
  }
  std::printf("training cells %zu (seeds + %llu)\n", fit.cells,
              static_cast<unsigned long long>(terrastat::repro::kTrainingSeedOffset));
  for (const auto& r : fit.rows) {
    std::printf("weight %.3f  log loss %.4f  ECE %.4f  unknown at 95 %% %.3f\n", r.weight,
                r.log_loss, r.ece, r.unknown95);
  }
  std::printf("best weight %.3f\n", fit.best_weight);
  return 0;
}

int reproduce_body(std::span<const std::string_view> argv, terrastat::cli::Report& report) {
  terrastat::cli::Args a(argv, {"--out", "--worlds"}, {"--help", "--quick", "--fit-prior"});
  if (a.flag("--help")) {
    std::puts(
        "usage: terrastat reproduce [--out DOCS_DIR] [--worlds DIR] [--quick | --fit-prior]\n"
        "Runs the paper's simulated experiments (sec. 4.2: terrain sigma simple vs weighted,\n"
        "obstacle counts vs confidence, the heuristic's counts) and the detector scoreboard\n"
        "(fine_step, paper, GESTALT, Stanley on several worlds and sensors: precision,\n"
        "recall, F1, average precision, calibration, by range band; rollover vs true roll)\n"
        "with fixed seeds, and writes DOCS_DIR/reproduction.md and DOCS_DIR/img/repro-*.png\n"
        "(default DOCS_DIR: docs). --quick: fewer scenarios, prints only. --fit-prior: the\n"
        "fit of the rise prior's weight on training seeds (the scoreboard's + 1000), printed\n"
        "(log loss, ECE, unknown at 95 % per weight); writes nothing.");
    return 0;
  }
  if (!a.ok()) {
    std::fprintf(stderr, "reproduce: %s\n", a.error().c_str());
    return 2;
  }
  if (a.flag("--fit-prior")) {
    return fit_prior(std::string(a.value_or("--worlds", TERRASTAT_WORLDS_DIR)), report);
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
