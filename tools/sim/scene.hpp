#pragma once
// A 2.5-D ground-truth world: a gently undulating ground with box obstacles, ditches and a
// ramp. Height is a single-valued function of (x, y), which is all a 2.5-D map can hold.
#include <vector>

namespace terrastat::sim {

struct Box {
  double x0, y0, x1, y1;  // map-frame extent, metres
  double height;          // above (or, negative, below) the ground under it
};

class Scene {
 public:
  // The demo world of the Quick start: obstacles of 0.2 m (below the 0.35 m step limit) to
  // 1.0 m, a 0.6 m deep ditch, and a ramp, along a 40 m drive.
  static Scene demo();

  [[nodiscard]] double ground(double x, double y) const noexcept;
  [[nodiscard]] double height(double x, double y) const noexcept;
  [[nodiscard]] const std::vector<Box>& boxes() const noexcept { return boxes_; }

  double slope_x = 0.02;     // rise per metre east
  double undulation = 0.05;  // amplitude of a long-wave ground swell, metres
  double base = 100.0;       // ground elevation at the origin (not zero on purpose)

 private:
  std::vector<Box> boxes_;
};

}  // namespace terrastat::sim
