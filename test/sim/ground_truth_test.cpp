// Ground truth per cell against hand-made worlds, and the true roll of a pose.
#include <catch2/catch.hpp>
#include <cmath>

#include "tools/sim/ground_truth.hpp"

using namespace terrastat::sim;

TEST_CASE("ground truth by the step definition on hand-made worlds", "[sim][truth]") {
  Object box;  // 0.5 m box over [2, 4) × [2, 4)
  box.cx = 3.0;
  box.cy = 3.0;
  box.sx = 2.0;
  box.sy = 2.0;
  box.z1 = 0.5;
  Object kerb;  // 0.2 m: below Δz_max
  kerb.cx = 10.0;
  kerb.cy = 3.0;
  kerb.sx = 0.3;
  kerb.sy = 4.0;
  kerb.z1 = 0.2;
  Object canopy;  // a canopy 3 m up: not in the vehicle's way
  canopy.shape = Shape::kEllipsoid;
  canopy.cx = 20.0;
  canopy.cy = 3.0;
  canopy.sx = 2.0;
  canopy.sy = 2.0;
  canopy.z0 = 3.0;
  canopy.z1 = 5.0;
  Ground g;
  g.ditches.push_back(Ditch{30.0, 2.0, 31.0, 4.0, 0.6});
  g.ramps.push_back(Ramp{40.0, 0.0, 50.0, 6.0, 0.0, 0.3});  // cross slope 0.3
  const World w(g, {box, kerb, canopy});
  const TruthParams p;
  CHECK(truth_cell(w, 2.8, 2.8, 0.4, p).obstacle);  // inside the box
  CHECK(truth_cell(w, 2.0, 2.0, 0.4, p).obstacle);  // its corner cell
  // The cell west of the box ends where the box begins: its samples are all ground.
  CHECK_FALSE(truth_cell(w, 1.6, 2.8, 0.4, p).obstacle);
  // A cell straddling the edge by 0.1 m is an obstacle (its samples reach the top).
  CHECK(truth_cell(w, 1.7, 2.8, 0.4, p).obstacle);
  CHECK_FALSE(truth_cell(w, 9.8, 2.8, 0.4, p).obstacle);  // 0.2 m kerb
  CHECK(truth_cell(w, 9.8, 2.8, 0.4, p).relief_m == Approx(0.2));
  CHECK_FALSE(truth_cell(w, 19.8, 2.8, 0.4, p).obstacle);  // under the canopy
  CHECK(truth_cell(w, 30.4, 2.8, 0.4, p).obstacle);        // in the ditch
  CHECK_FALSE(truth_cell(w, 44.0, 2.0, 0.4, p).obstacle);  // on the ramp: 0.12 m over a cell
  CHECK(truth_cell(w, 44.0, 2.0, 0.4, p).slope_rad == Approx(std::atan(0.3)).margin(1e-9));
  // Negative control: Δz_max below the kerb makes it an obstacle.
  TruthParams low = p;
  low.dz_max_m = 0.15;
  CHECK(truth_cell(w, 9.8, 2.8, 0.4, low).obstacle);
}

TEST_CASE("true roll is the cross slope under the wheels", "[sim][truth]") {
  Ground g;
  g.ramps.push_back(Ramp{0.0, -10.0, 40.0, 10.0, 0.1, 0.3});
  const World w(g, {});
  const terrastat::VehicleFootprint v;
  // Heading east: left is +y, which rises 0.3 per metre: roll = atan(0.3), left up.
  CHECK(true_roll(w, {20.0, 0.0, 0.0}, v) == Approx(std::atan(0.3)).margin(1e-9));
  // Heading west: left is −y: roll = −atan(0.3).
  CHECK(true_roll(w, {20.0, 0.0, 3.14159265358979323846}, v) ==
        Approx(-std::atan(0.3)).margin(1e-9));
}
