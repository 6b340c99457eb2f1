#include "tools/repro/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/render/font.hpp"

namespace terrastat::repro {
namespace {
constexpr render::Rgb kAxis{0, 0, 0};
constexpr render::Rgb kGrid{225, 225, 225};

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return buf;
}
}  // namespace

Plot::Plot(int width, int height, double x0, double x1, double y0, double y1, double dx, double dy)
    : img_(width, height, render::Rgb{255, 255, 255}), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  for (double x = x0; x <= x1 + 1e-9; x += dx) {
    for (int y = py(y1); y <= py(y0); ++y) {
      img_.at(px(x), y) = kGrid;
    }
    const std::string t = label(x);
    render::draw_text(img_, px(x) - render::text_width(t) / 2, py(y0) + 6, t, kAxis);
  }
  for (double y = y0; y <= y1 + 1e-9; y += dy) {
    for (int x = px(x0); x <= px(x1); ++x) {
      img_.at(x, py(y)) = kGrid;
    }
    const std::string t = label(y);
    render::draw_text(img_, px(x0) - render::text_width(t) - 4, py(y) - 3, t, kAxis);
  }
  for (int y = py(y1); y <= py(y0); ++y) {
    img_.at(px(x0), y) = kAxis;
  }
  for (int x = px(x0); x <= px(x1); ++x) {
    img_.at(x, py(y0)) = kAxis;
  }
}

int Plot::px(double x) const {
  const double f = (x - x0_) / (x1_ - x0_);
  return std::clamp(left_ + static_cast<int>(std::lround(f * (img_.width - left_ - right_ - 1))), 0,
                    img_.width - 1);
}

int Plot::py(double y) const {
  const double f = (y - y0_) / (y1_ - y0_);
  const int h = img_.height - top_ - bottom_ - 1;
  return std::clamp(top_ + h - static_cast<int>(std::lround(f * h)), 0, img_.height - 1);
}

void Plot::dot(int x, int y, render::Rgb c, int r) {
  for (int j = -r; j <= r; ++j) {
    for (int i = -r; i <= r; ++i) {
      if (i * i + j * j <= r * r && x + i >= 0 && x + i < img_.width && y + j >= 0 &&
          y + j < img_.height) {
        img_.at(x + i, y + j) = c;
      }
    }
  }
}

void Plot::line(const std::vector<std::array<double, 2>>& pts, render::Rgb c, int thick) {
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const int xa = px(pts[k - 1][0]);
    const int ya = py(pts[k - 1][1]);
    const int xb = px(pts[k][0]);
    const int yb = py(pts[k][1]);
    const int n = std::max({std::abs(xb - xa), std::abs(yb - ya), 1});
    for (int s = 0; s <= n; ++s) {
      dot(xa + (xb - xa) * s / n, ya + (yb - ya) * s / n, c, thick / 2);
    }
  }
}

void Plot::marker(double x, double y, render::Rgb c, int r) { dot(px(x), py(y), c, r); }

void Plot::legend(int index, render::Rgb c) {
  const int x = img_.width - right_ - 40;
  const int y = top_ + 6 + 14 * index;
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 16; ++i) {
      img_.at(x + i, y + j) = c;
    }
  }
  render::draw_text(img_, x + 20, y, std::to_string(index + 1), kAxis);
}

}  // namespace terrastat::repro
