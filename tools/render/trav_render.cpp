#include "tools/render/trav_render.hpp"

#include <algorithm>
#include <cmath>

#include "tools/render/colormap.hpp"

namespace terrastat::render {
namespace {

constexpr int kBarRows = 12;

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

void colour_bar(Image& img, int top, Rgb (*cmap)(double)) {
  for (int y = top + 2; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      img.at(x, y) = cmap(img.width > 1 ? static_cast<double>(x) / (img.width - 1) : 0.0);
    }
  }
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
  Image img = layer_image(layer, px, kBarRows);
  px = std::max(px, 1);
  const int ny = layer.window().ny();
  each_cell(layer, [&](int lx, int ly, const TravCell& c) {
    const Cost k = traversal_cost(c);
    fill_cell(img, lx, ny - 1 - ly, px, k.known ? inferno(k.cost) : kUnknown);
  });
  colour_bar(img, ny * px, inferno);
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

namespace {

// Bounding box of the known cells, grown by a margin, within the grid (all of it if none).
struct Box {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive
};

Box known_box(const GlobalTravMap& map, int margin) {
  const GridSpec& g = map.grid();
  Box b{g.nx, g.ny, -1, -1};
  for (int y = 0; y < g.ny; ++y) {
    for (int x = 0; x < g.nx; ++x) {
      if (map.cells()[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.nx) +
                      static_cast<std::size_t>(x)]
              .known()) {
        b = Box{std::min(b.x0, x), std::min(b.y0, y), std::max(b.x1, x), std::max(b.y1, y)};
      }
    }
  }
  if (b.x1 < 0) {
    return Box{0, 0, g.nx - 1, g.ny - 1};
  }
  return Box{std::max(0, b.x0 - margin), std::max(0, b.y0 - margin),
             std::min(g.nx - 1, b.x1 + margin), std::min(g.ny - 1, b.y1 + margin)};
}

}  // namespace

Image render_global_cost(const GlobalTravMap& map, int px) {
  px = std::max(px, 1);
  const GridSpec& g = map.grid();
  const Box b = known_box(map, 4);
  const int w = b.x1 - b.x0 + 1, h = b.y1 - b.y0 + 1;
  Image img(w * px, h * px + kBarRows, kUnknown);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const GlobalTravCell& c =
          map.cells()[static_cast<std::size_t>(y + b.y0) * static_cast<std::size_t>(g.nx) +
                      static_cast<std::size_t>(x + b.x0)];
      fill_cell(img, x, h - 1 - y, px, c.known() ? inferno(c.tau) : kUnknown);
    }
  }
  colour_bar(img, h * px, inferno);
  return img;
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
    const Rgb col = results[k].ok() ? roll_colour(results[k].p_roll) : Rgb{255, 0, 255};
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
