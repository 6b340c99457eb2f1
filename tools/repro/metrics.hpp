#pragma once
// Scores of one detector against ground truth: precision, recall and F1 of obstacle cells
// at a confidence (trinary: obstacle where P(O) >= c), how pure the free calls are, the
// fraction left unknown, average precision of P(O) as a ranking, and calibration (a
// reliability diagram in 10 bins of P(O) and its expected calibration error).
#include <array>
#include <cstddef>
#include <vector>

#include "tools/repro/experiment.hpp"

namespace terrastat::repro {

struct AtConfidence {
  double confidence = 0.0;
  std::size_t obstacle_calls = 0;
  std::size_t tp = 0;
  std::size_t fp = 0;
  std::size_t fn = 0;
  std::size_t free_calls = 0;
  std::size_t free_correct = 0;
  std::size_t unknown = 0;  // known-but-uncertain plus no-verdict cells
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double free_precision = 0.0;
  double fraction_unknown = 0.0;
};

struct Reliability {
  std::array<std::size_t, 10> count{};
  std::array<double, 10> mean_p{};
  std::array<double, 10> frac_obstacle{};
  double ece = 0.0;
};

struct Scores {
  std::size_t cells = 0;
  std::size_t obstacles = 0;
  std::vector<AtConfidence> at;
  double average_precision = 0.0;
  Reliability reliability;
  // The precision/recall curve over thresholds of P(O) (for the plot).
  std::vector<std::array<double, 2>> pr_curve;
};

// Cells with range in [r0, r1) only.
Scores score(const std::vector<CellEval>& cells, std::size_t method,
             const std::vector<double>& confidences, double r0 = 0.0, double r1 = 1e9);

}  // namespace terrastat::repro
