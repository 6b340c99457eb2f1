// terrastat audit LOG: the timing audit of a run of the executive. Reads the binary audit
// log (sched/audit_log_format.hpp), prints the per-task table, the Liu-Layland test and the
// exact response-time analysis with the observed WCETs, and optionally writes histogram
// PNGs. Exit status: 0 schedulable, 1 not schedulable (or misses observed), 2 usage/input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sched/audit_analysis.hpp"
#include "sched/audit_log.hpp"
#include "tools/render/font.hpp"
#include "tools/render/png_writer.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"

namespace {

using terrastat::TimeNs;
using namespace terrastat::sched;

constexpr const char* kHelp =
    "usage: terrastat audit LOG [--blocking-us B] [--png DIR]\n"
    "  Timing audit of an executive run from its audit log:\n"
    "  per-task table (period, priority, observed WCET, execution-time p50/p99/p99.9,\n"
    "  max response, release jitter, misses, overruns, skipped releases, utilisation),\n"
    "  the Liu-Layland bound test and an exact response-time analysis (Joseph-Pandya,\n"
    "  observed WCETs, blocking B for all but the lowest task, release jitter = the top\n"
    "  task's observed wake-up latency) with each task's worst-case response and slack.\n"
    "  --png DIR  writes DIR/<task>.png: execution, response and jitter histograms.\n"
    "  Exit 0 schedulable and no misses, 1 otherwise, 2 bad usage or unreadable log.\n";

double us(TimeNs ns) { return static_cast<double>(ns) / 1e3; }

std::string label_us(TimeNs ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", us(ns));
  return buf;
}

void print_flags(std::uint32_t flags) {
  if ((flags & kAuditFlagVirtualClock) != 0) {
    std::printf("clock: virtual (simulated time, modelled execution times)\n");
  }
  if ((flags & kAuditFlagNonRtScheduling) != 0) {
    std::printf("WARNING: SCHED_FIFO was refused; the run used SCHED_OTHER (--allow-non-rt)\n");
  }
  if ((flags & kAuditFlagMemoryNotLocked) != 0) {
    std::printf("WARNING: memory was not locked (mlockall refused or sanitizer build)\n");
  }
}

void print_table(const AuditAnalysis& a) {
  std::printf("\n%-16s %9s %9s %4s %8s %10s %10s %10s %10s %10s %10s %10s %6s %6s %6s %6s\n",
              "task", "T[ms]", "D[ms]", "prio", "jobs", "WCET[us]", "C50[us]", "C99[us]",
              "C99.9[us]", "Rmax[us]", "J99[us]", "Jmax[us]", "miss", "ovrun", "skip", "U");
  for (const AuditTaskRow& r : a.rows) {
    std::printf(
        "%-16s %9.3f %9.3f %4d %8llu %10.1f %10.1f %10.1f %10.1f %10.1f %10.1f %10.1f "
        "%6llu %6llu %6llu %6.3f\n",
        r.name.c_str(), us(r.period_ns) / 1e3, us(r.deadline_ns) / 1e3, r.priority,
        static_cast<unsigned long long>(r.jobs), us(r.wcet_ns), us(r.exec_p50_ns),
        us(r.exec_p99_ns), us(r.exec_p999_ns), us(r.response_max_ns), us(r.jitter_p99_ns),
        us(r.jitter_max_ns), static_cast<unsigned long long>(r.misses),
        static_cast<unsigned long long>(r.overruns), static_cast<unsigned long long>(r.skipped),
        r.utilisation);
  }
  std::printf(
      "(percentiles are histogram bin upper edges: at most 6.25%% above the true "
      "value)\n");
}

void print_rta(const AuditAnalysis& a) {
  std::printf("\nLiu-Layland: U = %.4f, bound n(2^(1/n)-1) = %.4f for n = %zu: %s\n", a.utilisation,
              a.liu_layland_bound, a.rows.size(),
              a.liu_layland_pass ? "schedulable (sufficient test)"
                                 : "inconclusive (exact analysis below decides)");
  std::printf("\nResponse-time analysis (Joseph-Pandya, observed WCETs):\n");
  std::printf("%-16s %10s %10s %10s %12s %12s %12s %5s  %s\n", "task", "C[us]", "B[us]", "J[us]",
              "R[us]", "D[us]", "slack[us]", "iter", "verdict");
  for (const AuditTaskRow& r : a.rows) {
    std::printf("%-16s %10.1f %10.1f %10.1f %12.1f %12.1f %12.1f %5u  %s%s\n", r.name.c_str(),
                us(r.rta_in.wcet_ns), us(r.rta_in.blocking_ns), us(r.rta_in.jitter_ns),
                us(r.rta.response_ns), us(r.deadline_ns), us(r.rta.slack_ns), r.rta.iterations,
                r.rta.schedulable ? "schedulable" : "NOT schedulable",
                r.rta.schedulable && r.response_max_ns > r.rta.response_ns
                    ? " (observed response above the bound: model violated)"
                    : "");
  }
}

// One panel: log2-spaced bins on x (as stored), log10(count + 1) bars on y.
void draw_panel(terrastat::render::Image& img, int y0, int h, const HistogramCounts& c,
                terrastat::render::Rgb colour) {
  using terrastat::render::Rgb;
  std::size_t lo = kHistBins;
  std::size_t hi = 0;
  for (std::size_t b = 0; b < kHistBins; ++b) {
    if (c.bins[b] != 0) {
      lo = std::min(lo, b);
      hi = b;
    }
  }
  if (lo > hi) {
    return;
  }
  // Some context either side, so a single busy bin does not fill the panel.
  lo = lo > 4 ? lo - 4 : 0;
  hi = std::min(hi + 4, kHistBins - 1);
  double peak = 0.0;
  for (std::size_t b = lo; b <= hi; ++b) {
    peak = std::max(peak, std::log10(1.0 + c.bins[b]));
  }
  const int plot_w = img.width - 20;
  const auto n = static_cast<int>(hi - lo + 1);
  const int bar_w = std::max(1, plot_w / n);
  for (int k = 0; k < n; ++k) {
    const double v = std::log10(1.0 + c.bins[lo + static_cast<std::size_t>(k)]) / peak;
    const int bar = static_cast<int>(v * (h - 24));
    for (int x = k * bar_w; x < (k + 1) * bar_w - 1 && x < plot_w; ++x) {
      for (int y = 0; y < bar; ++y) {
        img.at(10 + x, y0 + h - 14 - y) = colour;
      }
    }
  }
  const Rgb ink{0, 0, 0};
  terrastat::render::draw_text(img, 10, y0 + h - 10, label_us(hist_bin_low(lo)), ink);
  const std::string right = label_us(hist_bin_high(hi));
  terrastat::render::draw_text(img, img.width - 10 - terrastat::render::text_width(right),
                               y0 + h - 10, right, ink);
}

int write_pngs(const AuditLog& log, const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < log.tasks.size(); ++i) {
    constexpr int kPanel = 120;
    terrastat::render::Image img(480, 3 * kPanel, {255, 255, 255});
    draw_panel(img, 0, kPanel, log.counts[i].exec, {40, 90, 200});
    draw_panel(img, kPanel, kPanel, log.counts[i].response, {200, 90, 40});
    draw_panel(img, 2 * kPanel, kPanel, log.counts[i].jitter, {40, 160, 60});
    const std::string path = dir + "/" + log.tasks[i].name + ".png";
    if (const std::string e = terrastat::render::write_png(img, path); !e.empty()) {
      std::fprintf(stderr, "terrastat audit: %s: %s\n", path.c_str(), e.c_str());
      return 2;
    }
    std::printf("wrote %s (panels: execution, response, jitter; x in us, log counts)\n",
                path.c_str());
  }
  return 0;
}

int run_audit(std::span<const std::string_view> args) {
  terrastat::cli::Args a(args, {"--blocking-us", "--png"}, {"--help"});
  if (a.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  const double blocking_us = a.number_or("--blocking-us", 0.0);
  if (!a.ok() || a.positional().size() != 1 || blocking_us < 0.0) {
    std::fprintf(stderr, "terrastat audit: %s\n%s",
                 a.ok() ? "expected one LOG file and B >= 0" : a.error().c_str(), kHelp);
    return 2;
  }
  AuditLog log;
  if (const std::string e = read_audit_log(a.positional()[0], log); !e.empty()) {
    std::fprintf(stderr, "terrastat audit: %s: %s\n", a.positional()[0].c_str(), e.c_str());
    return 2;
  }
  const AuditAnalysis an = analyse_audit(log, static_cast<TimeNs>(blocking_us * 1e3));
  std::printf("audit log %s: version %u, %u tasks, snapshot %llu, %.3f s of releases\n",
              a.positional()[0].c_str(), log.header.version, log.header.task_count,
              static_cast<unsigned long long>(log.sequence),
              static_cast<double>(an.elapsed_ns) * 1e-9);
  print_flags(log.header.flags);
  print_table(an);
  print_rta(an);
  std::uint64_t misses = 0;
  for (const AuditTaskRow& r : an.rows) {
    misses += r.misses;
  }
  std::printf("\nverdict: %s; %llu deadline misses observed\n",
              an.rta_pass ? "SCHEDULABLE" : "NOT SCHEDULABLE",
              static_cast<unsigned long long>(misses));
  if (const auto dir = a.value("--png"); dir && write_pngs(log, *dir) != 0) {
    return 2;
  }
  return an.rta_pass && misses == 0 ? 0 : 1;
}

}  // namespace

TERRASTAT_COMMAND(audit, "timing audit: per-task table, Liu-Layland, response-time analysis",
                  run_audit)
