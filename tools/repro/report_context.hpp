#pragma once
// What the sections of `terrastat reproduce` share (tools/repro/report*.cpp): the report's
// text being built, its figures, and what the findings section states, measured. One Ctx
// per run, owned by reproduce() (report.cpp); single-threaded, allocates freely (a tool).
#include <array>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "tools/render/image.hpp"
#include "tools/repro/report.hpp"
#include "tools/sim/world_file.hpp"

namespace terrastat::repro::report_detail {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;
inline const std::vector<double> kConf = {0.99, 0.95, 0.90, 0.85};

// Markdown text, printf-style.
class Md {
 public:
  void f(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    s_ += buf;
  }
  [[nodiscard]] const std::string& str() const { return s_; }

 private:
  std::string s_;
};

struct Ctx {
  explicit Ctx(const ReportOptions& opts) : o(opts) {}
  const ReportOptions& o;
  Md md;
  std::vector<std::pair<std::string, render::Image>> images;  // name → image
  std::string error;
  // What the findings section states, measured.
  bool weighted_le_simple = true;
  double best_sigma_gain_mm = 0.0;
  std::vector<std::array<double, 3>> sigma_rows;  // simple, weighted, paper's gain (mm)
  bool counts_monotone = true;
  std::size_t paper_95_err = 0;
  std::size_t gestalt_err = 0;
  std::size_t fine_95_err = 0;
  std::size_t fine_95_err_true = 0;
  int wins_f1 = 0;
  int wins_ap = 0;
  int scenarios = 0;
  double ece_single = 0.0;
  double ece_drive = 0.0;
  double prec95_single = 0.0;
  double prec95_drive = 0.0;
  double free95_single = 0.0;
  double free95_drive = 0.0;
  double unknown95_single = 0.0;
  double unknown95_drive = 0.0;
  // The same cells with fine_step's flat prior on the rise (before issue 13's prior).
  double flat_prior_ece_single = 0.0;
  double flat_prior_ece_drive = 0.0;
  double flat_prior_unknown95_drive = 0.0;
  double flat_prior_prec95_drive = 0.0;
  // The same cells without the face-edge rule (claim_edge_faces = false).
  double no_claim_prec95_single = 0.0;
  double no_claim_prec95_drive = 0.0;
  double no_claim_recall95_single = 0.0;
  double no_claim_recall95_drive = 0.0;
  double recall95_single = 0.0;
  double recall95_drive = 0.0;
  // fine_step's false obstacle calls at 95 %: all, next to a true obstacle cell, P(O) > 0.999.
  std::array<std::size_t, 3> false95_single{};
  std::array<std::size_t, 3> false95_drive{};

  bool world(const std::string& name, sim::World& w) {
    if (std::string e = sim::load_world(o.worlds_dir + "/" + name, w); !e.empty()) {
      error = e;
      return false;
    }
    return true;
  }
};

// The sections, in the order reproduce() writes them; each appends to c.md and c.images,
// and sets c.error when an input is missing.
void experiment_sigma(Ctx& c);       // report_sigma.cpp, §4.2.1
void experiment_counts(Ctx& c);      // report_counts.cpp, §4.2.2
void experiment_scoreboard(Ctx& c);  // report_scoreboard.cpp
void experiment_alignment(Ctx& c);   // report_alignment.cpp
void experiment_rollover(Ctx& c);    // report_rollover.cpp
void findings(Ctx& c);               // report_findings.cpp

}  // namespace terrastat::repro::report_detail
