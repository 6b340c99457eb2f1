// fine_step_cell_blocks (the per-block path FineStepGrid takes when fine_margin_cells ==
// block_cells) against fine_step_cell (the per-cell patch walk, itself checked against the
// loop over every pair in fine_step_pairs_test.cpp), bit for bit, on hand-built fine cells
// whose tops, bottoms, variances and shared pose errors are small dyadic numbers: their
// keys are exact, so many cells have several pairs with the same largest key and different
// rises and variances, and only the first of them in the patch's scan order gives the right
// answer (the ingested maps of fine_step_pairs_test.cpp almost never tie). Invalid cells and
// a window whose storage wraps and whose edge cuts the patch are included.
//
// Negative controls (tried by hand when this was written): taking the last of equal keys
// instead of the first (order > best_order) fails 406 of these cells, ignoring the order of
// equal keys found block by block (key > best only) 16; halving the block bound's variance
// fails 574 checks of fine_step_pairs_test.cpp, whose margin-2 maps take this path.
//
// The second case sets far-edge bits (FineDerived::far_edges, the face-edge rule of
// face_edge.hpp) on about half the cells, so own fine cells are taken as slivers of a
// neighbour's face (not higher ends), sometimes all of a block's (the cell is unknown): the
// block path's own sliver branch, compared with the per-cell path's. Negative control (tried
// by hand): the block path not skipping slivers (its sliver test in fine_step_decide_blocks
// made false) fails 823 of its 14 400 cells and none of the first case's.
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "core/trav/step/face_edge.hpp"
#include "core/trav/step/fine_step.hpp"
#include "core/trav/step/fine_step_blocks.hpp"

using namespace terrastat;

namespace {

bool same_bits(const TravCell& a, const TravCell& b) {
  const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
  return bits(a.p_obstacle) == bits(b.p_obstacle) && bits(a.p_flat) == bits(b.p_flat) &&
         bits(a.dz_m) == bits(b.dz_m) && bits(a.sigma2_m2) == bits(b.sigma2_m2) &&
         bits(a.mean_z_m) == bits(b.mean_z_m) &&
         bits(a.obstacle_height_m) == bits(b.obstacle_height_m) && a.returns == b.returns &&
         a.state == b.state && a.neighbours == b.neighbours && a.reserved == b.reserved;
}

// With `edges`, half the cells get a random non-empty set of far edges (drawn after the rest,
// so the first case's cells are the ones it always had).
FineDerived random_cell(std::mt19937_64& rng, bool edges) {
  std::uniform_int_distribution<int> pick(0, 3);
  static constexpr double kLevel[] = {0.0, 0.25, 0.5, 1.0};
  static constexpr double kRelief[] = {0.0, 0.0625, 0.125, 0.25};
  static constexpr double kVar[] = {1.0 / 16, 1.0 / 64, 1.0 / 256, 1.0 / 1024};
  static constexpr float kShared[] = {0.0F, 1.0F / 64, 1.0F / 32, 1.0F / 16};
  FineDerived d;
  d.returns = static_cast<std::uint32_t>(pick(rng));
  d.valid = d.returns > 0 && pick(rng) != 0;
  d.mean = kLevel[pick(rng)];
  d.sw = static_cast<double>(1 + pick(rng));
  const double h = kRelief[pick(rng)];
  d.hi = d.mean + h;
  d.lo = d.mean - h;
  d.var = kVar[pick(rng)];
  for (std::size_t k = 0; k < kPoseSlots; ++k) {
    d.pose[k] = static_cast<std::uint32_t>(pick(rng));  // 0: none; ids 1..3 often shared
    d.shared[k] = kShared[pick(rng)];
  }
  if (edges) {
    std::uniform_int_distribution<unsigned> bits(1, 15);
    d.far_edges = pick(rng) < 2 ? static_cast<std::uint8_t>(bits(rng)) : std::uint8_t{0};
  }
  return d;
}

// Cells whose largest key is reached by pairs with different (rise, variance): where taking
// another of the equal pairs than the first would change the output.
bool has_tie(const RingWindow& fine, const std::vector<FineDerived>& derived, CellIndex block,
             std::int32_t bc, const TravConfig& cfg) {
  const std::int32_t m = cfg.fine_margin_cells;
  const CellIndex f0{block.x * bc, block.y * bc};
  double best = -std::numeric_limits<double>::infinity();
  double e0 = 0.0;
  double v0 = 0.0;
  bool tie = false;
  for (std::int32_t j = -m; j < bc + m; ++j) {
    for (std::int32_t i = -m; i < bc + m; ++i) {
      const CellIndex g{f0.x + i, f0.y + j};
      if (!fine.contains(g) || !derived[fine.slot(g)].valid) {
        continue;
      }
      const FineDerived& lo = derived[fine.slot(g)];
      for (std::int32_t oj = 0; oj < bc; ++oj) {
        for (std::int32_t oi = 0; oi < bc; ++oi) {
          const CellIndex f{f0.x + oi, f0.y + oj};
          const FineDerived& hi = derived[fine.slot(f)];
          if (!hi.valid) {
            continue;
          }
          const double e = hi.hi - lo.lo;
          const double v = f == g ? hi.var : pair_variance(hi, lo, cfg.min_sigma2_m2);
          const double gap = e - cfg.dz_max_m;
          const double key = gap * std::fabs(gap) / v;
          if (key > best) {
            best = key;
            e0 = e;
            v0 = v;
            tie = false;
          } else if (key == best && (e != e0 || v != v0)) {
            tie = true;
          }
        }
      }
    }
  }
  return tie;
}

struct Compared {
  std::size_t cells = 0;
  std::size_t known = 0;
  std::size_t ties = 0;
  std::size_t mismatches = 0;
  std::size_t with_sliver = 0;  // cells with at least one own fine cell a sliver
  std::size_t all_sliver = 0;   // cells whose valid own fine cells are all slivers
};

// Of block b's own fine cells: how many are valid, and of those slivers of a neighbour's face.
std::pair<std::size_t, std::size_t> own_slivers(const RingWindow& fine,
                                                const std::vector<FineDerived>& derived,
                                                CellIndex b, std::int32_t bc, double dz_max) {
  std::size_t valid = 0;
  std::size_t slivers = 0;
  for (std::int32_t j = 0; j < bc; ++j) {
    for (std::int32_t i = 0; i < bc; ++i) {
      const CellIndex f{b.x * bc + i, b.y * bc + j};
      const FineDerived& d = derived[fine.slot(f)];
      valid += d.valid ? 1U : 0U;
      slivers += d.valid && sliver_of_neighbour(fine, derived.data(), f, d, dz_max) ? 1U : 0U;
    }
  }
  return {valid, slivers};
}

// 400 rounds of random fine cells on a 12 × 12 window: every cell by both paths.
Compared compare_paths(bool edges, std::uint64_t seed) {
  constexpr std::int32_t kBc = 2;
  std::mt19937_64 rng(seed);
  TravConfig cfg;
  cfg.fine_margin_cells = kBc;
  cfg.min_sigma2_m2 = 1.0 / 4096;
  // Storage wraps (the origin is not a multiple of the size) and the window is small enough
  // that a third of the cells have part of their patch outside it.
  const RingWindow fine(12, 12, CellIndex{-6, 10});
  const RingWindow blocks(6, 6, CellIndex{-3, 5});
  std::vector<FineDerived> derived(fine.cell_count());
  std::vector<FineBlock> summary(blocks.cell_count());
  constexpr std::size_t kOwn = std::size_t{kBc} * kBc;
  constexpr std::size_t kSide = std::size_t{3} * kBc;
  constexpr std::size_t kPatch = kSide * kSide;
  std::vector<double> own_hi(kOwn), own_var(kOwn), patch_lo(kPatch), patch_var(kPatch),
      bound(kPatch), seed_v(kOwn);
  std::vector<std::int32_t> own_at(kOwn), patch_at(kPatch);
  std::vector<const FineDerived*> own_d(kOwn), patch_d(kPatch);
  const FineScratch scratch{own_hi,    own_var,  own_at,  own_d, patch_lo,
                            patch_var, patch_at, patch_d, bound, seed_v};
  Compared c;
  for (int round = 0; round < 400; ++round) {
    cfg.dz_max_m = round % 2 == 0 ? 0.25 : 0.5;  // dyadic, so gaps are exact
    for (FineDerived& d : derived) {
      d = random_cell(rng, edges);
    }
    for (std::int32_t ly = 0; ly < blocks.ny(); ++ly) {
      for (std::int32_t lx = 0; lx < blocks.nx(); ++lx) {
        const CellIndex b{blocks.origin().x + lx, blocks.origin().y + ly};
        summarise_block(fine, derived.data(), b, kBc, summary[blocks.slot(b)]);
      }
    }
    for (std::int32_t ly = 0; ly < blocks.ny(); ++ly) {
      for (std::int32_t lx = 0; lx < blocks.nx(); ++lx) {
        const CellIndex b{blocks.origin().x + lx, blocks.origin().y + ly};
        const TravCell want = fine_step_cell(fine, derived.data(), b, kBc, cfg, scratch);
        const TravCell got =
            fine_step_cell_blocks(fine, derived.data(), blocks, summary.data(), b, kBc, cfg);
        ++c.cells;
        c.known += want.known() ? 1U : 0U;
        c.ties += want.known() && has_tie(fine, derived, b, kBc, cfg) ? 1U : 0U;
        c.mismatches += same_bits(want, got) ? 0U : 1U;
        // Coverage of the sliver branch (the rule itself is face_edge_test.cpp's).
        const auto [valid, slivers] = own_slivers(fine, derived, b, kBc, cfg.dz_max_m);
        c.with_sliver += slivers > 0 ? 1U : 0U;
        c.all_sliver += valid > 0 && slivers == valid ? 1U : 0U;
      }
    }
  }
  return c;
}

}  // namespace

TEST_CASE("fine step: the per-block path gives the per-cell path's cells, ties included",
          "[trav][fine]") {
  const Compared c = compare_paths(false, 11);
  CHECK(c.mismatches == 0);
  // Coverage: most cells decided, and many decided among equal keys.
  CHECK(c.cells == std::size_t{400} * 36);
  CHECK(c.known > c.cells / 2);
  CHECK(c.ties > c.cells / 50);
  CHECK(c.with_sliver == 0);  // no edge bits: the sliver branch is the second case's
}

TEST_CASE("fine step: the per-block path gives the per-cell path's cells, slivers included",
          "[trav][fine]") {
  const Compared c = compare_paths(true, 12);
  CHECK(c.mismatches == 0);
  // Coverage: many cells with a sliver among their own fine cells, some made unknown by
  // slivers alone, and still most decided, some among equal keys.
  CHECK(c.cells == std::size_t{400} * 36);
  CHECK(c.with_sliver > c.cells / 10);
  CHECK(c.all_sliver > c.cells / 200);
  CHECK(c.known > c.cells / 3);
  CHECK(c.ties > c.cells / 100);
}
