#pragma once
// Traversability results to images. The render_* functions draw the map raster alone (one
// cell is px × px pixels, north up, the layer's window as it stands); the *_spec functions
// give the figure around it (figure.hpp: title, colour bar with ticks, legend, scale bar,
// north arrow). Unknown cells are kUnknown grey in every rendering, never the colour of free
// ground or of any cost; lethal is a saturated red that neither colour map reaches
// (test/render checks the colour distances).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/grid/trav_layer.hpp"
#include "core/trav/rollover/rollover.hpp"
#include "tools/render/figure.hpp"
#include "tools/render/image.hpp"
#include "tools/render/map_render.hpp"

namespace terrastat::render {

inline constexpr Rgb kFree{235, 235, 225};
inline constexpr Rgb kObstacle{200, 30, 30};
inline constexpr Rgb kLethal{255, 0, 0};
inline constexpr Rgb kRollUnknown{255, 0, 255};  // a path pose whose roll is not known

// Interpretation 1: free / obstacle / unknown at a confidence level.
Image render_trinary(const TravLayer& layer, double confidence, int px);
// Interpretation 2: P(O) on the inferno scale.
Image render_cost(const TravLayer& layer, int px);
// Interpretation 3: P(O) below p_max on the viridis scale (0 dark blue), lethal cells kLethal.
Image render_hybrid(const TravLayer& layer, double p_max, int px);
// The global map's fused P(O) on the inferno scale, over `crop` (cells from the grid's
// origin) or, without one, its known cells plus a margin of 4 cells.
Image render_global_cost(const GlobalTravMap& map, double px_per_cell,
                         const std::optional<Crop>& crop = std::nullopt);
Crop known_extent(const GlobalTravMap& map, int margin);

// The figures around those rasters. `m_per_px` is the raster's metres per pixel.
FigureSpec trinary_spec(std::vector<std::string> title, double confidence, double m_per_px,
                        bool with_path);
FigureSpec cost_spec(std::vector<std::string> title, double m_per_px);
FigureSpec hybrid_spec(std::vector<std::string> title, double p_max, double m_per_px);

// Marks each pose of a path on an image of `layer` (same px): a dot coloured green ->
// yellow -> red with P(roll), magenta where the pose is not kOk (unknown, not safe).
void draw_rollover(Image& image, const TravLayer& layer, int px, std::span<const PathPose> poses,
                   std::span<const RollResult> results);

}  // namespace terrastat::render
