#include "tools/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace terrastat::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNone = std::numeric_limits<double>::infinity();

// Entry and exit of the ray o + t·d in the slab lo <= x <= hi; false when it misses.
bool slab(double o, double d, double lo, double hi, double& t0, double& t1) {
  if (std::fabs(d) < 1e-15) {
    return o >= lo && o <= hi;
  }
  double a = (lo - o) / d;
  double b = (hi - o) / d;
  if (a > b) {
    std::swap(a, b);
  }
  t0 = std::max(t0, a);
  t1 = std::min(t1, b);
  return t0 <= t1;
}

double segment_distance(double x, double y, const Berm& b) {
  const double vx = b.x1 - b.x0;
  const double vy = b.y1 - b.y0;
  const double l2 = vx * vx + vy * vy;
  double s = l2 > 0.0 ? ((x - b.x0) * vx + (y - b.y0) * vy) / l2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const double dx = x - (b.x0 + s * vx);
  const double dy = y - (b.y0 + s * vy);
  return std::sqrt(dx * dx + dy * dy);
}

bool inside(double x, double y, double x0, double y0, double x1, double y1) {
  return x >= x0 && x < x1 && y >= y0 && y < y1;
}

}  // namespace

World::World(Ground ground, std::vector<Object> objects)
    : ground_(std::move(ground)), objects_(std::move(objects)) {
  if (ground_.rough_amplitude > 0.0) {
    std::mt19937_64 rng(ground_.rough_seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    constexpr int kWaves = 8;
    // Equal-amplitude waves of random direction and phase, wavelengths 0.5–1.5 × nominal:
    // the sum has standard deviation rough_amplitude.
    const double amp = ground_.rough_amplitude * std::sqrt(2.0 / kWaves);
    for (int i = 0; i < kWaves; ++i) {
      const double dir = 2.0 * kPi * u(rng);
      const double k = 2.0 * kPi / (ground_.rough_wavelength * (0.5 + u(rng)));
      waves_.push_back(Wave{k * std::cos(dir), k * std::sin(dir), 2.0 * kPi * u(rng), amp});
    }
  }
  for (const Object& ob : objects_) {
    base_z_.push_back(natural_ground(ob.cx, ob.cy));
  }
}

double World::rough(double x, double y) const noexcept {
  double h = 0.0;
  for (const Wave& w : waves_) {
    h += w.amp * std::sin(w.kx * x + w.ky * y + w.phase);
  }
  return h;
}

double World::natural_ground(double x, double y) const noexcept {
  double h = ground_.base + ground_.slope_x * x + ground_.slope_y * y + rough(x, y);
  for (const Berm& b : ground_.berms) {
    const double d = segment_distance(x, y, b);
    if (d < b.half_width) {
      h += b.height * 0.5 * (1.0 + std::cos(kPi * d / b.half_width));
    }
  }
  for (const Ramp& r : ground_.ramps) {
    if (inside(x, y, r.x0, r.y0, r.x1, r.y1)) {
      h += r.grade * (x - r.x0) + r.cross * (y - 0.5 * (r.y0 + r.y1));
    }
  }
  return h;
}

double World::ground(double x, double y) const noexcept {
  double h = natural_ground(x, y);
  for (const Ditch& d : ground_.ditches) {
    if (inside(x, y, d.x0, d.y0, d.x1, d.y1)) {
      h -= d.depth;
    }
  }
  return h;
}

double World::top(double x, double y, double clearance) const noexcept {
  const double g = natural_ground(x, y);
  double h = ground(x, y);
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const Object& ob = objects_[i];
    const double bz = base_z_[i];
    if (bz + ob.z0 >= g + clearance) {
      continue;  // overhead (a canopy): not in the vehicle's way
    }
    const double dx = x - ob.cx;
    const double dy = y - ob.cy;
    double t = -kNone;
    if (ob.shape == Shape::kBox) {
      const double c = std::cos(ob.yaw);
      const double s = std::sin(ob.yaw);
      const double u = c * dx + s * dy;
      const double v = -s * dx + c * dy;
      if (std::fabs(u) <= 0.5 * ob.sx && std::fabs(v) <= 0.5 * ob.sy) {
        t = bz + ob.z1;
      }
    } else if (ob.shape == Shape::kCylinder) {
      if (dx * dx + dy * dy <= ob.sx * ob.sx) {
        t = bz + ob.z1;
      }
    } else {
      const double q = (dx / ob.sx) * (dx / ob.sx) + (dy / ob.sy) * (dy / ob.sy);
      if (q <= 1.0) {
        t = bz + 0.5 * (ob.z0 + ob.z1) + 0.5 * (ob.z1 - ob.z0) * std::sqrt(1.0 - q);
      }
    }
    h = std::max(h, std::min(t, g + clearance));
  }
  return h;
}

double World::ground_max(double x, double y, double radius) const noexcept {
  (void)radius;
  return natural_ground(x, y);
}

namespace {

// The parameter interval [t0, t1] (clipped to [0, t_max] on entry) where the ray o + t·d is
// inside the object, in its own frame; false when it misses.
bool box_interval(const Object& ob, double bz, const double o[3], const double d[3], double& t0,
                  double& t1) {
  const double c = std::cos(ob.yaw);
  const double s = std::sin(ob.yaw);
  const double px = o[0] - ob.cx;
  const double py = o[1] - ob.cy;
  return slab(c * px + s * py, c * d[0] + s * d[1], -0.5 * ob.sx, 0.5 * ob.sx, t0, t1) &&
         slab(-s * px + c * py, -s * d[0] + c * d[1], -0.5 * ob.sy, 0.5 * ob.sy, t0, t1) &&
         slab(o[2], d[2], bz + ob.z0, bz + ob.z1, t0, t1);
}

bool cylinder_interval(const Object& ob, double bz, const double o[3], const double d[3],
                       double& t0, double& t1) {
  const double px = o[0] - ob.cx;
  const double py = o[1] - ob.cy;
  const double a = d[0] * d[0] + d[1] * d[1];
  const double b = px * d[0] + py * d[1];
  const double c = px * px + py * py - ob.sx * ob.sx;
  if (a < 1e-15) {
    if (c > 0.0) {
      return false;
    }
  } else {
    const double disc = b * b - a * c;
    if (disc < 0.0) {
      return false;
    }
    const double r = std::sqrt(disc);
    t0 = std::max(t0, (-b - r) / a);
    t1 = std::min(t1, (-b + r) / a);
  }
  return t0 <= t1 && slab(o[2], d[2], bz + ob.z0, bz + ob.z1, t0, t1);
}

bool ellipsoid_interval(const Object& ob, double bz, const double o[3], const double d[3],
                        double& t0, double& t1) {
  const double sz = 0.5 * (ob.z1 - ob.z0);
  const double q[3] = {(o[0] - ob.cx) / ob.sx, (o[1] - ob.cy) / ob.sy,
                       (o[2] - (bz + 0.5 * (ob.z0 + ob.z1))) / sz};
  const double e[3] = {d[0] / ob.sx, d[1] / ob.sy, d[2] / sz};
  const double a = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  const double b = q[0] * e[0] + q[1] * e[1] + q[2] * e[2];
  const double c = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0.0) {
    return false;
  }
  const double r = std::sqrt(disc);
  t0 = std::max(t0, (-b - r) / a);
  t1 = std::min(t1, (-b + r) / a);
  return t0 <= t1;
}

}  // namespace

double World::object_hit(const Object& ob, const double o[3], const double d[3], double t_max,
                         std::mt19937_64& rng) const {
  const auto i = static_cast<std::size_t>(&ob - objects_.data());
  const double bz = base_z_[i];
  double t0 = 0.0;
  double t1 = t_max;
  const bool inside = ob.shape == Shape::kBox        ? box_interval(ob, bz, o, d, t0, t1)
                      : ob.shape == Shape::kCylinder ? cylinder_interval(ob, bz, o, d, t0, t1)
                                                     : ellipsoid_interval(ob, bz, o, d, t0, t1);
  if (!inside) {
    return kNone;
  }
  if (ob.density <= 0.0) {
    return t0;
  }
  // Porous: the free path inside is exponential; past the far side the ray goes on.
  std::exponential_distribution<double> free_path(ob.density);
  const double t = t0 + free_path(rng);
  if (t > t1) {
    return kNone;
  }
  return t;
}

double World::cast(const double o[3], const double d[3], double max_range,
                   std::mt19937_64& rng) const {
  double best = max_range;
  bool hit = false;
  for (const Object& ob : objects_) {
    const double t = object_hit(ob, o, d, best, rng);
    if (t < best) {
      best = t;
      hit = true;
    }
  }
  // The ground by marching with a step no longer than the height above it allows for a
  // ground that rises at most kSlope per metre, to the nearer of the object hit and the range
  // limit. Steeper ground (berm flanks, ramp ends, ditch walls: vertical) is found one step
  // late, below the surface, and the crossing is bisected; only a ridge thinner than a step
  // (none in these worlds: the relief's wavelengths are metres) could be stepped over.
  constexpr double kSlope = 0.3;
  constexpr double kMinStep = 0.05;
  constexpr double kMaxStep = 1.0;
  const double dxy = std::sqrt(d[0] * d[0] + d[1] * d[1]);
  double t = 0.0;
  double above = o[2] - ground(o[0], o[1]);
  if (above <= 0.0) {
    return 0.0;  // the origin is underground: a hit at once
  }
  while (t < best) {
    const double step =
        std::clamp(above / (std::max(0.0, -d[2]) + kSlope * dxy), kMinStep, kMaxStep);
    const double next = std::min(t + step, best);
    above = o[2] + next * d[2] - ground(o[0] + next * d[0], o[1] + next * d[1]);
    if (above <= 0.0) {
      double lo = t;
      double hi = next;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        const bool below = o[2] + mid * d[2] <= ground(o[0] + mid * d[0], o[1] + mid * d[1]);
        (below ? hi : lo) = mid;
      }
      return hi;
    }
    t = next;
  }
  return hit ? best : -1.0;
}

}  // namespace terrastat::sim
