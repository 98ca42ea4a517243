// Level-ice sheet generator: regular or random packings of spheres, optionally with size
// dispersion and position jitter, edge conditions, and hydrostatic placement.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "icedem/core/particles.hpp"
#include "icedem/models/water.hpp"

namespace icedem {

// random: a dense isotropic random monolayer (generate/random_sheet.hpp), the same in each layer
enum class Packing : std::uint8_t { square, hexagonal, random };

// "square", "hexagonal" or "random" (the scenario's words)
inline const char* packing_name(Packing p) {
  return p == Packing::square ? "square" : p == Packing::hexagonal ? "hexagonal" : "random";
}

struct SheetSpec {
  double length = 1.0;      // extent in x [m]
  double width = 1.0;       // extent in y [m]
  double thickness = 0.0;   // ice thickness h [m]; round(h / D) layers (at least one)
  double diameter = 0.032;  // particle diameter D [m]
  double density = 920.0;   // [kg/m^3]
  Packing packing = Packing::square;
  Vec3 origin;  // centre of the first particle [m]
  // Each radius is D/2 (1 + size_dispersion u), u uniform in [-1, 1], in [0, 0.5) [-].
  double size_dispersion = 0.0;
  // Each centre moves in x and y by position_jitter D u, u uniform in [-1, 1], in [0, 0.25) [-].
  double position_jitter = 0.0;
  std::uint64_t seed = 1;  // of the dispersion and jitter, and of the random packing
};

struct SheetInfo {
  std::uint32_t first = 0, count = 0;     // particle index range
  int columns = 0, rows = 0, layers = 0;  // columns and rows are 0 for random packing
  // bounds of the lattice sites (before jitter) [m]; for random packing the sheet's rectangle
  // shrunk by D/2 on each side (the sheet covers [lo - D/2, hi + D/2] in x and y for all packings)
  Vec3 lo, hi;
  Packing packing = Packing::square;
  std::uint32_t per_layer = 0;  // particles in each layer; layer k is [first + k per_layer, ...)
  double area_fraction = 0.0;   // disc area of one layer / the sheet's rectangle [-]
  // per particle (index - first): the area of its power (Laguerre) cell in its layer's plane,
  // clipped to the sheet's rectangle; each layer's areas sum to the rectangle's area [m^2]
  std::vector<double> cell_area;
  // the edges of the regular (weighted Delaunay) triangulation of each layer, particle indices
  // i < j sorted by (i, j) (the candidates of random packing's in-layer bonds)
  std::vector<std::uint32_t> plane_i, plane_j;
};

// Adds the sheet's particles to ps: columns along x at spacing D, rows along y at spacing D
// (square) or D sqrt(3)/2 with every other row shifted by D/2 (hexagonal), or the random pattern
// of random_layer filling [origin - D/2, origin - D/2 + (length, width)]; layers stacked at D.
// Throws std::invalid_argument for a non-positive size or an out-of-range dispersion or jitter,
// and for random packing a sheet shorter or narrower than 2 D (too small to triangulate).
SheetInfo make_sheet(const SheetSpec& spec, ParticleStore& ps);

enum class Edge : std::uint8_t { x_min, x_max, y_min, y_max };
enum class EdgeCondition : std::uint8_t {
  free,    // no constraint
  roller,  // held normal to the edge (x for the x edges, y for the y edges), free along it and up
  held,    // all translation held
};

// Applies the condition to the particles of the sheet's outermost lattice line on that edge
// (those whose site lies within D/2 of the edge line lo or hi: for random packing, those whose
// centre lies within D of the rectangle's edge); returns how many were constrained.
std::size_t apply_edge(ParticleStore& ps, const SheetInfo& info, double diameter, Edge edge,
                       EdgeCondition condition);

// Moves the particles [first, first + count) vertically, together, to hydrostatic equilibrium in
// the still water of `water` (weight = buoyancy of all submerged caps); returns the shift [m].
// For one layer this places every particle at its floating draft.
double float_sheet(ParticleStore& ps, std::uint32_t first, std::uint32_t count,
                   const WaterLaw& water);

}  // namespace icedem
