#pragma once
// One run of the reproduction: a simulated sequence through the terrain map, then the four
// detectors on the same map (the paper's method, the fine-grid step default, the
// GESTALT-style heuristic and the Stanley-style point-pair test, the last fed from the
// map's accepted-return hook), and the world's ground truth for every observed cell.
// Tools only: allocates freely.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "tools/render/image.hpp"
#include "tools/sim/ground_truth.hpp"
#include "tools/sim/sequence_file.hpp"
#include "tools/sim/world.hpp"

namespace terrastat::repro {

inline constexpr std::size_t kMethods = 4;
inline constexpr std::array<const char*, kMethods> kMethodNames = {"fine_step (new default)",
                                                                   "paper", "GESTALT", "Stanley"};

struct CellEval {
  double x = 0.0;  // centre, m
  double y = 0.0;
  double range = 0.0;  // from the vehicle's last position, m
  bool truth = false;
  double relief = 0.0;
  bool edge = false;           // truth obstacle with a free 4-neighbour
  bool near_obstacle = false;  // truth free with a truth obstacle among its 8 neighbours
  std::array<bool, kMethods> known{};
  std::array<float, kMethods> p_obstacle{};
  std::array<float, kMethods> p_flat{};
  // fine_step with the flat prior on the rise (rise_prior_flat_weight = 0: the method before
  // the prior), for the before/after comparison on the same replay.
  bool flat_prior_known = false;
  float flat_prior_p_obstacle = 0.0F;
  float flat_prior_p_flat = 0.0F;
  // fine_step without the face-edge rule (claim_edge_faces = false: the detector before it),
  // for the before/after comparison on the same replay.
  bool no_claim_known = false;
  float no_claim_p_obstacle = 0.0F;
  float no_claim_p_flat = 0.0F;
};

// The cells with fine_step's call replaced by its flat-prior call (method 0 of score()).
std::vector<CellEval> with_flat_prior(std::vector<CellEval> cells);
// The cells with fine_step's call replaced by its call without the face-edge rule.
std::vector<CellEval> without_face_rule(std::vector<CellEval> cells);

struct RunOptions {
  TerrainMapConfig map;  // 60 m × 60 m, 0.2 m, inverse-variance weights by default
  TravConfig trav;       // the fine-step parameters; each method's own is set inside
  sim::TruthParams truth;
  double max_range = 30.0;  // cells scored out to this distance
  int render_px = 0;        // > 0: keep each method's trinary map at 95 % as an image
};

struct RunResult {
  std::vector<CellEval> cells;  // observed cells (the block has returns) within max_range
  std::array<render::Image, kMethods> trinary;  // when render_px > 0
  std::uint64_t returns = 0;
  std::size_t batches = 0;
};

RunResult run_sequence(const sim::World& world, const sim::Sequence& seq, const RunOptions& o);

}  // namespace terrastat::repro
