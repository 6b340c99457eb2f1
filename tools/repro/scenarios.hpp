#pragma once
// The fixed scenarios of the scoreboard: world, sensor, INS error, drive, seed.
#include <string>
#include <vector>

#include "tools/sim/sensor_model.hpp"
#include "tools/sim/world_drive.hpp"

namespace terrastat::repro {

struct Scenario {
  std::string label;
  std::string world;   // file name in the worlds folder
  std::string sensor;  // SensorModel::by_name
  sim::InsErrorModel ins;
  sim::DrivePlan plan;
};

// single: the vehicle standing at the start for one revolution; else a 16 m drive.
std::vector<Scenario> scoreboard_scenarios(bool quick);

}  // namespace terrastat::repro
