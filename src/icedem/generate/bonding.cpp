#include "icedem/generate/bonding.hpp"

#include <algorithm>

#include "icedem/neighbor/neighbor_list.hpp"

namespace icedem {

std::size_t bond_touching_pairs(const ParticleStore& ps, BondStore& bonds, double gap_tolerance,
                                double radius_multiplier) {
  NeighborList nl;
  nl.set_skin(gap_tolerance);
  nl.build(ps);
  const std::size_t before = bonds.size();
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = nl.pair_i[k], j = nl.pair_j[k];
    bonds.add(i, j, radius_multiplier * std::min(ps.r[i], ps.r[j]));
  }
  return bonds.size() - before;
}

}  // namespace icedem
