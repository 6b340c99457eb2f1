#pragma once
// Perceptually ordered colour maps for scalar fields, and the colour distance the renderers'
// tests use to show that special colours (unknown, lethal, free) stand apart from them.
#include "tools/render/image.hpp"

namespace terrastat::render {

using ColourMap = Rgb (*)(double);

// Viridis-like (dark blue -> green -> yellow), t in [0, 1] (clamped).
Rgb viridis(double t);
// Black-body-like (black -> red -> yellow -> white), for costs and probabilities.
Rgb inferno(double t);

// CIE 1976 colour difference ΔE*ab between two sRGB colours (D65 white, sRGB transfer
// curve): Euclidean distance in CIELAB, where about 2.3 is a just-noticeable difference.
double delta_e76(Rgb a, Rgb b);
// The smallest ΔE*ab between `c` and the colour map sampled at `samples` + 1 evenly spaced t.
double min_delta_e76(Rgb c, ColourMap cmap, int samples = 256);

}  // namespace terrastat::render
