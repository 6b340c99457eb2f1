#include "tools/render/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "tools/render/font.hpp"

namespace terrastat::render {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};
constexpr int kBarW = 24;
constexpr int kMargin = 10;
constexpr int kLabelW = 80;
constexpr int kFooter = 40;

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

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", v);
  return buf;
}

void fill(Image& img, int x0, int y0, int w, int h, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y0 + h); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x0 + w); ++x) {
      img.at(x, y) = c;
    }
  }
}

void colour_bar(Image& img, int x0, int y0, int h, ColourMap cmap, double lo, double hi) {
  for (int y = 0; y < h; ++y) {
    fill(img, x0, y0 + y, kBarW, 1, cmap(1.0 - static_cast<double>(y) / std::max(1, h - 1)));
  }
  draw_text(img, x0 + kBarW + 4, y0, label(hi), kBlack);
  draw_text(img, x0 + kBarW + 4, y0 + h / 2 - 3, label(0.5 * (lo + hi)), kBlack);
  draw_text(img, x0 + kBarW + 4, y0 + h - 7, label(lo), kBlack);
}

// A bar of a round length near a fifth of the map's width.
void scale_bar(Image& img, int x0, int y0, int map_w_px, double m_per_px) {
  const double want = 0.2 * map_w_px * m_per_px;
  double len = 1.0;
  for (const double c : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    len = c <= want ? c : len;
  }
  const int w = static_cast<int>(len / m_per_px);
  fill(img, x0, y0, w, 4, kBlack);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f m", len);
  draw_text(img, x0 + w + 6, y0 - 2, buf, kBlack);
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

Image render_field(const Field& f, ColourMap cmap, int px) {
  const auto [lo, hi] = robust_range(f);
  const int mw = f.nx * px, mh = f.ny * px;
  Image img(kMargin + mw + kMargin + kBarW + kLabelW, kMargin + mh + kFooter, kWhite);
  for (int y = 0; y < f.ny; ++y) {
    for (int x = 0; x < f.nx; ++x) {
      const double v = f.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(f.nx) +
                           static_cast<std::size_t>(x)];
      const Rgb c = std::isfinite(v) ? cmap((v - lo) / (hi - lo)) : kUnknown;
      fill(img, kMargin + x * px, kMargin + (f.ny - 1 - y) * px, px, px, c);  // north up
    }
  }
  colour_bar(img, kMargin + mw + kMargin, kMargin, std::max(mh, 60), cmap, lo, hi);
  scale_bar(img, kMargin, kMargin + mh + 16, mw, f.cell_m / px);
  return img;
}

}  // namespace terrastat::render
