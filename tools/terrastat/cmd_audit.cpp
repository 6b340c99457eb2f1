// terrastat audit LOG: the timing audit of a run of the executive. Reads the binary audit
// log (sched/audit_log_format.hpp), prints the per-task table, the Liu-Layland test (or why
// it does not apply) and the exact response-time analysis with the observed WCETs, the
// verdict with every reason it fails, and optionally writes histogram PNGs.
// Exit status (docs/cli.md): 0 the verdict passes; 1 it fails, or the log cannot be read,
// or an output cannot be written; 2 bad usage (the option is named on stderr).

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "hal/storage/stale_temporaries.hpp"
#include "sched/audit_analysis.hpp"
#include "sched/audit_log.hpp"
#include "tools/render/font.hpp"
#include "tools/render/png_writer.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/report.hpp"

namespace {

using terrastat::TimeNs;
using namespace terrastat::sched;

constexpr const char* kHelp =
    "usage: terrastat audit LOG [--blocking-us B] [--png DIR]\n"
    "  Timing audit of an executive run from its audit log:\n"
    "  per-task table (period, priority, observed WCET, execution-time p50/p99/p99.9,\n"
    "  max response, release jitter, misses, overruns, skipped releases, utilisation),\n"
    "  the Liu-Layland bound test where it applies (D = T, no blocking, no jitter,\n"
    "  rate-monotonic priorities; otherwise it says which condition fails) and an exact\n"
    "  response-time analysis of the real-time tasks (Joseph-Pandya, observed WCETs,\n"
    "  blocking B for all but the lowest, release jitter = the top task's observed\n"
    "  wake-up latency) with each task's worst-case response and slack, then the verdict.\n"
    "  The verdict fails on any deadline miss, budget overrun, clock anomaly, task that\n"
    "  never ran, unschedulable task or a degraded run; a response above its RTA bound\n"
    "  is a warning (the model did not hold).\n"
    "  --blocking-us B  blocking term in microseconds, 0 <= B <= 3.6e9 (default 0).\n"
    "  --png DIR  writes DIR/NN-<task>.png (NN = rank; task names reduced to [A-Za-z0-9_-]):\n"
    "             execution, response and jitter histograms; each file written to a\n"
    "             temporary name in DIR and renamed only when complete.\n"
    "  Exit 0 the verdict passes, 1 it fails or the log/output is bad, 2 bad usage.\n";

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
  if (a.liu_layland_applies) {
    std::printf("\nLiu-Layland: U = %.4f, bound n(2^(1/n)-1) = %.4f for n = %zu: %s\n",
                a.utilisation, a.liu_layland_bound, a.analysed,
                a.liu_layland_pass ? "schedulable (sufficient test)"
                                   : "inconclusive (exact analysis below decides)");
  } else {
    std::printf("\nLiu-Layland: U = %.4f; the test does not apply (%s): see the exact analysis\n",
                a.utilisation, a.liu_layland_why_not.c_str());
  }
  std::printf("\nResponse-time analysis (Joseph-Pandya, observed WCETs):\n");
  std::printf("%-16s %10s %10s %10s %12s %12s %12s %5s  %s\n", "task", "C[us]", "B[us]", "J[us]",
              "R[us]", "D[us]", "slack[us]", "iter", "verdict");
  for (const AuditTaskRow& r : a.rows) {
    if (!r.analysed) {
      std::printf("%-16s not analysed: background task (SCHED_OTHER)\n", r.name.c_str());
      continue;
    }
    if (r.rta.overflow) {
      std::printf("%-16s NOT schedulable (the sums overflow: inputs out of range)\n",
                  r.name.c_str());
      continue;
    }
    std::printf("%-16s %10.1f %10.1f %10.1f %12.1f %12.1f %12.1f %5u  %s%s\n", r.name.c_str(),
                us(r.rta_in.wcet_ns), us(r.rta_in.blocking_ns), us(r.rta_in.jitter_ns),
                us(r.rta.response_ns), us(r.deadline_ns), us(r.rta.slack_ns), r.rta.iterations,
                r.rta.schedulable ? "schedulable" : "NOT schedulable",
                r.model_violated ? " (observed response above the bound: model violated)" : "");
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

// A file name from a task name read from the log: rank prefix (unique, since ranks are),
// then the name with every byte outside [A-Za-z0-9_-] replaced by '_', so no name can
// climb out of the folder ("../x"), hide itself (".x") or carry a separator.
std::string png_name(std::size_t rank, const std::string& task) {
  std::array<char, 16> prefix{};
  std::snprintf(prefix.data(), prefix.size(), "%02zu-", rank);
  std::string out = prefix.data();
  for (const char c : task) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '-';
    out += keep ? c : '_';
  }
  return out + ".png";
}

// Returns the exit status: 0, or 1 when the folder or a file cannot be written.
int write_pngs(const AuditLog& log, const std::string& log_name, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr, "terrastat audit: --png %s: cannot create the folder: %s\n", dir.c_str(),
                 ec ? ec.message().c_str() : "not a directory");
    return 1;
  }
  for (std::size_t i = 0; i < log.tasks.size(); ++i) {
    constexpr int kPanel = 120;
    constexpr int kTitle = 40;
    using terrastat::render::draw_text;
    const terrastat::render::Rgb ink{0, 0, 0};
    terrastat::render::Image img(480, kTitle + 3 * kPanel, {255, 255, 255});
    // The title: which task of which log; then how to read the panels.
    const std::string task(log.tasks[i].name);
    draw_text(img, 10, 6, "Task " + task + ": timing histograms", ink, 2);
    draw_text(img, 10, 26, "log " + log_name + "; x: time [us], log2 bins; y: log10(count + 1)",
              ink);
    const char* panels[] = {"execution time", "response time", "release jitter"};
    const HistogramCounts* counts[] = {&log.counts[i].exec, &log.counts[i].response,
                                       &log.counts[i].jitter};
    const terrastat::render::Rgb colours[] = {{40, 90, 200}, {200, 90, 40}, {40, 160, 60}};
    for (int p = 0; p < 3; ++p) {
      const int y0 = kTitle + p * kPanel;
      draw_panel(img, y0, kPanel, *counts[p], colours[p]);
      draw_text(img, 10, y0 + 1, panels[p], ink);
    }
    const std::string name =
        png_name(static_cast<std::size_t>(log.tasks[i].rank), std::string(log.tasks[i].name));
    // Temporaries a killed earlier run left for this name ("NAME.tmp.PID", PID gone) are
    // removed so they do not pile up; a live run's are left alone.
    (void)terrastat::hal::remove_dead_temporaries(dir, {name});
    // Atomic (render::write_png → hal::write_file_atomic): an existing image is replaced
    // whole or not at all, nothing partial is left, a FIFO or device there is refused.
    std::string path = dir;
    path += '/';
    path += name;
    if (const std::string e = terrastat::render::write_png(img, path); !e.empty()) {
      std::fprintf(stderr, "terrastat audit: %s\n", e.c_str());
      return 1;
    }
    std::printf("wrote %s/%s (panels: execution, response, jitter; x in us, log counts)\n",
                dir.c_str(), name.c_str());
  }
  return 0;
}

// --blocking-us: a finite number of microseconds in [0, kMaxBlockingNs]; nullopt (and the
// message printed) otherwise. Range-checked before the conversion to nanoseconds, which
// overflowed for 1e308 and made every bound small.
std::optional<TimeNs> parse_blocking(const std::optional<std::string>& v) {
  if (!v) {
    return TimeNs{0};
  }
  constexpr double kMaxUs = static_cast<double>(kMaxBlockingNs) / 1e3;
  double x = 0.0;
  const char* end = v->data() + v->size();
  const auto [ptr, err] = std::from_chars(v->data(), end, x);
  if (err != std::errc() || ptr != end || !std::isfinite(x) || x < 0.0 || x > kMaxUs) {
    std::fprintf(stderr,
                 "terrastat audit: --blocking-us expects microseconds in [0, %.1e], got '%s'\n",
                 kMaxUs, v->c_str());
    return std::nullopt;
  }
  return static_cast<TimeNs>(std::llround(x * 1e3));
}

void print_verdict(const AuditAnalysis& an) {
  std::printf("\nverdict: %s; %llu deadline misses, %llu budget overruns observed\n",
              an.pass() ? "PASS (schedulable, every deadline and budget met)" : "FAIL",
              static_cast<unsigned long long>(an.misses),
              static_cast<unsigned long long>(an.overruns));
  for (const std::string& f : an.failures) {
    std::printf("  - %s\n", f.c_str());
  }
  for (const std::string& w : an.warnings) {
    std::printf("  warning: %s\n", w.c_str());
  }
}

int audit_body(std::span<const std::string_view> args, terrastat::cli::Report& report) {
  terrastat::cli::Args a(args, {"--blocking-us", "--png"}, {"--help"});
  if (a.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!a.ok() || a.positional().size() != 1) {
    std::fprintf(stderr, "terrastat audit: %s\n%s",
                 a.ok() ? "expected exactly one LOG file" : a.error().c_str(), kHelp);
    return 2;
  }
  const std::optional<TimeNs> blocking = parse_blocking(a.value("--blocking-us"));
  if (!blocking) {
    return 2;
  }
  const std::string& path = a.positional()[0];
  AuditLog log;
  if (const std::string e = read_audit_log(path, log); !e.empty()) {
    std::fprintf(stderr, "terrastat audit: %s: %s\n", path.c_str(), e.c_str());
    return 1;
  }
  const AuditAnalysis an = analyse_audit(log, *blocking);
  std::printf("audit log %s: version %u, %u tasks, snapshot %llu, %.3f s of releases\n",
              path.c_str(), log.header.version, log.header.task_count,
              static_cast<unsigned long long>(log.sequence),
              static_cast<double>(an.elapsed_ns) * 1e-9);
  if (log.header.boot_index != 0) {
    std::printf("boot %u\n", log.header.boot_index);
  }
  print_flags(log.header.flags);
  print_table(an);
  print_rta(an);
  print_verdict(an);
  if (const auto dir = a.value("--png");
      dir && write_pngs(log, path.substr(path.find_last_of('/') + 1), *dir) != 0) {
    return 1;
  }
  report.field("tasks", static_cast<std::uint64_t>(log.tasks.size()));
  report.field("pass", an.pass());
  return an.pass() ? 0 : 1;
}

int run_audit(std::span<const std::string_view> args) {
  return terrastat::cli::run_with_stdout_gate("audit", args, &audit_body);
}

}  // namespace

TERRASTAT_COMMAND(audit, "timing audit: per-task table, Liu-Layland, response-time analysis",
                  run_audit)
