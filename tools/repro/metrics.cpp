#include "tools/repro/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace terrastat::repro {
namespace {
double ratio(std::size_t a, std::size_t b, double empty) {
  return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : empty;
}
}  // namespace

namespace {

bool in_band(const CellEval& c, double r0, double r1) { return c.range >= r0 && c.range < r1; }

AtConfidence at_confidence(const std::vector<CellEval>& cells, std::size_t m, double conf,
                           double r0, double r1, std::size_t total) {
  AtConfidence a;
  a.confidence = conf;
  for (const CellEval& c : cells) {
    if (!in_band(c, r0, r1)) {
      continue;
    }
    const bool known = c.known[m];
    const bool obstacle = known && static_cast<double>(c.p_obstacle[m]) >= conf;
    const bool free = known && !obstacle && static_cast<double>(c.p_flat[m]) >= conf;
    a.obstacle_calls += obstacle ? 1U : 0U;
    a.tp += obstacle && c.truth ? 1U : 0U;
    a.fp += obstacle && !c.truth ? 1U : 0U;
    a.fn += !obstacle && c.truth ? 1U : 0U;
    a.free_calls += free ? 1U : 0U;
    a.free_correct += free && !c.truth ? 1U : 0U;
    a.unknown += !obstacle && !free ? 1U : 0U;
  }
  a.precision = ratio(a.tp, a.obstacle_calls, 0.0);
  a.recall = ratio(a.tp, a.tp + a.fn, 0.0);
  a.f1 = a.precision + a.recall > 0 ? 2 * a.precision * a.recall / (a.precision + a.recall) : 0;
  a.free_precision = ratio(a.free_correct, a.free_calls, 1.0);
  a.fraction_unknown = ratio(a.unknown, total, 0.0);
  return a;
}

// Average precision: precision at each true obstacle in rank order, averaged over all
// obstacles (ties broken by putting misses first: the pessimistic order). Unknown cells
// rank last and count as not found.
void ranking(std::vector<std::pair<float, bool>>& ranked, Scores& s) {
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : (!a.second && b.second);
  });
  std::size_t tp = 0;
  double ap = 0.0;
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    if (ranked[k].first < 0.0F) {
      break;
    }
    if (ranked[k].second) {
      ++tp;
      ap += static_cast<double>(tp) / static_cast<double>(k + 1);
    }
    const bool last_of_tie = k + 1 == ranked.size() || ranked[k + 1].first != ranked[k].first;
    if (last_of_tie && s.obstacles > 0) {
      s.pr_curve.push_back({ratio(tp, s.obstacles, 0.0), ratio(tp, k + 1, 0.0)});
    }
  }
  s.average_precision = s.obstacles > 0 ? ap / static_cast<double>(s.obstacles) : 0.0;
}

void finish_reliability(Reliability& r) {
  std::size_t known = 0;
  for (const std::size_t n : r.count) {
    known += n;
  }
  for (std::size_t b = 0; b < 10; ++b) {
    const std::size_t n = r.count[b];
    if (n == 0) {
      continue;
    }
    r.mean_p[b] /= static_cast<double>(n);
    r.frac_obstacle[b] /= static_cast<double>(n);
    r.ece += static_cast<double>(n) / static_cast<double>(known) *
             std::fabs(r.mean_p[b] - r.frac_obstacle[b]);
  }
}

}  // namespace

Scores score(const std::vector<CellEval>& cells, std::size_t m,
             const std::vector<double>& confidences, double r0, double r1) {
  Scores s;
  std::vector<std::pair<float, bool>> ranked;  // P(O) (unknown: −1, ranked last), truth
  for (const CellEval& c : cells) {
    if (!in_band(c, r0, r1)) {
      continue;
    }
    ++s.cells;
    s.obstacles += c.truth ? 1U : 0U;
    ranked.emplace_back(c.known[m] ? c.p_obstacle[m] : -1.0F, c.truth);
    if (c.known[m]) {
      const double p = static_cast<double>(c.p_obstacle[m]);
      const auto b = static_cast<std::size_t>(std::clamp(p * 10.0, 0.0, 9.0));
      ++s.reliability.count[b];
      s.reliability.mean_p[b] += p;
      s.reliability.frac_obstacle[b] += c.truth ? 1.0 : 0.0;
    }
  }
  for (const double conf : confidences) {
    s.at.push_back(at_confidence(cells, m, conf, r0, r1, s.cells));
  }
  ranking(ranked, s);
  finish_reliability(s.reliability);
  return s;
}

}  // namespace terrastat::repro
