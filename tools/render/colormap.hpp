#pragma once
// Perceptually ordered colour maps for scalar fields.
#include "tools/render/image.hpp"

namespace terrastat::render {

// Viridis-like (dark blue -> green -> yellow), t in [0, 1] (clamped).
Rgb viridis(double t);
// Black-body-like (black -> red -> yellow -> white), for costs and probabilities.
Rgb inferno(double t);

}  // namespace terrastat::render
