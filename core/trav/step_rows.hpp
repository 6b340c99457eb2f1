#pragma once
// Stage 1 of the step hazard (step_prepare, kMaxStep) for a chunk of up to kRowChunk cells
// of one row at once, on structure-of-arrays copies, so the full update vectorises it and
// hands the chunk's steps to the kernel as one batch. The same selections in the same order
// as step_prepare, made only of comparisons, selects, subtractions and additions, which no
// compiler may contract or reassociate: the two agree bit for bit.
#include <array>
#include <cstddef>

#include "core/trav/step_batch.hpp"

namespace terrastat {

inline constexpr std::size_t kRowChunk = kStepBatch;

// All members of one object, so the compiler knows the arrays do not overlap.
struct RowChunk {
  // The chunk's cells with one more on each side: element i + 1 is cell i. valid: 1 or 0.
  std::array<double, kRowChunk + 2> mean{};
  std::array<double, kRowChunk + 2> sigma2{};
  std::array<double, kRowChunk + 2> valid{};
  // The same cells of the rows to the north and south (valid 0 outside the window).
  std::array<double, kRowChunk> north_mean{};
  std::array<double, kRowChunk> north_sigma2{};
  std::array<double, kRowChunk> north_valid{};
  std::array<double, kRowChunk> south_mean{};
  std::array<double, kRowChunk> south_sigma2{};
  std::array<double, kRowChunk> south_valid{};
  // Out: neighbours with data, 2·(z̄ − lowest neighbour mean), and in `batch` the deciding
  // step and its variance (kernel input), then P(O) and P(T) once the kernel has run.
  std::array<double, kRowChunk> neighbours{};
  std::array<double, kRowChunk> height{};
  StepBatch batch;
};

// Every lane, whatever the chunk's length: lanes past it are ignored by the caller.
void prepare_chunk_max_step(RowChunk& c) noexcept;

}  // namespace terrastat
