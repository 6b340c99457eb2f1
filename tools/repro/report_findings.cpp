// Section 6 of `terrastat reproduce`: where the results match the paper's shape, where not,
// and why, stated from what the other sections measured.
#include "tools/repro/report_context.hpp"

namespace terrastat::repro::report_detail {
namespace {

// The cell-by-cell analysis of the training seeds' false calls (docs/traversability.md, "What
// the rule leaves"): measured once with a dump that is not part of the tool, so stated, not
// recomputed; the rest of the paragraph findings_detector wrote.
void findings_training_analysis(Ctx& c) {
  c.md.f(
      "The false calls on the training seeds' drives were analysed cell by cell "
      "(docs/traversability.md, \"What the rule leaves\"): of 50 (of 984 calls) before the "
      "rule's last change, 32 were returns in front of a face standing in the neighbour, 4 an "
      "object's "
      "top carried past its far edge by range noise, 6 the end of a berm (a slope of 0.4–0.5 "
      "read as a step across the 1.2 m patch), 6 a canopy above the 2.5 m clearance, 2 of "
      "few returns. The second claim test (a neighbour spanning the sliver's heights: an "
      "object's top corner in front of the line) and a ground tolerance that holds an "
      "accumulated map's vertical scatter (0.3 m, fitted on those seeds) leave 41 there: 23 "
      "faces (6 slivers whose many returns reach beyond the 5 cm zone, as the chance that all "
      "n lie in a fixed zone falls with n; 4 tops' corners whose neighbour does not reach "
      "2σ below them; 8 tall faces or a vehicle's corner with returns on both sides of the "
      "zone; 5 others), the 4 tops, 6 berm, 6 canopy, 2 few-return cells. Telling the faces "
      "apart needs a per-cell statistic of the returns' distances to the edge (not done); the "
      "berm and the canopy need a rise scaled by distance and a clearance (not done).\n");
}

// The new default's calibration and edge alignment (section 6).
void findings_detector(Ctx& c) {
  c.md.f(
      "- **Calibration (target ECE ≤ 0.05): single scans %.3f (%s), accumulated scans %.3f "
      "(%s); with the flat prior on the rise (the method before the prior, on the same "
      "replays) %.3f and %.3f.** Unknown at 95 %% is %.2f on single scans and %.2f on drives "
      "(flat prior: %.2f on drives). Obstacle calls at 95 %% are %.1f %% / %.1f %% true "
      "obstacles (single / accumulated; target ≥ 95 %%: %s; flat prior on drives %.1f %%); "
      "free calls at 95 %% are %.2f %% / %.2f %% truly free (target ≥ 95 %%). What was wrong "
      "on accumulated maps was the prior, not the variance: on the urban VLP-16 drive, flat "
      "fine cells away from objects give E[(error of the mean / its σ)²] of 0.8–1.1 in every "
      "range band and count of poses (per-pose statistics, core/terrain/pass_stats.hpp), and "
      "steps between two of them 0.25–1.14 against the pair variance (its σ never short by "
      "more than 7 %%); but a far cell whose "
      "neighbour was seen by another pose measures a rise of 0.4–0.6 m with σ ≈ 0.27 m, which "
      "a flat prior on the true rise turns into P(O) 0.5–0.8 though the ground is flat. The "
      "prior on the rise (docs/traversability.md, \"Prior on the rise\") says most rises are "
      "flat ground; its weight (0.95) is the log-loss minimum on training seeds (each "
      "scenario's seed + 1000, the same worlds), so these scenarios are held out. Of the "
      "false obstacle calls at 95 %%, %zu of %zu (single scans) and %zu of %zu (drives) are "
      "next to a true obstacle cell, and %zu and %zu have P(O) > 0.999: mostly cells in front "
      "of a vertical face that the face's returns spill into (range noise and the pose's "
      "error move them by 2–5 cm, and many faces in the worlds lie on grid lines), which no "
      "prior changes. The face-edge rule (docs/traversability.md, \"A face on a cell's "
      "edge\") takes a fine cell whose returns more than 0.3 m above its lowest all lie "
      "within 5 cm of the edge their rays leave it by (any other returns being ground inside "
      "it), beyond which the neighbour holds the step or spans the cell's heights, as a "
      "sliver of that neighbour's face: without it, on the same replays, obstacle calls at "
      "95 %% were %.1f %% / %.1f %% true with recall %.3f / %.3f (with it %.3f / %.3f). ",
      c.ece_single, c.ece_single <= 0.05 ? "met" : "missed", c.ece_drive,
      c.ece_drive <= 0.05 ? "met" : "missed", c.flat_prior_ece_single, c.flat_prior_ece_drive,
      c.unknown95_single, c.unknown95_drive, c.flat_prior_unknown95_drive, 100.0 * c.prec95_single,
      100.0 * c.prec95_drive,
      c.prec95_single >= 0.95 && c.prec95_drive >= 0.95 ? "met"
      : c.prec95_single >= 0.95                         ? "met on single scans only"
                                                        : "missed",
      100.0 * c.flat_prior_prec95_drive, 100.0 * c.free95_single, 100.0 * c.free95_drive,
      c.false95_single[1], c.false95_single[0], c.false95_drive[1], c.false95_drive[0],
      c.false95_single[2], c.false95_drive[2], 100.0 * c.no_claim_prec95_single,
      100.0 * c.no_claim_prec95_drive, c.no_claim_recall95_single, c.no_claim_recall95_drive,
      c.recall95_single, c.recall95_drive);
  findings_training_analysis(c);
  c.md.f(
      "- **Edge alignment (target: found edge cells change by < 5 %%):** see section 4. "
      "Counting every edge cell with returns, the shift changes which cells on the box's "
      "shadowed far side are scored at all (there the lidar sees the top and nothing "
      "beyond, so no step test can find the edge); counting the edges whose both sides were "
      "seen is the measure of the detector.\n");
}

}  // namespace

void findings(Ctx& c) {
  c.md.f("## 6. Where the results match the paper's shape, where not, and why\n\n");
  c.md.f(
      "- **Weighted ≤ simple in σ (§4.2.1): %s.** Gain of weighting (simple − weighted) "
      "here vs the paper:",
      c.weighted_le_simple ? "matches" : "does not hold in every set-up");
  for (const auto& r : c.sigma_rows) {
    c.md.f(" %.1f vs %.1f mm;", r[0] - r[1], r[2]);
  }
  c.md.f(
      " the shape matches: a small gain with the 12° and 20° lasers (both see the overlap at "
      "similar, short ranges, so range weighting has little to choose between) and a clear "
      "one when the 3.8° laser adds long-range returns. Absolute σ differs (ours %.0f–%.0f "
      "mm, the paper's 36–86 mm): our attitude error is drawn once per scan from U(0, a) as "
      "printed, so its mean a/2 tilts whole scans; the paper's Gazebo INS model is not "
      "given. Weighting by range cannot remove an error that every return of a scan shares.\n",
      c.sigma_rows.empty() ? 0.0 : c.sigma_rows.front()[1],
      c.sigma_rows.empty() ? 0.0 : c.sigma_rows[1][0]);
  c.md.f(
      "- **Counts fall with confidence (Tables 2–3): %s; more phantoms with attitude error, "
      "and the heuristic flags far more than the probabilistic map (%zu vs %zu cells at 95 %%): "
      "matches.** Absolute counts differ (our world, our lasers' reach); with error, the paper's "
      "method flags few cells, but so few of them are obstacles that it misses most of the "
      "blocks, which the paper could not measure without ground truth. The new default flags "
      "%zu cells at 95 %% with 1° error, %zu of them true obstacles.\n",
      c.counts_monotone ? "matches" : "**not monotone**", c.gestalt_err, c.paper_95_err,
      c.fine_95_err, c.fine_95_err_true);
  c.md.f(
      "- **The paper's method as a detector: matches the issue's real-data finding.** Its F1 "
      "at 95 %% is 0.03–0.35 in every scenario: a face sampled from bottom to top has spread "
      "h/√12, which the printed method reads as uncertainty of the cell height, so the "
      "taller the object the less sure the step; and pooling before the step averages away "
      "edges that fall inside a 0.4 m cell (section 4).\n");
  c.md.f(
      "- **New default vs the baselines:** best F1 at 95 %% in %d of %d scenarios and best "
      "average precision in %d of %d. %s Its recall is limited by thin or porous objects "
      "seen by few returns and by interiors of objects whose top looks flat: the detector "
      "finds a rise within two fine cells (0.4 m) of the cell, not an object's interior.\n",
      c.wins_f1, c.scenarios, c.wins_ap, c.scenarios,
      c.wins_f1 == c.scenarios && c.wins_ap == c.scenarios
          ? "It is ahead everywhere."
          : "Where it is not (the scenario rows above), the cause is below.");
  findings_detector(c);
  c.md.f(
      "- **Stanley and GESTALT on accumulated maps collapse** (F1 0.05–0.5): both read raw "
      "height differences, and pooled passes with independent attitude errors per sector "
      "make differences of 0.15–0.35 m on flat ground at range; Stanley's time-growing "
      "variance (q = 0.002 m²/s) is far below a 0.3° attitude error at 10–30 m. On single "
      "scans they are strong, as the issue's real-data numbers say.\n\n");
}

}  // namespace terrastat::repro::report_detail
