#pragma once
// The simulated drive the ingest tests share (built once per test process): a 4 m drive
// from `terrastat simulate`, its sequence with the reported pose σ the ingest options give,
// and the map `terrastat replay` builds from it — the reference every cloud and pose format
// must reproduce cell for cell.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "test/io/io_fixture.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::test {

// Tolerance on a cell's mean elevation and σ. The poses reach ingest as text (%.17g, exact)
// but through a rotation matrix or quaternion and back to Z-Y-X angles, a few ulps
// (~1e-16 rad) from the .tsq's; at 100 m that moves a return ~1e-14 m. 1e-6 m is far above
// that and far below anything a map user sees (the map's σ floor is ~1 cm); a cell that
// gained or lost a return (n differs) is always a difference.
inline constexpr double kTolM = 1e-6;
inline constexpr double kPosSigma = 0.02;
inline constexpr double kAttSigmaDeg = 0.5;
// The maps' window (both paths): 30 m around the first pose holds the 4 m drive's near
// returns and keeps each run short (the images are of the window), also under ASan.
inline constexpr const char* kExtent = "30";

struct Drive {
  std::filesystem::path dir;
  sim::Sequence seq;
  std::string ref_map;  // replay of the .tsq
  Drive();
  ~Drive();
  Drive(const Drive&) = delete;
  Drive& operator=(const Drive&) = delete;
  Drive(Drive&&) = delete;
  Drive& operator=(Drive&&) = delete;
};

// The process's one drive (built on first use).
Drive& drive();

std::vector<std::string> ingest_args(const Drive& d, const std::string& scans,
                                     const std::string& poses, const std::string& out);

// True when the maps agree: no differing cell, and few enough returns moved across a cell
// edge (the bound and its reason: ingest_drive.cpp).
bool same_map(const MapDiff& d);

// REQUIREs the comparison ran on a non-empty map and CHECKs same_map.
void check_same_map(const std::string& ref, const std::string& out);
void check_same_map(const std::string& out);  // against drive().ref_map

}  // namespace terrastat::test
