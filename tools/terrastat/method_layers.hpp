#pragma once
// The traversability methods side by side on one replay's final local terrain, for the
// comparison image (map_images.hpp, PREFIX-compare.png) and the per-method map files
// (write_method_maps): the configured probabilistic detector, the other one (fine_step or
// paper), GESTALT (core/trav/baselines/gestalt.hpp) on the same terrain map, and Stanley
// (stanley.hpp) from the replay's return store, which the map stage's accepted-return hook
// fed (tools/sim/replay.hpp StanleyReplayFeed): the returns the map took, no others.
//
// Tools only: allocates (a layer per method), not for a real-time path.
#include <string>
#include <vector>

#include "core/terrain/map_file.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "tools/sim/replay.hpp"

namespace terrastat::cli {

class Report;

struct MethodLayer {
  std::string name;   // file-name part: fine_step, paper, gestalt, stanley
  std::string title;  // what the image panel says it is
  TravLayer layer;
};

// Empty when the replay kept no final terrain; Stanley only when the replay ran it.
std::vector<MethodLayer> method_layers(const sim::ReplayResult& r, const TravConfig& trav);

// DIR/trav-<name>.tstat for each of method_layers(): a traversability map file (kind 2, as
// `terrastat export` and `render` read it) over the final local window, each known cell one
// visit through GlobalTravMap::absorb (τ = P(O), the visit's variance as the global map
// takes it), with the replay's geodetic origin. Written atomically; empty on success, else
// the reason.
std::string write_method_maps(const sim::ReplayResult& r, const TravConfig& trav,
                              const std::string& dir, Report* report);

}  // namespace terrastat::cli
