#pragma once
// A map raster framed so that it reads without the docs: a title (what, which input, which
// configuration or method), a colour bar with numeric ticks and its units, a legend of the
// special colours (unknown, lethal, obstacle, ...), a distance scale bar and a north arrow.
// The raster itself is not changed: it is copied into the figure at layout().map.
// Allocates (tools only); no state.
#include <optional>
#include <string>
#include <vector>

#include "tools/render/colormap.hpp"
#include "tools/render/image.hpp"

namespace terrastat::render {

inline constexpr Rgb kPaper{255, 255, 255};
inline constexpr Rgb kInk{0, 0, 0};

// A colour map's value range as drawn on the bar: cmap(0) at `lo`, cmap(1) at `hi`, in
// `units` (shown after the label, e.g. "elevation [m]").
struct ColourScale {
  ColourMap cmap = nullptr;
  double lo = 0.0;
  double hi = 1.0;
  std::string label;
  std::string units;
};

struct Swatch {
  Rgb colour;
  std::string label;
};

struct FigureSpec {
  std::vector<std::string> title;  // the first line is drawn twice the size of the others
  std::optional<ColourScale> scale;
  std::vector<Swatch> legend;
  double m_per_px = 0.0;  // of the raster; > 0 draws the scale bar and the north arrow
  std::string up = "N";   // the arrow's label: what is up in the raster (north; "FWD")
};

struct Box {
  int x = 0, y = 0, w = 0, h = 0;
};

// Where each part of a figure is drawn (empty boxes for parts the spec leaves out).
struct FigureLayout {
  int width = 0, height = 0;
  Box title;
  Box map;
  Box bar;                 // the colour ramp itself
  std::vector<Box> ticks;  // one label box per tick, in tick order
  std::vector<double> tick_values;
  std::vector<Box> legend;  // one box per swatch (the swatch and its label)
  Box scale_bar;            // the bar and its labels
  Box north;                // the arrow and its N
};

FigureLayout layout_figure(int map_w, int map_h, const FigureSpec& spec);
Image compose_figure(const Image& map, const FigureSpec& spec);

// Tick values at a round step (1, 2 or 5 × 10^k) inside [lo, hi], about `target` of them
// (at least two when lo < hi); and a tick's text with as many decimals as the step needs.
std::vector<double> nice_ticks(double lo, double hi, int target);
std::string tick_text(double value, double step);

// Two rasters side by side with a gap, tops aligned, on paper (for method comparisons).
Image side_by_side(const std::vector<Image>& panels, int gap = 16);

}  // namespace terrastat::render
