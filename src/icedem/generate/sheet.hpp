// Level-ice sheet generator: regular or random packings of spheres, optionally with size
// dispersion and position jitter, edge conditions, and hydrostatic placement.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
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

// What a particle of the sheet weighs and how the water carries it.
enum class MassModel : std::uint8_t {
  sphere,  // a solid sphere of the ice's density: the sheet is lighter than the ice
  solid,   // the prism of its cell and the layer thickness: the sheet weighs and floats as ice
};

// The number of particle layers through ice of thickness h made of spheres of diameter D: the
// nearest whole number to h / D, and at least one (the one rule for the generator, the scenario's
// checks and the model builder). A ratio beyond int's range gives its largest value, which the
// scenario's particle-count check refuses.
inline int sheet_layers(double thickness, double diameter) {
  const double n = std::round(thickness / diameter);
  if (!(n < static_cast<double>(std::numeric_limits<int>::max()))) {
    return std::numeric_limits<int>::max();
  }
  return std::max(1, static_cast<int>(n));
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
  MassModel mass_model = MassModel::sphere;
};

struct SheetInfo {
  std::uint32_t first = 0, count = 0;     // particle index range
  int columns = 0, rows = 0, layers = 0;  // columns and rows are 0 for random packing
  // bounds of the lattice sites (before jitter) [m]; for random packing the sheet's rectangle
  // shrunk by D/2 on each side (the sheet covers [lo - D/2, hi + D/2] in x and y for all packings)
  Vec3 lo, hi;
  double layer_thickness = 0.0;  // t_l = D, the modelled thickness / layers [m]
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

// The rectangle the sheet's cells tile, x and y extents [m]: a lattice's columns x D and rows x
// their pitch (D, or D sqrt(3)/2 hexagonal); a random sheet's rectangle (lo and hi are it shrunk
// by D/2).
inline std::pair<double, double> sheet_extent(const SheetInfo& sheet, double diameter) {
  if (sheet.packing == Packing::random) {
    return {sheet.hi.x - sheet.lo.x + diameter, sheet.hi.y - sheet.lo.y + diameter};
  }
  const double pitch =
      sheet.packing == Packing::hexagonal ? diameter * std::sqrt(3.0) / 2.0 : diameter;
  return {sheet.columns * diameter, sheet.rows * pitch};
}

// Adds the sheet's particles to ps: columns along x at spacing D, rows along y at spacing D
// (square) or D sqrt(3)/2 with every other row shifted by D/2 (hexagonal), or the random pattern
// of random_layer filling [origin - D/2, origin - D/2 + (length, width)]; layers stacked at D.
// Each particle's cell area (ParticleStore::cell_area, used by the solid mass model) is its share
// of the sheet's rectangle: for the lattices along its row from midway to the previous particle
// to midway to the next, the first and the last reaching the rectangle's edge, times the row
// pitch (D x D for square packing, D x D sqrt(3)/2 inside a hexagonal sheet, 1.5 D x D sqrt(3)/2
// at the ends of its shifted rows); for random packing its power cell (SheetInfo::cell_area). The
// cells tile the rectangle. With MassModel::solid each particle then gets the mass of its cell's
// prism (see set_solid_masses). Throws std::invalid_argument for a non-positive size or an
// out-of-range dispersion or jitter, and for random packing a sheet shorter or narrower than 2 D
// (too small to triangulate).
SheetInfo make_sheet(const SheetSpec& spec, ParticleStore& ps);

// The solid-ice mass model for the particles [first, first + count): each weighs rho x its cell
// area x t_l, with the moment of inertia of a prism of a square plan of that area and height t_l,
// m (A + t_l^2) / 12 (exact for the square lattice's cube; within 7 % of the principal moments of
// the hexagonal cell). Throws std::invalid_argument for a particle without a cell area.
void set_solid_masses(ParticleStore& ps, std::uint32_t first, std::uint32_t count, double density,
                      double layer_thickness);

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
// the still water of `water` (weight = buoyancy of all submerged caps, or prisms when
// water.prism_height > 0); returns the shift [m]. For one layer this places every particle at its
// floating draft.
double float_sheet(ParticleStore& ps, std::uint32_t first, std::uint32_t count,
                   const WaterLaw& water);

}  // namespace icedem
