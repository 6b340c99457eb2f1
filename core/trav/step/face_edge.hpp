#pragma once
// A fine cell whose returns above its ground all lie along its far edge: whose are they?
// (docs/traversability.md, "A face on a cell's edge"; docs/paper-departures.md, detector section.)
//
// A vertical face that stands on (or within range noise of) the line between two fine cells
// f and f' puts its returns on both sides of the line: range noise (and the pose's position
// error) scatters them by a few centimetres along the ray, so about half of them land in the
// cell in front of the face. The moments keep no position, so f then holds a face, which is
// what a cell with a face inside it holds too, and the one-sided step test calls f the higher
// end of a rise that belongs to f'. The terrain map keeps, per cell, which far edges (those a
// return's ray leaves the cell by) its returns lie within edge_zone_m of (PassStats,
// sliver_edges). f is a *sliver* along a far edge E when
//   - every return of f lies in the zone of E, with its ray heading across E: f holds nothing
//     but the returns along the line, on the near side of whatever stands there; or
//   - every return of f more than edge_ground_m above its lowest does, and f's returns away
//     from every far edge are ground within edge_ground_m of that lowest (the ground in front
//     of the face, which on drives another pose sees);
// and its returns are taken as f''s, the cell across E, when f' is no sliver itself (so two
// cells never take each other's returns, and a sibling sliver along the same face takes
// nothing) and
//   - f' holds the step itself: its top reaches f's bottom plus Δz_max (hi_f' ≥ lo_f + Δz_max);
//     or
//   - f' spans f's heights: hi_f' ≥ hi_f − t and lo_f' ≤ lo_f − t, t = 2√(v_f + v_f') (v the
//     variances of the two means: beyond the noise of their difference). Then every rise f
//     makes with a lower cell, f' makes too, so no rise is lost by moving it across E; and f'
//     reaching below f says it holds the face f's returns came off, not the same flat ground
//     (a ring crossing flat ground along f's far edge puts f in the zone too, and f' as high
//     as f; taken as slivers, such cells left their cells with no higher end, unknown). This
//     is the case of returns of an object's top that range noise moved in front of the line
//     its face stands on (a ray grazing the top's corner, shortened): f then holds nothing but
//     returns at the top's height along E, its bottom is that height, and the first test
//     cannot hold.
// f is then not a higher end of its cell's rises; it stays a lower end for every cell, and its
// returns and mean count as before. f' keeps its rise over f's bottom, so the obstacle is
// attributed to the cell beyond the line, never lost; an empty f' takes nothing. A face further
// than the zone inside f, or a cell that also holds high returns elsewhere (an object reaching
// into it, porous vegetation), is f's as before. Geometry only: no grid-aligned assumption, the
// sensor's side of each return comes from its own ray.
//
// Pure functions of the derived fine cells within one fine cell of the own block (inside the
// patch), so the incremental and the full update still agree bit for bit. No allocation.
#include <cstdint>

#include "core/terrain/ring_window.hpp"
#include "core/trav/step/fine_step.hpp"

namespace terrastat {

// Whether fine cell `f` (derived `d`, valid; d.far_edges from the map's PassStats) is a sliver
// of the face its neighbour across a far edge holds (above). `derived` is indexed by `fine`'s
// storage slots.
bool sliver_of_neighbour(const RingWindow& fine, const FineDerived* derived, CellIndex f,
                         const FineDerived& d, double dz_max) noexcept;

}  // namespace terrastat
