#include "tools/render/figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "tools/render/font.hpp"

namespace terrastat::render {
namespace {

constexpr int kMargin = 10;
constexpr int kTitleBig = 2;  // font scale of the first title line
constexpr int kLine = kGlyphH + 4;
constexpr int kBigLine = kGlyphH * kTitleBig + 6;
constexpr int kPanelGap = 20;  // map to the right-hand panel
constexpr int kBarW = 16;
constexpr int kBarMinH = 80;
constexpr int kTickLen = 4;
constexpr int kSwatchW = 12;
constexpr int kSwatchH = 10;
constexpr int kLegendRow = 14;
constexpr int kArrowW = 11;
constexpr int kArrowH = 14;
constexpr int kScaleH = 5;

void fill(Image& img, const Box& b, Rgb c) {
  for (int y = std::max(0, b.y); y < std::min(img.height, b.y + b.h); ++y) {
    for (int x = std::max(0, b.x); x < std::min(img.width, b.x + b.w); ++x) {
      img.at(x, y) = c;
    }
  }
}

void outline(Image& img, const Box& b, Rgb c) {
  fill(img, Box{b.x - 1, b.y - 1, b.w + 2, 1}, c);
  fill(img, Box{b.x - 1, b.y + b.h, b.w + 2, 1}, c);
  fill(img, Box{b.x - 1, b.y, 1, b.h}, c);
  fill(img, Box{b.x + b.w, b.y, 1, b.h}, c);
}

std::string scale_label(const ColourScale& s) {
  return s.units.empty() ? s.label : s.label + " [" + s.units + "]";
}

// The longest round distance not over a quarter of the map's width (the shortest if none).
double scale_length_m(int map_w, double m_per_px) {
  constexpr std::array<double, 13> kLengths = {0.1,  0.2,  0.5,   1.0,   2.0,   5.0,   10.0,
                                               20.0, 50.0, 100.0, 200.0, 500.0, 1000.0};
  const double want = 0.25 * map_w * m_per_px;
  double len = kLengths.front();
  for (const double c : kLengths) {
    len = c <= want ? c : len;
  }
  return len;
}

std::string metres_text(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, m < 1.0 ? "%.1f m" : "%.0f m", m);
  return buf;
}

double tick_step(const std::vector<double>& ticks) {
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
    return std::isfinite(lo) ? std::vector<double>{lo} : std::vector<double>{};
  }
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  double step = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * std::pow(10.0, std::floor(std::log10(raw))) >= raw) {
      step = m * std::pow(10.0, std::floor(std::log10(raw)));
      break;
    }
  }
  std::vector<double> out;
  for (int tries = 0; tries < 4 && out.size() < 2; ++tries, step /= 2.0) {
    out.clear();
    const double first = std::ceil(lo / step - 1e-9) * step;
    // Bounded: at most (hi - lo) / step + 1 <= 2 * target + 1 values.
    for (double v = first; v <= hi + 1e-9 * step && out.size() < 64; v += step) {
      out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    }
  }
  return out;
}

std::string tick_text(double value, double step) {
  const int decimals =
      step > 0.0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 2;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), value);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') {
    s.erase(0, 1);  // no "-0.0"
  }
  return s;
}

FigureLayout layout_figure(int map_w, int map_h, const FigureSpec& spec) {
  FigureLayout l;
  int title_w = 0, title_h = 0;
  for (std::size_t i = 0; i < spec.title.size(); ++i) {
    const int scale = i == 0 ? kTitleBig : 1;
    title_w = std::max(title_w, text_width(spec.title[i], scale));
    title_h += i == 0 ? kBigLine : kLine;
  }
  l.title = Box{kMargin, kMargin, title_w, title_h};
  l.map = Box{kMargin, kMargin + title_h + (title_h > 0 ? 6 : 0), map_w, map_h};
  const int px = l.map.x + map_w + kPanelGap;
  int py = l.map.y;
  int panel_w = 0;
  if (spec.scale) {
    const ColourScale& s = *spec.scale;
    panel_w = text_width(scale_label(s));
    py += kLine + 2;
    l.bar = Box{px, py, kBarW, std::max(kBarMinH, std::min(map_h - kLine - 2, 400))};
    l.tick_values = nice_ticks(s.lo, s.hi, 5);
    const double step = tick_step(l.tick_values);
    for (const double v : l.tick_values) {
      const double t = (v - s.lo) / (s.hi - s.lo);
      const int ty = l.bar.y + static_cast<int>(std::lround((1.0 - t) * (l.bar.h - 1)));
      const std::string text = tick_text(v, step);
      const Box b{px + kBarW + kTickLen + 3, ty - kGlyphH / 2, text_width(text), kGlyphH};
      l.ticks.push_back(b);
      panel_w = std::max(panel_w, b.x + b.w - px);
    }
    py = l.bar.y + l.bar.h + 14;
  }
  for (const Swatch& s : spec.legend) {
    const Box b{px, py, kSwatchW + 6 + text_width(s.label), kSwatchH};
    l.legend.push_back(b);
    panel_w = std::max(panel_w, b.w);
    py += kLegendRow;
  }
  int bottom = std::max(py, l.map.y + map_h);
  int right = std::max(l.title.x + title_w, l.map.x + map_w);
  if (spec.m_per_px > 0.0) {
    l.north = Box{px, py + 4, std::max(kArrowW, text_width(spec.up)), kArrowH + kGlyphH + 3};
    bottom = std::max(bottom, l.north.y + l.north.h);
    const double len = scale_length_m(map_w, spec.m_per_px);
    const int w = std::max(1, static_cast<int>(std::lround(len / spec.m_per_px)));
    const std::string label = metres_text(len);
    l.scale_bar =
        Box{l.map.x, l.map.y + map_h + 10, w + text_width(label) / 2 + 1, kScaleH + 4 + kGlyphH};
    bottom = std::max(bottom, l.scale_bar.y + l.scale_bar.h);
    right = std::max(right, l.scale_bar.x + l.scale_bar.w);
    panel_w = std::max(panel_w, l.north.w);
  }
  if (panel_w > 0) {
    right = std::max(right, px + panel_w);
  }
  l.width = right + kMargin;
  l.height = bottom + kMargin;
  return l;
}

namespace {

void draw_bar(Image& img, const FigureLayout& l, const ColourScale& s) {
  draw_text(img, l.bar.x, l.map.y, scale_label(s), kInk);
  for (int y = 0; y < l.bar.h; ++y) {
    const double t = l.bar.h > 1 ? 1.0 - static_cast<double>(y) / (l.bar.h - 1) : 0.0;
    fill(img, Box{l.bar.x, l.bar.y + y, l.bar.w, 1}, s.cmap(t));
  }
  outline(img, l.bar, kInk);
  const double step = tick_step(l.tick_values);
  for (std::size_t i = 0; i < l.ticks.size(); ++i) {
    const Box& b = l.ticks[i];
    fill(img, Box{l.bar.x + l.bar.w, b.y + kGlyphH / 2, kTickLen, 1}, kInk);
    draw_text(img, b.x, b.y, tick_text(l.tick_values[i], step), kInk);
  }
}

// North arrow: an N (or the spec's label) over an upward arrow.
void draw_north(Image& img, const Box& n, const std::string& up) {
  draw_text(img, n.x + (n.w - text_width(up) + 1) / 2, n.y, up, kInk);
  const int top = n.y + kGlyphH + 3;
  const int cx = n.x + n.w / 2;
  for (int r = 0; r < kArrowH; ++r) {
    if (r < kArrowH / 2) {
      // The head widens from one pixel to the full width over the top half.
      const int half = std::min(kArrowW / 2, r * (kArrowW / 2) / (kArrowH / 2 - 1));
      fill(img, Box{cx - half, top + r, 2 * half + 1, 1}, kInk);
    } else {
      fill(img, Box{cx - 1, top + r, 3, 1}, kInk);  // the shaft
    }
  }
}

// Scale bar: two halves, ink and paper, outlined; 0 and the length under its ends.
void draw_scale(Image& img, const FigureLayout& l, double m_per_px) {
  const Box& s = l.scale_bar;
  const double len = scale_length_m(l.map.w, m_per_px);
  const int w = std::max(1, static_cast<int>(std::lround(len / m_per_px)));
  fill(img, Box{s.x, s.y, w / 2, kScaleH}, kInk);
  outline(img, Box{s.x, s.y, w, kScaleH}, kInk);
  draw_text(img, s.x, s.y + kScaleH + 4, "0", kInk);
  const std::string label = metres_text(len);
  draw_text(img, s.x + w - text_width(label) / 2, s.y + kScaleH + 4, label, kInk);
}

}  // namespace

Image compose_figure(const Image& map, const FigureSpec& spec) {
  const FigureLayout l = layout_figure(map.width, map.height, spec);
  Image img(l.width, l.height, kPaper);
  int ty = l.title.y;
  for (std::size_t i = 0; i < spec.title.size(); ++i) {
    draw_text(img, l.title.x, ty, spec.title[i], kInk, i == 0 ? kTitleBig : 1);
    ty += i == 0 ? kBigLine : kLine;
  }
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      img.at(l.map.x + x, l.map.y + y) = map.at(x, y);
    }
  }
  outline(img, l.map, kInk);
  if (spec.scale) {
    draw_bar(img, l, *spec.scale);
  }
  for (std::size_t i = 0; i < spec.legend.size(); ++i) {
    const Box& b = l.legend[i];
    const Box sw{b.x, b.y, kSwatchW, kSwatchH};
    fill(img, sw, spec.legend[i].colour);
    outline(img, sw, kInk);
    draw_text(img, b.x + kSwatchW + 6, b.y + (kSwatchH - kGlyphH) / 2, spec.legend[i].label, kInk);
  }
  if (spec.m_per_px > 0.0) {
    draw_north(img, l.north, spec.up);
    draw_scale(img, l, spec.m_per_px);
  }
  return img;
}

Image side_by_side(const std::vector<Image>& panels, int gap) {
  int w = 0, h = 0;
  for (const Image& p : panels) {
    w += p.width + (w > 0 ? gap : 0);
    h = std::max(h, p.height);
  }
  Image out(std::max(w, 1), std::max(h, 1), kPaper);
  int x0 = 0;
  for (const Image& p : panels) {
    for (int y = 0; y < p.height; ++y) {
      for (int x = 0; x < p.width; ++x) {
        out.at(x0 + x, y) = p.at(x, y);
      }
    }
    x0 += p.width + gap;
  }
  return out;
}

}  // namespace terrastat::render
