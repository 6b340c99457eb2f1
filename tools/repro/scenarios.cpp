#include "tools/repro/scenarios.hpp"

namespace terrastat::repro {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}  // namespace

std::vector<Scenario> scoreboard_scenarios(bool quick) {
  sim::InsErrorModel ins;
  ins.kind = sim::InsErrorModel::Kind::kNormal;
  ins.a_rad = 0.3 * kDeg;  // a tactical-grade INS's attitude noise, reported truthfully
  ins.bias_walk_rad_per_sqrt_s = 0.02 * kDeg;
  ins.position_sigma_m = 0.02;
  sim::DrivePlan single;
  single.length_m = 0.0;
  single.revolutions = 1.0;
  sim::DrivePlan drive;
  drive.length_m = 8.0;
  drive.speed_mps = 4.0;
  std::vector<Scenario> s;
  std::uint64_t seed = 101;
  for (const char* world : {"urban", "vegetated"}) {
    for (const char* sensor : {"hdl64e", "vlp16", "hdl32e"}) {
      for (const bool acc : {false, true}) {
        // quick: the VLP-16 (cheap to cast) single and drive, and the HDL-64E single.
        if (quick &&
            (std::string(sensor) == "hdl32e" || (std::string(sensor) == "hdl64e" && acc))) {
          continue;
        }
        Scenario c;
        c.world = std::string(world) + ".toml";
        c.sensor = sensor;
        c.ins = ins;
        c.plan = acc ? drive : single;
        c.plan.seed = seed++;
        c.label = std::string(world) + " " + sensor + (acc ? " drive" : " single");
        s.push_back(c);
      }
    }
  }
  return s;
}

}  // namespace terrastat::repro
