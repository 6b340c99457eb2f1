#include "tools/render/trav_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "tools/render/colormap.hpp"

namespace terrastat::render {
namespace {

void fill_cell(Image& img, int cx, int cy, int px, Rgb c) {
  for (int y = 0; y < px; ++y) {
    for (int x = 0; x < px; ++x) {
      img.at(cx * px + x, cy * px + y) = c;
    }
  }
}

// Calls f(local x, local y, cell) for every cell of the layer's window.
template <class F>
void each_cell(const TravLayer& layer, F&& f) {
  const RingWindow& w = layer.window();
  for (int ly = 0; ly < w.ny(); ++ly) {
    for (int lx = 0; lx < w.nx(); ++lx) {
      f(lx, ly, layer.slots()[w.slot_local(lx, ly)]);
    }
  }
}

Image layer_image(const TravLayer& layer, int px, int extra_rows) {
  px = std::max(px, 1);
  return Image(layer.window().nx() * px, layer.window().ny() * px + extra_rows, kUnknown);
}

Rgb roll_colour(double p) {
  p = std::clamp(p, 0.0, 1.0);
  const auto r = static_cast<std::uint8_t>(std::lround(255.0 * std::min(1.0, 2.0 * p)));
  const auto g = static_cast<std::uint8_t>(std::lround(255.0 * std::min(1.0, 2.0 - 2.0 * p)));
  return Rgb{r, g, 0};
}

}  // namespace

Image render_trinary(const TravLayer& layer, double confidence, int px) {
  Image img = layer_image(layer, px, 0);
  px = std::max(px, 1);
  const int ny = layer.window().ny();
  each_cell(layer, [&](int lx, int ly, const TravCell& c) {
    const Trinary t = trinary(c, confidence);
    const Rgb col = t == Trinary::kObstacle ? kObstacle : (t == Trinary::kFree ? kFree : kUnknown);
    fill_cell(img, lx, ny - 1 - ly, px, col);
  });
  return img;
}

Image render_cost(const TravLayer& layer, int px) {
  Image img = layer_image(layer, px, 0);
  px = std::max(px, 1);
  const int ny = layer.window().ny();
  each_cell(layer, [&](int lx, int ly, const TravCell& c) {
    const Cost k = traversal_cost(c);
    fill_cell(img, lx, ny - 1 - ly, px, k.known ? inferno(k.cost) : kUnknown);
  });
  return img;
}

Image render_hybrid(const TravLayer& layer, double p_max, int px) {
  Image img = layer_image(layer, px, 0);
  px = std::max(px, 1);
  const int ny = layer.window().ny();
  each_cell(layer, [&](int lx, int ly, const TravCell& c) {
    const HybridCost h = hybrid_cost(c, p_max);
    Rgb col = kUnknown;
    if (h.kind == HybridClass::kLethal) {
      col = kLethal;
    } else if (h.kind == HybridClass::kCost) {
      col = viridis(h.cost / p_max);
    }
    fill_cell(img, lx, ny - 1 - ly, px, col);
  });
  return img;
}

Crop known_extent(const GlobalTravMap& map, int margin) {
  const GridSpec& g = map.grid();
  int x0 = g.nx, y0 = g.ny, x1 = -1, y1 = -1;
  for (int y = 0; y < g.ny; ++y) {
    for (int x = 0; x < g.nx; ++x) {
      if (map.cells()[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.nx) +
                      static_cast<std::size_t>(x)]
              .known()) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) {
    return Crop{0, 0, g.nx, g.ny};
  }
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(g.nx - 1, x1 + margin), y1 = std::min(g.ny - 1, y1 + margin);
  return Crop{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

Image render_global_cost(const GlobalTravMap& map, double px_per_cell,
                         const std::optional<Crop>& crop) {
  const GridSpec& g = map.grid();
  const Crop c = crop ? *crop : known_extent(map, 4);
  Field f{c.nx, c.ny, g.resolution_m,
          std::vector<double>(static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny),
                              std::numeric_limits<double>::quiet_NaN())};
  for (int y = 0; y < c.ny; ++y) {
    for (int x = 0; x < c.nx; ++x) {
      const GlobalTravCell& cell =
          map.cells()[static_cast<std::size_t>(y + c.y0) * static_cast<std::size_t>(g.nx) +
                      static_cast<std::size_t>(x + c.x0)];
      if (cell.known()) {
        f.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(c.nx) +
            static_cast<std::size_t>(x)] = cell.tau;
      }
    }
  }
  return field_raster(f, inferno, px_per_cell, 0.0, 1.0);
}

namespace {

std::string percent(double p) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100.0 * p);
  return buf;
}

std::string fixed2(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

FigureSpec trinary_spec(std::vector<std::string> title, double confidence, double m_per_px,
                        bool with_path) {
  FigureSpec s;
  s.title = std::move(title);
  const std::string at = " at " + percent(confidence);
  s.legend = {Swatch{kObstacle, "obstacle: P(O) >= " + fixed2(confidence)},
              Swatch{kFree, "free: P(T) >= " + fixed2(confidence)},
              Swatch{kUnknown, "unknown (no data or neither call" + at + ")"}};
  if (with_path) {
    s.legend.push_back(Swatch{roll_colour(0.0), "path, P(roll) = 0"});
    s.legend.push_back(Swatch{roll_colour(0.5), "path, P(roll) = 0.5"});
    s.legend.push_back(Swatch{roll_colour(1.0), "path, P(roll) = 1"});
    s.legend.push_back(Swatch{kRollUnknown, "path, roll not known (not safe)"});
  }
  s.m_per_px = m_per_px;
  return s;
}

FigureSpec cost_spec(std::vector<std::string> title, double m_per_px) {
  FigureSpec s;
  s.title = std::move(title);
  s.scale = ColourScale{inferno, 0.0, 1.0, "cost = P(O)", "probability"};
  s.legend = {Swatch{kUnknown, "unknown (no data)"}};
  s.m_per_px = m_per_px;
  return s;
}

FigureSpec hybrid_spec(std::vector<std::string> title, double p_max, double m_per_px) {
  FigureSpec s;
  s.title = std::move(title);
  s.scale = ColourScale{viridis, 0.0, p_max, "cost = P(O)", "probability"};
  s.legend = {Swatch{kLethal, "lethal: P(O) >= P_max = " + fixed2(p_max)},
              Swatch{kUnknown, "unknown (no data)"}};
  s.m_per_px = m_per_px;
  return s;
}

void draw_rollover(Image& image, const TravLayer& layer, int px, std::span<const PathPose> poses,
                   std::span<const RollResult> results) {
  px = std::max(px, 1);
  const RingWindow& w = layer.window();
  const double res = layer.resolution();
  const int r = std::max(1, px / 2);
  const std::size_t n = std::min(poses.size(), results.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double fx = (poses[k].x / res - w.origin().x) * px;
    const double fy = (w.origin().y + w.ny() - poses[k].y / res) * px;
    if (!std::isfinite(fx) || !std::isfinite(fy)) {
      continue;
    }
    const auto cx = static_cast<int>(std::floor(fx));
    const auto cy = static_cast<int>(std::floor(fy));
    const Rgb col = results[k].ok() ? roll_colour(results[k].p_roll) : kRollUnknown;
    for (int y = cy - r; y <= cy + r; ++y) {
      for (int x = cx - r; x <= cx + r; ++x) {
        if (x >= 0 && y >= 0 && x < image.width && y < w.ny() * px && y < image.height) {
          image.at(x, y) = col;
        }
      }
    }
  }
}

}  // namespace terrastat::render
