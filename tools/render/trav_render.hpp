#pragma once
// Traversability results to images (the lead wires these into `terrastat render`). One cell
// is px × px pixels, north up, the layer's window as it stands; unknown cells are kUnknown
// grey in every rendering, never the colour of free ground or of zero cost.
#include <span>

#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/rollover/rollover.hpp"
#include "tools/render/image.hpp"

namespace terrastat::render {

inline constexpr Rgb kFree{235, 235, 225};
inline constexpr Rgb kObstacle{200, 30, 30};
inline constexpr Rgb kLethal{0, 0, 0};

// Interpretation 1: free / obstacle / unknown at a confidence level.
Image render_trinary(const TravLayer& layer, double confidence, int px);
// Interpretation 2: P(O) on the inferno scale, with a colour bar (0 left, 1 right) below.
Image render_cost(const TravLayer& layer, int px);
// Interpretation 3: P(O) below p_max on the viridis scale (0 dark blue), lethal cells black.
Image render_hybrid(const TravLayer& layer, double p_max, int px);
// The global map's fused P(O), cropped to its known cells (plus a margin), same scale and
// bar as render_cost.
Image render_global_cost(const GlobalTravMap& map, int px);

// Marks each pose of a path on an image of `layer` (same px): a dot coloured green ->
// yellow -> red with P(roll), magenta where the pose is not kOk (unknown, not safe).
void draw_rollover(Image& image, const TravLayer& layer, int px, std::span<const PathPose> poses,
                   std::span<const RollResult> results);

}  // namespace terrastat::render
