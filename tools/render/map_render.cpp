#include "tools/render/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace terrastat::render {
namespace {

template <class F>
Field field_of(const GlobalTerrainMap& map, const Crop& c, F value) {
  Field f{c.nx, c.ny, map.resolution(),
          std::vector<double>(static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny),
                              std::numeric_limits<double>::quiet_NaN())};
  for (int y = 0; y < c.ny; ++y) {
    for (int x = 0; x < c.nx; ++x) {
      const CellStats* s =
          map.find(CellIndex{map.origin().x + c.x0 + x, map.origin().y + c.y0 + y});
      if (s != nullptr && !s->empty()) {
        f.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(c.nx) +
            static_cast<std::size_t>(x)] = value(*s);
      }
    }
  }
  return f;
}

}  // namespace

Crop known_extent(const GlobalTerrainMap& map, int margin) {
  int x0 = map.nx(), y0 = map.ny(), x1 = -1, y1 = -1;
  const auto cells = map.cells();
  for (int y = 0; y < map.ny(); ++y) {
    for (int x = 0; x < map.nx(); ++x) {
      if (!cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(map.nx()) +
                 static_cast<std::size_t>(x)]
               .empty()) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) {
    return Crop{0, 0, std::min(map.nx(), 16), std::min(map.ny(), 16)};
  }
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(map.nx() - 1, x1 + margin), y1 = std::min(map.ny() - 1, y1 + margin);
  return Crop{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

Field elevation_field(const GlobalTerrainMap& map, const Crop& crop) {
  return field_of(map, crop, [](const CellStats& s) { return s.mean(); });
}

Field sigma_field(const GlobalTerrainMap& map, const Crop& crop) {
  return field_of(map, crop, [](const CellStats& s) { return std::sqrt(s.variance()); });
}

std::optional<Crop> region_crop(const GridSpec& grid, const Region& r) {
  if (!(r.x1 > r.x0) || !(r.y1 > r.y0) || grid.resolution_m <= 0.0) {
    return std::nullopt;
  }
  // Cell i covers [i, i + 1) × resolution; its centre is inside when x0 <= (i + 0.5) res <= x1.
  const auto lo = [&](double m) {
    return static_cast<int>(std::ceil(m / grid.resolution_m - 0.5));
  };
  const auto hi = [&](double m) {
    return static_cast<int>(std::floor(m / grid.resolution_m - 0.5));
  };
  const int x0 = std::max(lo(r.x0), grid.origin.x),
            x1 = std::min(hi(r.x1), grid.origin.x + grid.nx - 1);
  const int y0 = std::max(lo(r.y0), grid.origin.y),
            y1 = std::min(hi(r.y1), grid.origin.y + grid.ny - 1);
  if (x1 < x0 || y1 < y0) {
    return std::nullopt;
  }
  return Crop{x0 - grid.origin.x, y0 - grid.origin.y, x1 - x0 + 1, y1 - y0 + 1};
}

int raster_size(int cells, double px_per_cell) {
  return std::max(1, static_cast<int>(std::lround(cells * px_per_cell)));
}

std::pair<double, double> robust_range(const Field& f) {
  std::vector<double> known;
  for (const double v : f.v) {
    if (std::isfinite(v)) {
      known.push_back(v);
    }
  }
  if (known.empty()) {
    return {0.0, 1.0};
  }
  std::sort(known.begin(), known.end());
  const double lo = known[known.size() * 2 / 100];
  const double hi = known[std::min(known.size() - 1, known.size() * 98 / 100)];
  return {lo, hi > lo ? hi : lo + 1e-3};
}

Image field_raster(const Field& f, ColourMap cmap, double px_per_cell, double lo, double hi) {
  const int w = raster_size(f.nx, px_per_cell), h = raster_size(f.ny, px_per_cell);
  Image img(w, h, kUnknown);
  for (int py = 0; py < h; ++py) {
    // Row 0 of the image is the northern-most row of the field.
    const int y = f.ny - 1 - std::min(f.ny - 1, static_cast<int>(py / px_per_cell));
    for (int px = 0; px < w; ++px) {
      const int x = std::min(f.nx - 1, static_cast<int>(px / px_per_cell));
      const double v = f.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(f.nx) +
                           static_cast<std::size_t>(x)];
      img.at(px, py) = std::isfinite(v) ? cmap((v - lo) / (hi - lo)) : kUnknown;
    }
  }
  return img;
}

Image render_field(const Field& f, ColourMap cmap, double px_per_cell,
                   const std::vector<std::string>& title, const std::string& label,
                   const std::string& units) {
  const auto [lo, hi] = robust_range(f);
  FigureSpec spec;
  spec.title = title;
  spec.scale = ColourScale{cmap, lo, hi, label, units};
  spec.legend = {Swatch{kUnknown, "unknown (no data)"}};
  spec.m_per_px = f.cell_m / px_per_cell;
  return compose_figure(field_raster(f, cmap, px_per_cell, lo, hi), spec);
}

}  // namespace terrastat::render
