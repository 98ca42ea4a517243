// Bonds every pair of particles whose gap is within a tolerance.
#pragma once

#include <cstddef>

#include "icedem/core/bonds.hpp"
#include "icedem/core/particles.hpp"

namespace icedem {

// Bonds each pair whose surface gap is below gap_tolerance [m] (touching pairs have gap 0),
// with disc radius Rb = radius_multiplier * min(Ri, Rj). Returns the number of bonds added.
std::size_t bond_touching_pairs(const ParticleStore& ps, BondStore& bonds, double gap_tolerance,
                                double radius_multiplier = 1.0);

}  // namespace icedem
