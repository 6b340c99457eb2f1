#pragma once
// Terrain maps to images: elevation and σ fields, a colour bar with labelled extremes, and a
// distance scale bar. North is up; unknown cells are kUnknown grey.
#include <string_view>
#include <vector>

#include "core/terrain/global_terrain_map.hpp"
#include "tools/render/image.hpp"

namespace terrastat::render {

// A scalar per cell, NaN where unknown; row 0 is the southern-most row.
struct Field {
  int nx = 0;
  int ny = 0;
  double cell_m = 0.0;
  std::vector<double> v;
};

// The smallest box of cells holding data, grown by `margin` cells, within the map.
struct Crop {
  int x0 = 0, y0 = 0, nx = 0, ny = 0;
};
Crop known_extent(const GlobalTerrainMap& map, int margin);

Field elevation_field(const GlobalTerrainMap& map, const Crop& crop);
Field sigma_field(const GlobalTerrainMap& map, const Crop& crop);

using ColourMap = Rgb (*)(double);
// `px` pixels per cell; the colour range is the 2nd..98th percentile of the known values.
Image render_field(const Field& f, ColourMap cmap, int px);

}  // namespace terrastat::render
