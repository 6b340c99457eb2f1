#include "tools/terrastat/can_decode_images.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "core/cancost/region.hpp"
#include "tools/render/colormap.hpp"
#include "tools/render/figure.hpp"
#include "tools/render/png_writer.hpp"
#include "tools/render/trav_render.hpp"

namespace terrastat::cli::can_images {

namespace cc = terrastat::cancost;
namespace rx = terrastat::cancost::rx;

// Vehicle forward up, the vehicle's left on the left. Costs on the hybrid image's scale
// (viridis up to lethal_p), lethal and unknown in its colours (trav_render.hpp), so a CAN
// snapshot reads like trav-hybrid.png.
terrastat::render::Image render_region(const rx::CostReceiver& r, int px) {
  const auto& h = r.header();
  terrastat::render::Image img(h.ny * px, h.nx * px, terrastat::render::kUnknown);
  for (std::uint32_t i = 0; i < h.nx; ++i) {
    for (std::uint32_t j = 0; j < h.ny; ++j) {
      const std::uint8_t code = r.code(i, j);
      terrastat::render::Rgb c = terrastat::render::kUnknown;
      if (code == cc::kCodeLethal) {
        c = terrastat::render::kLethal;
      } else if (code < h.scale.levels) {
        c = terrastat::render::viridis(r.cost(i, j) / h.scale.lethal_p());
      }
      const int x0 = static_cast<int>(h.ny - 1 - j) * px;
      const int y0 = static_cast<int>(h.nx - 1 - i) * px;
      for (int dy = 0; dy < px; ++dy) {
        for (int dx = 0; dx < px; ++dx) {
          img.at(x0 + dx, y0 + dy) = c;
        }
      }
    }
  }
  return img;
}

// The figure around a region raster (or a strip of them): title, the cost bar up to
// lethal_p, lethal and unknown in the legend, a scale bar, and an arrow for forward.
terrastat::render::Image region_figure(const terrastat::render::Image& raster,
                                       const rx::RegionHeader& h, int px, std::string what,
                                       const std::string& input) {
  namespace render = terrastat::render;
  char grid[128];
  std::snprintf(grid, sizeof grid, "%u x %u cells of %.2f m, vehicle frame: forward up", h.nx, h.ny,
                h.resolution_mm * 1e-3);
  render::FigureSpec spec;
  spec.title = {std::move(what), "input: " + input, grid};
  spec.scale =
      render::ColourScale{&render::viridis, 0.0, h.scale.lethal_p(), "cost = P(O)", "probability"};
  char lethal[64];
  std::snprintf(lethal, sizeof lethal, "lethal: P(O) >= %.2f", h.scale.lethal_p());
  spec.legend = {render::Swatch{render::kLethal, lethal},
                 render::Swatch{render::kUnknown, "unknown (no data)"}};
  spec.m_per_px = h.resolution_mm * 1e-3 / px;
  spec.up = "FWD";
  return render::compose_figure(raster, spec);
}

// PNG through the render writer into a temporary name, then renamed: never a partial file.
bool write_png_atomic(const terrastat::render::Image& img, const std::string& path) {
  // render::write_png is atomic (hal::write_file_atomic): never a partial file, and a
  // destination that is not a regular file is refused.
  if (const std::string err = terrastat::render::write_png(img, path); !err.empty()) {
    std::fprintf(stderr, "can-decode: %s\n", err.c_str());
    return false;
  }
  return true;
}

bool write_strip(const std::vector<terrastat::render::Image>& imgs, const rx::RegionHeader& header,
                 const std::string& input, const std::string& path) {
  if (imgs.empty()) {
    return true;
  }
  const int gap = 4;
  int w = 0;
  int h = 0;
  for (const auto& i : imgs) {
    w += i.width + gap;
    h = std::max(h, i.height);
  }
  terrastat::render::Image strip(w - gap, h, terrastat::render::Rgb{255, 255, 255});
  int x0 = 0;
  for (const auto& i : imgs) {
    for (int y = 0; y < i.height; ++y) {
      for (int x = 0; x < i.width; ++x) {
        strip.at(x0 + x, y) = i.at(x, y);
      }
    }
    x0 += i.width + gap;
  }
  return write_png_atomic(
      region_figure(strip, header, 2, "CAN cost snapshots: every 5th, left to right in time",
                    input),
      path);
}

}  // namespace terrastat::cli::can_images
