// Figures read without the docs, checked without golden images: the title, the colour bar's
// tick labels, the legend and the scale bar are drawn where the layout says, glyph for glyph;
// the special colours (unknown, free, obstacle, lethal) stand apart from the colour maps by
// a minimum CIELAB distance; the region and scale options size the raster as specified.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "tools/render/colormap.hpp"
#include "tools/render/figure.hpp"
#include "tools/render/font.hpp"
#include "tools/render/map_render.hpp"
#include "tools/render/trav_render.hpp"

using namespace terrastat::render;

namespace {

bool same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// True when `text` is drawn at (x, y) at `scale`: every inked font pixel is ink and every
// blank one is paper (so a different string, or none, fails).
bool text_at(const Image& img, int x, int y, const std::string& text, int scale = 1) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const int cx = x + static_cast<int>(i) * (kGlyphW + 1) * scale;
    for (int r = 0; r < kGlyphH * scale; ++r) {
      for (int c = 0; c < kGlyphW * scale; ++c) {
        if (cx + c >= img.width || y + r >= img.height) {
          return false;
        }
        const Rgb p = img.at(cx + c, y + r);
        const bool ink = glyph_ink(text[i], c / scale, r / scale);
        if (!same(p, ink ? kInk : kPaper)) {
          return false;
        }
      }
    }
  }
  return true;
}

int ink_in(const Image& img, const Box& b) {
  int n = 0;
  for (int y = b.y; y < b.y + b.h; ++y) {
    for (int x = b.x; x < b.x + b.w; ++x) {
      n += same(img.at(x, y), kInk) ? 1 : 0;
    }
  }
  return n;
}

FigureSpec elevation_spec() {
  FigureSpec s;
  s.title = {"Terrain elevation", "input: drive.tsq   config: terrastat.toml"};
  s.scale = ColourScale{&viridis, -0.23, 1.37, "elevation", "m"};
  s.legend = {Swatch{kUnknown, "unknown (no data)"}, Swatch{kLethal, "lethal"}};
  s.m_per_px = 0.2 / 3.0;  // 3 px per 0.2 m cell
  return s;
}

}  // namespace

TEST_CASE("the font covers the labels' characters and draws them exactly", "[render]") {
  for (const char c : std::string("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                  "0123456789 .,:;-+=<>/()[]%_'*?!|")) {
    CHECK(has_glyph(c));
  }
  CHECK_FALSE(has_glyph('\x01'));
  Image img(60, 20, kPaper);
  draw_text(img, 2, 3, "P(O)", kInk, 2);
  CHECK(text_at(img, 2, 3, "P(O)", 2));
  CHECK_FALSE(text_at(img, 2, 3, "P(0)", 2));  // negative control: O and 0 differ
  CHECK_FALSE(text_at(img, 3, 3, "P(O)", 2));  // one pixel off
}

TEST_CASE("figure: title, colour-bar ticks, legend, scale bar, north arrow", "[render]") {
  const Image map(120, 90, Rgb{10, 200, 10});
  const FigureSpec spec = elevation_spec();
  const FigureLayout l = layout_figure(map.width, map.height, spec);
  const Image fig = compose_figure(map, spec);
  REQUIRE(fig.width == l.width);
  REQUIRE(fig.height == l.height);
  // The title: the first line at twice the size, the second below it.
  CHECK(text_at(fig, l.title.x, l.title.y, "Terrain elevation", 2));
  CHECK(text_at(fig, l.title.x, l.title.y + 2 * kGlyphH + 6, spec.title[1]));
  // The raster is copied unchanged, outlined.
  CHECK(same(fig.at(l.map.x, l.map.y), Rgb{10, 200, 10}));
  CHECK(same(fig.at(l.map.x + 119, l.map.y + 89), Rgb{10, 200, 10}));
  CHECK(same(fig.at(l.map.x - 1, l.map.y), kInk));
  // Ticks worked by hand for [-0.23, 1.37] and about five ticks: the step is 0.5 (the range
  // over five is 0.32, rounded up to 1, 2 or 5 × 10^k), so 0.0, 0.5, 1.0.
  REQUIRE(l.tick_values.size() == 3);
  CHECK(l.tick_values[0] == Approx(0.0).margin(1e-12));
  CHECK(l.tick_values[1] == Approx(0.5));
  CHECK(l.tick_values[2] == Approx(1.0));
  const char* labels[] = {"0.0", "0.5", "1.0"};
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(text_at(fig, l.ticks[i].x, l.ticks[i].y, labels[i]));
    // The bar at the tick's row shows the colour of the tick's value (one row of rounding:
    // the bar spans h rows for the whole range, so a row is (hi - lo) / (h - 1) wide).
    const int row = l.ticks[i].y + kGlyphH / 2;
    const double t = (l.tick_values[i] - (-0.23)) / (1.37 - (-0.23));
    const double row_t = 1.0 / (l.bar.h - 1);
    const Rgb bar = fig.at(l.bar.x + l.bar.w / 2, row);
    CHECK(delta_e76(bar, viridis(t)) <= delta_e76(viridis(t), viridis(t + row_t)) + 1e-9);
    // And the tick mark joins the bar to its label.
    CHECK(same(fig.at(l.bar.x + l.bar.w + 1, row), kInk));
  }
  // Higher values are higher on the bar (north-up maps, bars read upwards).
  CHECK(l.ticks[2].y < l.ticks[0].y);
  // The bar's label with its units, above the bar.
  CHECK(text_at(fig, l.bar.x, l.map.y, "elevation [m]"));
  // Legend: each swatch in its colour, its label beside it.
  for (std::size_t i = 0; i < spec.legend.size(); ++i) {
    const Box& b = l.legend[i];
    CHECK(same(fig.at(b.x + 3, b.y + 3), spec.legend[i].colour));
    CHECK(text_at(fig, b.x + 18, b.y + 1, spec.legend[i].label));
  }
  // Scale bar: 120 px at 1/15 m per px is 8 m wide; the longest round length within a
  // quarter of it (2 m) is 30 px, labelled "0" and "2 m".
  CHECK(text_at(fig, l.scale_bar.x, l.scale_bar.y + 9, "0"));
  CHECK(text_at(fig, l.scale_bar.x + 30 - text_width("2 m") / 2, l.scale_bar.y + 9, "2 m"));
  CHECK(same(fig.at(l.scale_bar.x + 5, l.scale_bar.y + 2), kInk));     // first half ink
  CHECK(same(fig.at(l.scale_bar.x + 22, l.scale_bar.y + 2), kPaper));  // second half paper
  CHECK(same(fig.at(l.scale_bar.x + 30, l.scale_bar.y + 2), kInk));    // its end
  // North arrow: the N, and the arrow's head pointing up (narrow at the top).
  CHECK(text_at(fig, l.north.x + (11 - kGlyphW) / 2, l.north.y, "N"));
  const int head = l.north.y + kGlyphH + 3;
  CHECK(same(fig.at(l.north.x + 5, head + 1), kInk));
  CHECK(same(fig.at(l.north.x, head + 1), kPaper));
  CHECK(same(fig.at(l.north.x, head + 6), kInk));
}

TEST_CASE("figure negative controls: what the spec leaves out is not drawn", "[render]") {
  const Image map(50, 40, kUnknown);
  FigureSpec bare;
  const FigureLayout l = layout_figure(map.width, map.height, bare);
  const Image fig = compose_figure(map, bare);
  CHECK(l.ticks.empty());
  CHECK(l.legend.empty());
  // Only the map and its outline: ink is exactly the outline's pixels.
  CHECK(ink_in(fig, Box{0, 0, fig.width, fig.height}) == 2 * (50 + 2) + 2 * 40);
  // A title that is not the drawn one is not found.
  const FigureSpec spec = elevation_spec();
  const Image full = compose_figure(map, spec);
  const FigureLayout fl = layout_figure(map.width, map.height, spec);
  CHECK_FALSE(text_at(full, fl.title.x, fl.title.y, "Terrain elevatiom", 2));
  CHECK_FALSE(text_at(full, fl.ticks[0].x, fl.ticks[0].y, "0.1"));
}

TEST_CASE("nice ticks and their text, worked by hand", "[render]") {
  const auto t01 = nice_ticks(0.0, 1.0, 5);  // step 0.2
  REQUIRE(t01.size() == 6);
  CHECK(t01[5] == Approx(1.0));
  CHECK(tick_text(t01[1], 0.2) == "0.2");
  const auto t08 = nice_ticks(0.0, 0.8, 5);  // 0.16 -> 0.2: 0, 0.2, .., 0.8
  REQUIRE(t08.size() == 5);
  CHECK(t08[4] == Approx(0.8));
  const auto narrow = nice_ticks(10.0, 10.004, 5);  // 0.0008 -> 0.001
  REQUIRE(narrow.size() == 5);
  CHECK(tick_text(narrow[2], 0.001) == "10.002");
  CHECK(tick_text(-0.0, 0.1) == "0.0");
  CHECK(tick_text(-1e-17, 0.5) == "0.0");
  CHECK(tick_text(250.0, 50.0) == "250");
  // A range too narrow for two ticks at the first step halves it until it has two.
  CHECK(nice_ticks(0.12, 0.19, 1).size() >= 2);
  CHECK(nice_ticks(1.0, 1.0, 5).size() == 1);
  CHECK(nice_ticks(NAN, 1.0, 5).empty());
}

// The distance metric: CIE76 ΔE*ab (Euclidean in CIELAB, D65), where about 2.3 is just
// noticeable. Checked against published values first: sRGB red is L*a*b* (53.24, 80.09,
// 67.20), so its distance from black is 117.3; white is L* = 100. The tolerance (0.1) covers
// the 4-digit matrix coefficients.
TEST_CASE("colour distance: CIE76 against published CIELAB values", "[render]") {
  CHECK(delta_e76(Rgb{255, 255, 255}, Rgb{0, 0, 0}) == Approx(100.0).margin(0.1));
  CHECK(delta_e76(Rgb{255, 0, 0}, Rgb{0, 0, 0}) == Approx(117.3).margin(0.1));
  CHECK(delta_e76(Rgb{10, 20, 30}, Rgb{10, 20, 30}) == 0.0);
}

// Thresholds. Lethal: the pair the issue reported as hard to tell apart (black lethal beside
// viridis's dark purple) is 48.7 apart by this metric, so "no cost reaches it" needs clearly
// more: 60. Unknown, free and obstacle: 20 (about nine just-noticeable differences, more than
// the colour map's own step between neighbouring cells of a smooth map), against every colour
// that shares an image with them.
TEST_CASE("special colours stand apart from the colour maps and each other", "[render]") {
  constexpr double kLethalMin = 60.0;
  constexpr double kSpecialMin = 20.0;
  // Hybrid image: viridis costs, lethal, unknown.
  CHECK(min_delta_e76(kLethal, &viridis) >= kLethalMin);
  CHECK(min_delta_e76(kUnknown, &viridis) >= kSpecialMin);
  CHECK(delta_e76(kLethal, kUnknown) >= kSpecialMin);
  // Cost, global and σ images: inferno, unknown.
  CHECK(min_delta_e76(kUnknown, &inferno) >= kSpecialMin);
  // Trinary image: obstacle, free, unknown, and the path's unknown-roll magenta.
  CHECK(delta_e76(kObstacle, kFree) >= kSpecialMin);
  CHECK(delta_e76(kObstacle, kUnknown) >= kSpecialMin);
  CHECK(delta_e76(kFree, kUnknown) >= kSpecialMin);
  CHECK(delta_e76(kRollUnknown, kObstacle) >= kSpecialMin);
  CHECK(delta_e76(kRollUnknown, kFree) >= kSpecialMin);
  CHECK(delta_e76(kRollUnknown, kUnknown) >= kSpecialMin);
  // Negative controls: the old black lethal fails the lethal threshold, and a grey shifted
  // towards viridis's middle fails the unknown one.
  CHECK(min_delta_e76(Rgb{0, 0, 0}, &viridis) < kLethalMin);
  CHECK(min_delta_e76(Rgb{60, 135, 135}, &viridis) < kSpecialMin);
}

TEST_CASE("region and scale: the raster has the size asked for", "[render]") {
  // Grid of 20 × 20 cells of 0.5 m from cell (-10, -10): x, y in [-5, 5) m.
  const terrastat::GridSpec g{terrastat::CellIndex{-10, -10}, 20, 20, 0.5};
  // Centres (i + 0.5) × 0.5 in [0, 2] m: i = 0..3 (2.25 is out); in [0, 1] m: i = 0, 1.
  const auto c = region_crop(g, Region{0.0, 0.0, 2.0, 1.0});
  REQUIRE(c);
  CHECK(c->x0 == 10);
  CHECK(c->y0 == 10);
  CHECK(c->nx == 4);
  CHECK(c->ny == 2);
  // Clipped at the grid's edge; none inside: refused.
  const auto edge = region_crop(g, Region{3.0, -100.0, 100.0, 100.0});
  REQUIRE(edge);
  CHECK(edge->nx == 4);  // centres 3.25 .. 4.75
  CHECK(edge->ny == 20);
  CHECK_FALSE(region_crop(g, Region{6.0, 0.0, 9.0, 1.0}));
  CHECK_FALSE(region_crop(g, Region{1.0, 0.0, 0.0, 1.0}));
  // 4 × 2 cells at 2.5 px per cell: 10 × 5 pixels; cell (0, 1) (north-west) is rows 0..2.
  Field f{4, 2, 0.5, {0.0, 0.0, 0.0, 0.0, 1.0, NAN, NAN, NAN}};
  const Image img = field_raster(f, &viridis, 2.5, 0.0, 1.0);
  CHECK(img.width == 10);
  CHECK(img.height == 5);
  CHECK(same(img.at(0, 0), viridis(1.0)));
  CHECK(same(img.at(3, 0), kUnknown));
  CHECK(same(img.at(0, 4), viridis(0.0)));
  CHECK(raster_size(4, 50.0) == 200);  // --width 200 over 4 cells
  // In a figure, the raster sits whole at layout().map.
  const FigureLayout l = layout_figure(img.width, img.height, elevation_spec());
  CHECK(l.map.w == 10);
  CHECK(l.map.h == 5);
}
