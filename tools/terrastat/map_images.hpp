#pragma once
// The PNG figures of the map-building commands (render, replay, map, ingest): titled, with
// colour bars, legends, scale bars and north arrows (tools/render/figure.hpp).
//   PREFIX-elevation.png, PREFIX-sigma.png            terrain (write_terrain_images)
//   PREFIX-trinary.png, -cost.png, -hybrid.png         the local grid at the end of a replay,
//   PREFIX-global.png, PREFIX-compare.png              the fused global map, and the methods
//                                                      side by side (write_trav_images)
#include <optional>
#include <string>

#include "core/terrain/global_terrain_map.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "tools/render/map_render.hpp"
#include "tools/sim/replay.hpp"

namespace terrastat::cli {

class Report;

// What goes into the titles: which input, which configuration, and what else says when or
// how (scan count, time span); empty parts are left out.
struct Caption {
  std::string input;
  std::string config;
  std::string detail;
};

// A caption from an input path and an optional --config path (file names only; no config:
// "built-in defaults") and a detail.
Caption make_caption(const std::string& input, const std::optional<std::string>& config,
                     std::string detail);

struct ImageOptions {
  double px_per_cell = 3.0;              // pixels per map cell (need not be whole)
  std::optional<double> px_per_m;        // overrides px_per_cell: px_per_m × resolution
  std::optional<int> width_px;           // overrides both: the map raster is this wide
  std::optional<render::Region> region;  // map-frame metres; default: the known cells
  Caption caption;
};

// The detector's name as config/terrastat.toml spells it.
const char* method_name(TravMethod m);

// Empty string on success, else the reason. Each image is written atomically
// (files.hpp write_png_atomic): an existing image is replaced only by a complete one.
// "wrote" lines go through `report` (report.hpp) when given, else to stdout.
std::string write_terrain_images(const GlobalTerrainMap& map, const std::string& prefix,
                                 const ImageOptions& options, Report* report = nullptr);

// The fused global traversability map as PREFIX-cost.png (terrastat render of a
// traversability map file).
std::string write_global_trav_image(const GlobalTravMap& map, const std::string& path,
                                    const ImageOptions& options, Report* report = nullptr);

// PREFIX-trinary.png (with the rollover path drawn), PREFIX-cost.png, PREFIX-hybrid.png of
// the local grid at the end of a replay, PREFIX-global.png of the fused global map, and
// PREFIX-compare.png: the methods of method_layers.hpp side by side (both probabilistic
// detectors, GESTALT, Stanley) on the final local terrain (when the replay kept it). px:
// pixels per local cell.
std::string write_trav_images(const sim::ReplayResult& r, const TravConfig& trav,
                              const std::string& prefix, int px, const Caption& caption,
                              Report* report = nullptr);

}  // namespace terrastat::cli
