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

}  // namespace terrastat::render
