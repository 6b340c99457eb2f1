// The world simulator against analytic cases: ray casting on planes, boxes, cylinders,
// ellipsoids, ditches and porous volumes; the world file loader's checks; sensor geometry.
#include <catch2/catch.hpp>
#include <cmath>

#include "tools/sim/sensor_model.hpp"
#include "tools/sim/world.hpp"
#include "tools/sim/world_file.hpp"

using namespace terrastat::sim;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

double cast_dir(const World& w, double ox, double oy, double oz, double dx, double dy, double dz,
                std::mt19937_64& rng) {
  const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double o[3] = {ox, oy, oz};
  const double d[3] = {dx / n, dy / n, dz / n};
  return w.cast(o, d, 100.0, rng);
}
}  // namespace

TEST_CASE("rays meet planes, slopes and ditches where geometry says", "[sim][world]") {
  std::mt19937_64 rng(1);
  // Flat ground at z = 2: a ray down at 30° from 3.7 m travels (3.7 − 2)/sin 30° = 3.4 m.
  // Bisection to 2⁻³⁰ of a 5 cm step: 1e-9 m; 1e-7 allows for the float-free arithmetic.
  Ground g;
  g.base = 2.0;
  const World flat(g, {});
  CHECK(cast_dir(flat, 0, 0, 3.7, std::cos(30 * kDeg), 0, -std::sin(30 * kDeg), rng) ==
        Approx(3.4).margin(1e-7));
  // A slope z = 0.2·x: a horizontal ray at z = 1 meets it at x = 5.
  Ground s;
  s.slope_x = 0.2;
  const World slope(s, {});
  CHECK(cast_dir(slope, 0, 0, 1.0, 1, 0, 0, rng) == Approx(5.0).margin(1e-6));
  // A ray upward never hits; one pointing away within range neither.
  CHECK(cast_dir(flat, 0, 0, 3.7, 0, 0, 1, rng) < 0.0);
  // A 0.6 m ditch x ∈ [4, 6): a ray down at 45° from z = 1.5 above ground 0 crosses the
  // rim at x = 1.5 outside it; started at x = 3 it lands at x = 4.5, inside, on the floor
  // at −0.6 (2.1 m down, 2.1·√2 along).
  Ground d;
  d.ditches.push_back(Ditch{4.0, -1.0, 6.0, 1.0, 0.6});
  const World ditch(d, {});
  CHECK(cast_dir(ditch, 3.0, 0, 1.5, 1, 0, -1, rng) == Approx(2.1 * std::sqrt(2.0)).margin(1e-6));
  // The far wall of the ditch: a ray down the ditch at a shallow angle hits the wall at x = 6.
  CHECK(cast_dir(ditch, 4.1, 0, -0.1, 1, 0, -0.05, rng) ==
        Approx(std::sqrt(1.9 * 1.9 + 0.095 * 0.095)).margin(1e-3));
}

TEST_CASE("rays meet boxes, cylinders and ellipsoids analytically", "[sim][world]") {
  std::mt19937_64 rng(2);
  Object box;
  box.cx = 10.0;
  box.sx = 2.0;
  box.sy = 2.0;
  box.z1 = 1.0;
  Object rotated = box;
  rotated.cy = 10.0;
  rotated.yaw = 45 * kDeg;
  Object pole;
  pole.shape = Shape::kCylinder;
  pole.cx = 5.0;
  pole.cy = -5.0;
  pole.sx = 0.1;
  pole.z1 = 3.0;
  Object bush;
  bush.shape = Shape::kEllipsoid;
  bush.cx = -6.0;
  bush.sx = 1.0;
  bush.sy = 1.0;
  bush.z0 = 0.0;
  bush.z1 = 2.0;
  const World w(Ground{}, {box, rotated, pole, bush});
  // Box face at x = 9 from the origin at z = 0.5: 9 m. Over the top (z = 1.5): the ground.
  CHECK(cast_dir(w, 0, 0, 0.5, 1, 0, 0, rng) == Approx(9.0).margin(1e-12));
  // The 45°-rotated box at (10, 10): its corner faces −y at y = 10 − √2.
  CHECK(cast_dir(w, 10, 3, 0.5, 0, 1, 0, rng) == Approx(7.0 - std::sqrt(2.0)).margin(1e-9));
  // The pole's surface at distance √50 − 0.1 along the diagonal.
  CHECK(cast_dir(w, 0, 0, 1.0, 1, -1, 0, rng) == Approx(std::sqrt(50.0) - 0.1).margin(1e-9));
  // The ellipsoid (a unit sphere at z = 1 here): 5 m to its surface along −x.
  CHECK(cast_dir(w, 0, 0, 1.0, -1, 0, 0, rng) == Approx(5.0).margin(1e-9));
  // World::top sees the box and the sphere's crown, and ignores what is above clearance.
  CHECK(w.top(10.0, 0.0, 2.5) == Approx(1.0));
  CHECK(w.top(-6.0, 0.0, 2.5) == Approx(2.0));
  CHECK(w.top(-6.0, 0.0, 1.5) == Approx(1.5));  // clipped at the clearance
}

TEST_CASE("porous volumes stop a fraction 1 − exp(−λL) of rays", "[sim][world]") {
  Object hedge;
  hedge.cx = 5.0;
  hedge.sx = 1.0;  // 1 m thick along the ray
  hedge.sy = 10.0;
  hedge.z1 = 2.0;
  hedge.density = 1.2;
  const World w(Ground{}, {hedge});
  std::mt19937_64 rng(3);
  int hits = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double t = cast_dir(w, 0, 0, 1.0, 1, 0, 0, rng);
    hits += t > 0.0 && t < 5.5 + 1e-9 ? 1 : 0;
  }
  // Expected 1 − e^−1.2 = 0.6988; binomial σ = 0.0032 at n = 20000: 5σ = 0.016.
  CHECK(static_cast<double>(hits) / n == Approx(1.0 - std::exp(-1.2)).margin(0.016));
}

TEST_CASE("world files: every key checked, objects built", "[sim][world]") {
  World w;
  CHECK(parse_world("[ground]\nbase = 1.0\n[[object]]\nkind = \"pole\"\ncx = 1\ncy = 2\nsx = "
                    "0.1\nz1 = 2\n",
                    w)
            .empty());
  REQUIRE(w.objects().size() == 1);
  CHECK(w.objects()[0].shape == Shape::kCylinder);
  CHECK(w.ground(5, 5) == 1.0);
  CHECK(parse_world("[ground]\nbsae = 1.0\n", w).find("unknown key 'bsae'") != std::string::npos);
  CHECK(parse_world("[[object]]\nkind = \"dragon\"\ncx=1\ncy=1\nsx=1\nz1=1\n", w)
            .find("not a known object") != std::string::npos);
  CHECK(
      parse_world("[[object]]\nkind = \"box\"\ncx=1\ncy=1\nsx=1\nz1=-1\n", w).find("z1 above z0") !=
      std::string::npos);
  CHECK(parse_world("[ground\n", w).find("syntax error") != std::string::npos);
  for (const char* f : {"urban.toml", "vegetated.toml", "paper.toml", "ramp.toml"}) {
    INFO(f);
    CHECK(load_world(std::string(TERRASTAT_WORLDS_DIR) + "/" + f, w).empty());
  }
}

TEST_CASE("sensor models have their real beam geometry", "[sim][world]") {
  const SensorModel a = SensorModel::hdl64e();
  REQUIRE(a.elevations_rad.size() == 64);
  CHECK(a.elevations_rad.front() == Approx(2.0 * kDeg));
  CHECK(a.elevations_rad.back() == Approx(-24.33 * kDeg).margin(1e-6));
  CHECK(a.mount_height_m == 1.73);
  CHECK(SensorModel::vlp16().elevations_rad.size() == 16);
  CHECK(SensorModel::hdl32e().elevations_rad.front() == Approx(-30.67 * kDeg));
  const SensorModel s = SensorModel::sick_pair(12.0, 20.0);
  CHECK(s.kind == SensorModel::Kind::kLine);
  CHECK(s.elevations_rad[1] == Approx(-20.0 * kDeg));
  InsErrorModel ins;
  ins.kind = InsErrorModel::Kind::kUniform;
  ins.a_rad = 1.0;
  CHECK(ins.reported() == Approx(1.0 / std::sqrt(12.0)));
  ins.reported_sigma_rad = 0.5;  // what the INS says may differ from the truth
  CHECK(ins.reported() == 0.5);
}
