#pragma once
// Worlds as data files (TOML): tools/sim/worlds/*.toml. Every key is checked: unknown keys,
// wrong types and impossible values are refused with the key's path.
//
//   [ground]                      base, slope_x, slope_y, rough_amplitude, rough_wavelength,
//                                 rough_seed; arrays of tables berm, ramp, ditch:
//   [[ground.berm]]  x0 y0 x1 y1 height half_width
//   [[ground.ramp]]  x0 y0 x1 y1 grade cross
//   [[ground.ditch]] x0 y0 x1 y1 depth
//   [[object]]  kind = "box" | "kerb" | "wall" | "building" | "vehicle" | "sign" (boxes),
//               "pole" | "trunk" (vertical cylinders), "bush" | "canopy" (ellipsoids),
//               "hedge" (a porous box); cx cy [yaw_deg] sx sy [z0] z1 [density]
//               (a cylinder's radius is sx; an ellipsoid's semi-axes are sx, sy and half
//               its height z1 − z0; heights are above the ground under the centre).
#include <string>

#include "tools/sim/world.hpp"

namespace terrastat::sim {

// Empty on success, else the reason (with the key's path).
std::string load_world(const std::string& path, World& out);
std::string parse_world(const std::string& toml_text, World& out);

}  // namespace terrastat::sim
