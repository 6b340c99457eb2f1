#pragma once
// Writes the elevation and σ images of a global terrain map: PREFIX-elevation.png and
// PREFIX-sigma.png. Shared by `render` and `replay`.
#include <string>

#include "core/terrain/global_terrain_map.hpp"

namespace terrastat::cli {

// Empty string on success, else the reason.
std::string write_terrain_images(const GlobalTerrainMap& map, const std::string& prefix, int px);

}  // namespace terrastat::cli
