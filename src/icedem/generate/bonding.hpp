// Bonds every pair of particles whose gap is within a tolerance.
#pragma once

#include <cstddef>

#include "icedem/core/bonds.hpp"
#include "icedem/core/particles.hpp"
#include "icedem/generate/sheet.hpp"

namespace icedem {

// The contact offset of a bond made now between particles i and j (BondStore::contact_offset):
// their overlap where it exceeds gap_tolerance [m] and 1e-9 (Ri + Rj), else 0 (touching spheres
// overlap by round-off).
double installation_overlap(const ParticleStore& ps, std::uint32_t i, std::uint32_t j,
                            double gap_tolerance);

// Bonds each pair whose surface gap is below gap_tolerance [m] (touching pairs have gap 0),
// with disc radius Rb = radius_multiplier * min(Ri, Rj) and the pair's installation overlap as its
// contact offset. Returns the number of bonds added.
std::size_t bond_touching_pairs(const ParticleStore& ps, BondStore& bonds, double gap_tolerance,
                                double radius_multiplier = 1.0);

// Bonds a sheet: the lattices (and a ParticleStore holding more than the sheet) as
// bond_touching_pairs; random packing: the edges of each layer's regular triangulation whose gap
// is below gap_tolerance, and between layers the pairs of the neighbour list whose gap is below
// it (the vertical neighbours), all in (i, j) order. Returns the number of bonds added.
std::size_t bond_sheet(const ParticleStore& ps, const SheetInfo& sheet, BondStore& bonds,
                       double gap_tolerance, double radius_multiplier = 1.0);

struct SheetStats {
  std::size_t bonds = 0;        // all bonds between the sheet's particles
  std::size_t layer_bonds = 0;  // bonds within a layer
  double area_fraction = 0.0;   // disc area of a layer / the sheet's rectangle [-]
  double coordination = 0.0;    // 2 x bonds within a layer / particles: in-plane bonds per particle
};

// The packing's figures: bonds of bonds.i/j both in the sheet.
SheetStats sheet_stats(const SheetInfo& sheet, const BondStore& bonds);

}  // namespace icedem
