#pragma once
// Parameters of the probabilistic step-hazard analysis (paper §3.4; docs/traversability.md).
#include <cstdint>

namespace terrastat {

// Which detector fills the traversability grid.
enum class TravMethod : std::uint8_t {
  // The default (docs/traversability.md, "Fine-grid step"): steps between the fine cells of
  // a patch around the cell, each fine cell's height range (from its terrain spread) as step
  // evidence, and the variance of the means (not the spread) as the step's uncertainty.
  kFineStep,
  // The paper's printed method (eq. 13–18): coarse-cell means, the spread as uncertainty.
  kPaper,
};

// kFineStep: the variance of a fine cell's mean (docs/traversability.md).
enum class MeanVariance : std::uint8_t {
  // From the per-pose statistics (core/terrain/pass_stats.hpp): each pose's returns share
  // its attitude and position error, poses are independent; a step between two cells whose
  // heaviest pose is the same one has that pose's common error removed.
  kPerPose,
  kIndependent,  // 1/S_w: every return independent (the variance of the mean as printed)
  kShared,       // n/S_w: the mean return variance, all returns sharing one error
};

// Which neighbour decides a cell's step hazard (kPaper only).
enum class NeighbourRule : std::uint8_t {
  kMaxStep,         // the paper's eq. 13: the neighbour with the largest |z̄_c − z̄_i|
  kMaxProbability,  // stricter: P(O) for every neighbour, the largest wins
};

struct TravConfig {
  TravMethod method = TravMethod::kFineStep;
  double dz_max_m = 0.35;         // step height threshold Δz_max (§4.2.2: 350 mm)
  std::uint32_t min_returns = 1;  // a coarse cell with fewer returns holds no data
  NeighbourRule rule = NeighbourRule::kMaxStep;
  // Trinary map: obstacle where P(O) >= confidence, free where P(T) >= confidence, else
  // unknown.
  double confidence = 0.95;
  double p_max = 0.8;  // hybrid map: cost P(O) below p_max, lethal at or above
  // σ² floor of a cell: max(weighted spread, 1/S_w if floor_from_sw, min_sigma2_m2). 1/S_w
  // is the variance of the cell's mean when the terrain weights are inverse variances; with
  // uniform or eq. 5 weights it is not a variance (the loader refuses the combination).
  bool floor_from_sw = true;
  double min_sigma2_m2 = 1e-6;
  // kFineStep: fine cells around the cell's own that its steps may reach (0 .. block_cells).
  std::int32_t fine_margin_cells = 2;
  // kFineStep: fine cells with data needed in that patch, else the cell is unknown.
  std::uint32_t min_patch_cells = 2;
  // kFineStep: the part of a fine cell's spread that measurement noise explains,
  // κ·(n − 1)/S_w (its expectation for independent inverse-variance returns), is removed
  // before the rest is read as terrain relief; κ = 0 keeps the whole spread.
  double noise_spread_factor = 1.0;
  // kFineStep: a fine cell's top and bottom are its mean ± relief_sigmas·(terrain spread):
  // √3 for a uniformly sampled face (range 2√3σ), 1 for two equal levels (range 2σ).
  double relief_sigmas = 1.0;
  // kFineStep: the variance of a fine cell's mean and the noise part of its spread.
  MeanVariance mean_variance = MeanVariance::kPerPose;

  // kFineStep: the prior on the deciding rise (core/trav/step/rise_prior.hpp): with
  // probability rise_prior_flat_weight flat ground, N(0, rise_prior_flat_sigma_m²), else
  // spread evenly over rises ≥ 0 at (1 − weight)/rise_prior_span_m per metre. Weight 0: the
  // flat prior on the rise (rise_probability, the method before issue 13's calibration).
  double rise_prior_flat_weight = 0.95;
  double rise_prior_flat_sigma_m = 0.05;
  double rise_prior_span_m = 3.0;
  // kFineStep: a fine cell whose returns above its ground all lie along a far edge (the
  // terrain map's edge_zone_m, edge_ground_m), beyond which the neighbour holds the step and stands
  // higher, is not a higher end of its cell's rises (core/trav/step/face_edge.hpp: a face on the
  // line between two cells is the cell's beyond). false: the detector before it, bit for bit.
  bool claim_edge_faces = true;
};

// nullptr when usable, else what is wrong.
const char* check_config(const TravConfig& c) noexcept;

}  // namespace terrastat
