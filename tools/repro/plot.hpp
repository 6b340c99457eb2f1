#pragma once
// Minimal line and scatter plots for the reproduction report (PNG through tools/render):
// a white canvas, a unit-square data area with axes, ticks labelled with the renderer's
// numeric font, polylines and markers in a fixed palette. Labels other than numbers are in
// the report's captions (the font has digits only).
#include <array>
#include <string>
#include <vector>

#include "tools/render/image.hpp"

namespace terrastat::repro {

inline constexpr std::array<render::Rgb, 4> kPalette = {
    render::Rgb{0, 114, 178}, render::Rgb{213, 94, 0}, render::Rgb{0, 158, 115},
    render::Rgb{204, 121, 167}};

class Plot {
 public:
  // Data range [x0, x1] × [y0, y1]; ticks every dx, dy.
  Plot(int width, int height, double x0, double x1, double y0, double y1, double dx, double dy);
  void line(const std::vector<std::array<double, 2>>& pts, render::Rgb c, int thick = 2);
  void marker(double x, double y, render::Rgb c, int r = 3);
  // A legend swatch with a number (method index + 1) at the top right, in order.
  void legend(int index, render::Rgb c);
  [[nodiscard]] const render::Image& image() const noexcept { return img_; }

 private:
  [[nodiscard]] int px(double x) const;
  [[nodiscard]] int py(double y) const;
  void dot(int x, int y, render::Rgb c, int r);
  render::Image img_;
  double x0_, x1_, y0_, y1_;
  int left_ = 40;
  int bottom_ = 24;
  int top_ = 10;
  int right_ = 10;
};

}  // namespace terrastat::repro
