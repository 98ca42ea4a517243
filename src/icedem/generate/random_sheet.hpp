// A dense, isotropic random monolayer of discs in a rectangle (the in-plane pattern of
// Packing::random).
#pragma once

#include <cstdint>

#include "icedem/generate/triangulation.hpp"

namespace icedem {

struct RandomLayerSpec {
  Rectangle rect;                // every disc lies inside it [m]
  double diameter = 0.032;       // mean particle diameter D [m]
  double size_dispersion = 0.0;  // radius D/2 (1 + s u), u uniform in [-1, 1], s in [0, 0.5)
  std::uint64_t seed = 1;
};

// The number of discs is the one that fills kRandomFill of the rectangle with the expected disc
// area; radii are drawn first, then centres uniformly, and the overlaps are relaxed away while
// the discs grow to their size (a collective rearrangement, Jodrey & Tory 1985), then gaps to
// near neighbours are closed (see docs/models.md). Deterministic: one thread, a portable
// generator. Throws std::invalid_argument for a rectangle narrower than 2 D either way.
PlanarDiscs random_layer(const RandomLayerSpec& spec);

// The area fraction the generator aims at (of the expected disc area).
inline constexpr double kRandomFill = 0.80;

}  // namespace icedem
