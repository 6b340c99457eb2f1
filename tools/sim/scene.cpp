#include "tools/sim/scene.hpp"

#include <cmath>

namespace terrastat::sim {

Scene Scene::demo() {
  Scene s;
  s.boxes_ = {
      {8.0, 3.0, 9.0, 4.5, 0.6},      // crate left of the path
      {14.0, -4.5, 15.5, -3.0, 1.0},  // tall block right of the path
      {20.0, 2.0, 22.0, 2.6, 0.2},    // kerb-like step, traversable
      {26.0, -1.0, 27.0, 1.0, -0.6},  // ditch across the path
      {32.0, 4.0, 36.0, 4.4, 1.2},    // wall segment
  };
  return s;
}

double Scene::ground(double x, double y) const noexcept {
  return base + slope_x * x + undulation * std::sin(0.15 * x) * std::cos(0.11 * y);
}

double Scene::height(double x, double y) const noexcept {
  double h = ground(x, y);
  for (const Box& b : boxes_) {
    if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1) {
      h += b.height;
    }
  }
  return h;
}

}  // namespace terrastat::sim
