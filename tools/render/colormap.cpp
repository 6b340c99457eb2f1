#include "tools/render/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace terrastat::render {
namespace {

using Stops = std::array<std::array<double, 3>, 5>;

// Five stops sampled from the published maps, linearly interpolated between.
constexpr Stops kViridis = {{{0.267, 0.005, 0.329},
                             {0.230, 0.322, 0.546},
                             {0.128, 0.567, 0.551},
                             {0.369, 0.789, 0.383},
                             {0.993, 0.906, 0.144}}};
constexpr Stops kInferno = {{{0.001, 0.000, 0.014},
                             {0.341, 0.062, 0.429},
                             {0.735, 0.216, 0.330},
                             {0.978, 0.557, 0.035},
                             {0.988, 0.998, 0.645}}};

Rgb lookup(const Stops& s, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const double x = t * static_cast<double>(s.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), s.size() - 2);
  const double f = x - static_cast<double>(i);
  auto ch = [&](std::size_t c) {
    const double v = s[i][c] + f * (s[i + 1][c] - s[i][c]);
    return static_cast<std::uint8_t>(std::lround(255.0 * v));
  };
  return Rgb{ch(0), ch(1), ch(2)};
}

}  // namespace

Rgb viridis(double t) { return lookup(kViridis, t); }
Rgb inferno(double t) { return lookup(kInferno, t); }

namespace {

struct Lab {
  double l, a, b;
};

double linear(std::uint8_t v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double lab_f(double t) {
  constexpr double kD = 6.0 / 29.0;
  return t > kD * kD * kD ? std::cbrt(t) : t / (3.0 * kD * kD) + 4.0 / 29.0;
}

Lab to_lab(Rgb c) {
  const double r = linear(c.r), g = linear(c.g), b = linear(c.b);
  // sRGB (D65) to XYZ, normalised by the D65 white point.
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const double fx = lab_f(x), fy = lab_f(y), fz = lab_f(z);
  return Lab{116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

}  // namespace

double delta_e76(Rgb a, Rgb b) {
  const Lab p = to_lab(a), q = to_lab(b);
  return std::sqrt((p.l - q.l) * (p.l - q.l) + (p.a - q.a) * (p.a - q.a) +
                   (p.b - q.b) * (p.b - q.b));
}

double min_delta_e76(Rgb c, ColourMap cmap, int samples) {
  double best = 1e9;
  for (int i = 0; i <= samples; ++i) {
    best = std::min(best, delta_e76(c, cmap(static_cast<double>(i) / samples)));
  }
  return best;
}

}  // namespace terrastat::render
