#pragma once
// A 3-D ground-truth world for the simulator: a ground height field (plane, slopes, berms,
// rough relief, ramps with a cross slope, ditches cut into it) and solid objects on it
// (boxes: crates, kerbs, walls and building faces, vehicles, sign panels; vertical
// cylinders: poles, trunks; ellipsoids: bushes, canopies), any of them porous (vegetation:
// a ray inside travels an exponentially distributed free path before it hits). Worlds are
// data files (world_file.hpp); the demo Scene (scene.hpp) stays as it was.
//
// Heights of objects are relative to the natural ground under their centre. Units SI, map
// frame ENU. Not real-time code: tools only.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace terrastat::sim {

struct Berm {  // a ridge (height > 0) or swale (< 0) along a segment, cosine cross-profile
  double x0, y0, x1, y1;
  double height;
  double half_width;
};
struct Ramp {  // a planar incline over a rectangle: rises `grade` per metre along +x from
               // x0, and `cross` per metre along +y from the rectangle's centre line
  double x0, y0, x1, y1;
  double grade;
  double cross;
};
struct Ditch {  // a rectangular cut of `depth` below the ground (vertical walls)
  double x0, y0, x1, y1;
  double depth;
};

enum class Shape : std::uint8_t { kBox, kCylinder, kEllipsoid };

struct Object {
  Shape shape = Shape::kBox;
  std::string kind;  // "box", "wall", "vehicle", "pole", "bush", ... (reports)
  double cx = 0.0;   // centre, m
  double cy = 0.0;
  double yaw = 0.0;  // boxes only, rad
  double sx = 1.0;   // box: full size x, y; cylinder: radius in sx; ellipsoid: semi-axes
  double sy = 1.0;
  double z0 = 0.0;       // bottom above the ground at the centre, m
  double z1 = 1.0;       // top above the ground at the centre, m
  double density = 0.0;  // porous: hits per metre inside (0: solid)
};

struct Ground {
  double base = 0.0;
  double slope_x = 0.0;           // rise per metre east
  double slope_y = 0.0;           // rise per metre north
  double rough_amplitude = 0.0;   // m (1σ of the relief)
  double rough_wavelength = 2.0;  // m
  std::uint64_t rough_seed = 1;
  std::vector<Berm> berms;
  std::vector<Ramp> ramps;
  std::vector<Ditch> ditches;
};

class World {
 public:
  World() = default;
  World(Ground ground, std::vector<Object> objects);

  // The natural ground (no ditch, no object).
  [[nodiscard]] double natural_ground(double x, double y) const noexcept;
  // The ground the lidar sees: natural ground less any ditch.
  [[nodiscard]] double ground(double x, double y) const noexcept;
  // The highest surface of the solid (non-overhanging) world at (x, y) below `clearance`
  // above the natural ground: ground, or an object's top (for ground truth).
  [[nodiscard]] double top(double x, double y, double clearance) const noexcept;
  // Distance along a unit ray to the first hit (ground or object), or < 0 for none within
  // max_range. Porous objects draw their free path from rng.
  [[nodiscard]] double cast(const double o[3], const double d[3], double max_range,
                            std::mt19937_64& rng) const;

  [[nodiscard]] const Ground& ground_params() const noexcept { return ground_; }
  [[nodiscard]] const std::vector<Object>& objects() const noexcept { return objects_; }
  // Bounds of the ground's height (for ray marching), m.
  [[nodiscard]] double ground_max(double x, double y, double radius) const noexcept;

 private:
  [[nodiscard]] double rough(double x, double y) const noexcept;
  [[nodiscard]] double object_hit(const Object& ob, const double o[3], const double d[3],
                                  double t_max, std::mt19937_64& rng) const;
  Ground ground_;
  std::vector<Object> objects_;
  std::vector<double> base_z_;  // natural ground at each object's centre
  // The rough relief: a sum of plane waves with seeded directions and phases.
  struct Wave {
    double kx, ky, phase, amp;
  };
  std::vector<Wave> waves_;
};

}  // namespace terrastat::sim
