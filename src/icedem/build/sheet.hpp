// Level-ice sheet generator: regular packings of equal spheres.
#pragma once

#include <cstdint>
#include <string>

#include "icedem/core/particles.hpp"

namespace icedem {

enum class Packing : std::uint8_t { square, hexagonal };

struct SheetSpec {
  double length = 1.0;      // extent in x [m]
  double width = 1.0;       // extent in y [m]
  double thickness = 0.0;   // ice thickness h [m]; round(h / D) layers (at least one)
  double diameter = 0.032;  // particle diameter D [m]
  double density = 920.0;   // [kg/m^3]
  Packing packing = Packing::square;
  Vec3 origin;  // centre of the first particle [m]
};

struct SheetInfo {
  std::uint32_t first = 0, count = 0;  // particle index range
  int columns = 0, rows = 0, layers = 0;
};

// Adds the sheet's particles to ps: columns along x at spacing D, rows along y at spacing D
// (square) or D sqrt(3)/2 with every other row shifted by D/2 (hexagonal), layers stacked at D.
SheetInfo make_sheet(const SheetSpec& spec, ParticleStore& ps);

}  // namespace icedem
