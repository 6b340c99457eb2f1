#pragma once
// Stage 1 of the step hazard (step_prepare, kMaxStep) for kChunk cells at once, on
// structure-of-arrays copies of each cell and its four neighbours, so it vectorises; the
// chunk's steps go to the kernel as one batch. Both updates (the full one by rows, the
// incremental one by gathering its marked cells) go through here, with the same
// selections in the same order as step_prepare, made only of comparisons, selects,
// subtractions and additions, which no compiler may contract or reassociate.
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/trav/step/step_batch.hpp"

namespace terrastat {

inline constexpr std::size_t kChunk = kStepBatch;
// Neighbour order, the order of step_prepare (the first of equal steps wins).
inline constexpr std::size_t kEast = 0;
inline constexpr std::size_t kWest = 1;
inline constexpr std::size_t kNorth = 2;
inline constexpr std::size_t kSouth = 3;

// All arrays members of one object, so the compiler knows they do not overlap.
struct CellChunk {
  using Lanes = std::array<double, kChunk>;
  Lanes mean{};  // the cells (valid: 1 or 0)
  Lanes sigma2{};
  Lanes valid{};
  std::array<Lanes, 4> nb_mean{};  // their neighbours, east, west, north, south
  std::array<Lanes, 4> nb_sigma2{};
  std::array<Lanes, 4> nb_valid{};
  // Out: neighbours with data, 2·(z̄ − lowest neighbour mean), and in `batch` the deciding
  // step and its variance (kernel input), then P(O) and P(T) once the kernel has run.
  Lanes neighbours{};
  Lanes height{};
  StepBatch batch;
  std::array<std::uint32_t, kChunk> slot{};  // the layer slot of each lane's cell
  std::size_t count = 0;                     // lanes in use
};

// Every lane, used or not (lanes past `count` hold stale but finite data). The gathered
// layout: centres in mean/sigma2/valid, all four neighbours in nb_*.
void prepare_chunk_max_step(CellChunk& c) noexcept;
// A row of coarse cells in local x order with one never-valid cell at each end: element
// lx + 1 is cell lx (the full update keeps the window's rows this way while it runs).
struct CoarseRow {
  const double* mean = nullptr;
  const double* sigma2 = nullptr;
  const double* valid = nullptr;
};
// The row layout: cells lx0 .. lx0 + n − 1 of `row` into lanes count .. count + n − 1
// (n <= kChunk − count; the row buffers must hold lx0 + n + 2 elements), read in place
// with their neighbours in `north`/`south`. A chunk may so take the end of one row and the
// start of the next: no lane of the kernel is spent on padding.
void prepare_rows_max_step(const CoarseRow& row, const CoarseRow& north, const CoarseRow& south,
                           std::size_t lx0, std::size_t n, CellChunk& c) noexcept;

}  // namespace terrastat
