#pragma once
// Writes the elevation and σ images of a global terrain map: PREFIX-elevation.png and
// PREFIX-sigma.png. Shared by `render` and `replay`; and the traversability images.
#include <string>

#include "core/terrain/global_terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "tools/sim/replay.hpp"

namespace terrastat::cli {

class Report;

// Empty string on success, else the reason. Each image is written atomically
// (files.hpp write_png_atomic): an existing image is replaced only by a complete one.
// "wrote" lines go through `report` (report.hpp) when given, else to stdout.
std::string write_terrain_images(const GlobalTerrainMap& map, const std::string& prefix, int px,
                                 Report* report = nullptr);

// PREFIX-trinary.png (with the rollover path drawn), PREFIX-cost.png, PREFIX-hybrid.png of
// the local grid at the end of a replay, and PREFIX-global.png of the fused global map.
std::string write_trav_images(const sim::ReplayResult& r, const TravConfig& trav,
                              const std::string& prefix, int px, Report* report = nullptr);

}  // namespace terrastat::cli
