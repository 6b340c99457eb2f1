#pragma once
// Terrain maps to images: elevation and σ fields as figures (figure.hpp: title, colour bar
// with numeric ticks in metres, unknown in the legend, scale bar, north arrow). North is up;
// unknown cells are kUnknown grey.
#include <optional>
#include <string>
#include <vector>

#include "core/terrain/global_terrain_map.hpp"
#include "tools/render/colormap.hpp"
#include "tools/render/figure.hpp"
#include "tools/render/image.hpp"

namespace terrastat::render {

// A scalar per cell, NaN where unknown; row 0 is the southern-most row.
struct Field {
  int nx = 0;
  int ny = 0;
  double cell_m = 0.0;
  std::vector<double> v;
};

// A box of cells, offsets from a grid's origin.
struct Crop {
  int x0 = 0, y0 = 0, nx = 0, ny = 0;
};
// The smallest box of cells holding data, grown by `margin` cells, within the map.
Crop known_extent(const GlobalTerrainMap& map, int margin);

// A region in map-frame metres, x0 < x1 and y0 < y1.
struct Region {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};
// The cells of `grid` whose centres lie in the region; nullopt when none does.
std::optional<Crop> region_crop(const GridSpec& grid, const Region& region);

// How big a cell is drawn: `px_per_cell` pixels (need not be whole; each output pixel
// shows the cell under its top-left corner). Raster width = lround(nx * px_per_cell).
[[nodiscard]] int raster_size(int cells, double px_per_cell);

Field elevation_field(const GlobalTerrainMap& map, const Crop& crop);
Field sigma_field(const GlobalTerrainMap& map, const Crop& crop);

// The colour range of a field: the 2nd..98th percentile of its known values (so one stray
// cell does not flatten the rest); {0, 1} when nothing is known.
std::pair<double, double> robust_range(const Field& f);

// The field alone, values outside [lo, hi] clamped to the ends of the map.
Image field_raster(const Field& f, ColourMap cmap, double px_per_cell, double lo, double hi);

// The field as a figure: `title` lines, a colour bar labelled `label` [units] over the
// robust range, unknown in the legend, the scale bar and the north arrow.
Image render_field(const Field& f, ColourMap cmap, double px_per_cell,
                   const std::vector<std::string>& title, const std::string& label,
                   const std::string& units);

}  // namespace terrastat::render
