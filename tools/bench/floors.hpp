#pragma once
// In-process floors for the benchmarks (issue 15). Absolute times on a shared machine whose
// CPU model varies cannot carry a target; the ratio of a figure to a floor measured in the
// same process, on the same data and the same core, can. Every benchmark prints its figure
// (`name: value unit`) and beside it `name_vs_floor: value ratio`.
//
// Times are thread CPU time (CLOCK_THREAD_CPUTIME_ID: other processes on the shared cores
// are not charged to us) and the minimum over repetitions (the run least disturbed by cache
// pollution and interrupts). Figures and floors are interleaved in one loop, so a change of
// load during the run affects both alike. Not for real-time code: benchmark binaries only.
#include <time.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <span>

namespace terrastat::bench {

inline std::int64_t thread_cpu_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// Thread CPU nanoseconds of one call of f.
template <class F>
double time_ns(F&& f) {
  const std::int64_t t0 = thread_cpu_ns();
  f();
  return static_cast<double>(thread_cpu_ns() - t0);
}

// Makes a value observable so that the work producing it is not optimised away.
template <class T>
void keep(const T& v) noexcept {
  asm volatile("" : : "g"(&v) : "memory");
}

// Running minimum of a figure and its floor, sampled in alternation.
struct BestPair {
  double figure = 1e300;
  double floor = 1e300;
  void add(double fig, double flo) noexcept {
    figure = std::min(figure, fig);
    floor = std::min(floor, flo);
  }
  [[nodiscard]] double ratio() const noexcept { return figure / floor; }
};

// A cache-line aligned, zero-filled byte buffer (benchmark set-up only: it allocates).
class AlignedBytes {
 public:
  explicit AlignedBytes(std::size_t n, std::size_t offset = 0)
      : raw_(static_cast<std::byte*>(::operator new (n + offset, std::align_val_t{64}))),
        data_(raw_ + offset),
        size_(n) {
    std::memset(raw_, 0, n + offset);
  }
  AlignedBytes(const AlignedBytes&) = delete;
  AlignedBytes& operator=(const AlignedBytes&) = delete;
  AlignedBytes(AlignedBytes&&) = delete;
  AlignedBytes& operator=(AlignedBytes&&) = delete;
  ~AlignedBytes() { ::operator delete (raw_, std::align_val_t{64}); }
  [[nodiscard]] std::byte* data() const noexcept { return data_; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::span<std::byte> span() const noexcept { return {data_, size_}; }

 private:
  std::byte* raw_;
  std::byte* data_;
  std::size_t size_;
};

// One read-and-write pass over a buffer: every 8-byte word loaded, incremented, stored
// (the compiler vectorises it). The floor for any update that must read and rewrite the
// same bytes; it stays in whatever cache level the bytes fit in, as the measured work does.
inline void memory_pass(std::span<std::byte> bytes) noexcept {
  const std::size_t words = bytes.size() / sizeof(std::uint64_t);
  auto* w = reinterpret_cast<std::uint64_t*>(bytes.data());
  for (std::size_t i = 0; i < words; ++i) {
    w[i] += 1U;
  }
  keep(w);
}

inline void print_figure(const char* name, double value, const char* unit) {
  std::printf("%s: %.4g %s\n", name, value, unit);
}

inline void print_ratio(const char* name, double value) {
  std::printf("%s: %.3f ratio\n", name, value);
}

}  // namespace terrastat::bench
