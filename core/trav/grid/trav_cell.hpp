#pragma once
// One traversability cell and the three interpretations of §3.4.4.2 (docs/traversability.md).
// Every analysis (the probabilistic step hazard, the GESTALT-style heuristic, the
// Stanley-style point-pair test) writes this type, so tools compare them cell by cell.
// A cell without enough data is kUnknown in every interpretation, never a cost of 0.
#include <cstdint>
#include <type_traits>

namespace terrastat {

enum class TravState : std::uint8_t {
  kUnknown = 0,  // the cell, or all four of its neighbours, lack data
  kKnown = 1,
};

struct TravCell {
  float p_obstacle = 1.0F;         // P(O)
  float p_flat = 0.0F;             // P(T), kept separately so both tails stay resolved
  float dz_m = 0.0F;               // step Δz (eq. 13) of the deciding neighbour
  float sigma2_m2 = 0.0F;          // variance of that step, σ_c² + σ_i²
  float mean_z_m = 0.0F;           // the coarse cell's weighted mean elevation
  float obstacle_height_m = 0.0F;  // §3.4.1: 2·(z̄_c − lowest neighbour mean), >= 0
  std::uint32_t returns = 0;       // returns pooled into the coarse cell (saturating)
  TravState state = TravState::kUnknown;
  std::uint8_t neighbours = 0;  // neighbours with data (0..4)
  std::uint16_t reserved = 0;

  [[nodiscard]] bool known() const noexcept { return state == TravState::kKnown; }
};
static_assert(sizeof(TravCell) == 32);
static_assert(std::is_trivially_copyable_v<TravCell>);

// Interpretation 1: occupied / free / unknown at a confidence level.
enum class Trinary : std::uint8_t { kUnknown = 0, kFree = 1, kObstacle = 2 };

// Three-way at a confidence level c (paper §3.4.4.2; paper-notes §4): obstacle where
// P(O) >= c, free where P(T) >= c, unknown otherwise — where the data are too uncertain for
// either call, and where the cell lacks data. An uncertain cell is never free. For c above
// one half at most one of the two holds; below one half both can, and obstacle wins (the
// safe call). Each test reads its own stored tail (P(O) or P(T)), so a 99.99 % level stays
// resolved in float storage where the other probability is close to one.
inline Trinary trinary(const TravCell& c, double confidence) noexcept {
  if (!c.known()) {
    return Trinary::kUnknown;
  }
  if (static_cast<double>(c.p_obstacle) >= confidence) {
    return Trinary::kObstacle;
  }
  return static_cast<double>(c.p_flat) >= confidence ? Trinary::kFree : Trinary::kUnknown;
}

// Interpretation 2: traversal cost = P(O). `known` false means there is no cost to read.
struct Cost {
  bool known = false;
  double cost = 0.0;
};
inline Cost traversal_cost(const TravCell& c) noexcept {
  return c.known() ? Cost{true, static_cast<double>(c.p_obstacle)} : Cost{};
}

// Interpretation 3: cost up to P_max, impassable at or above it.
enum class HybridClass : std::uint8_t { kUnknown = 0, kCost = 1, kLethal = 2 };
struct HybridCost {
  HybridClass kind = HybridClass::kUnknown;
  double cost = 0.0;  // P(O) when kind == kCost
};
inline HybridCost hybrid_cost(const TravCell& c, double p_max) noexcept {
  if (!c.known()) {
    return HybridCost{};
  }
  const auto p = static_cast<double>(c.p_obstacle);
  return p >= p_max ? HybridCost{HybridClass::kLethal, 1.0} : HybridCost{HybridClass::kCost, p};
}

}  // namespace terrastat
