#include "icedem/generate/bonding.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "icedem/neighbor/neighbor_list.hpp"

namespace icedem {

double installation_overlap(const ParticleStore& ps, std::uint32_t i, std::uint32_t j,
                            double gap_tolerance) {
  const double reach = ps.r[i] + ps.r[j], overlap = reach - norm(ps.x[j] - ps.x[i]);
  // below 1e-9 of the radii's sum (also with a tolerance of 0) it is round-off of touching spheres
  return overlap > std::max(gap_tolerance, 1e-9 * reach) ? overlap : 0.0;
}

std::size_t bond_touching_pairs(const ParticleStore& ps, BondStore& bonds, double gap_tolerance,
                                double radius_multiplier) {
  NeighborList nl;
  nl.set_skin(gap_tolerance);
  nl.build(ps);
  const std::size_t before = bonds.size();
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = nl.pair_i[k], j = nl.pair_j[k];
    bonds.add(i, j, radius_multiplier * std::min(ps.r[i], ps.r[j]),
              installation_overlap(ps, i, j, gap_tolerance));
  }
  return bonds.size() - before;
}

std::size_t bond_sheet(const ParticleStore& ps, const SheetInfo& sheet, BondStore& bonds,
                       double gap_tolerance, double radius_multiplier) {
  if (sheet.packing != Packing::random || ps.size() != sheet.count) {
    return bond_touching_pairs(ps, bonds, gap_tolerance, radius_multiplier);
  }
  const auto gap = [&](std::uint32_t i, std::uint32_t j) {
    return norm(ps.x[j] - ps.x[i]) - ps.r[i] - ps.r[j];
  };
  const auto layer = [&](std::uint32_t p) { return (p - sheet.first) / sheet.per_layer; };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t e = 0; e < sheet.plane_i.size(); ++e) {
    if (gap(sheet.plane_i[e], sheet.plane_j[e]) <= gap_tolerance) {
      pairs.emplace_back(sheet.plane_i[e], sheet.plane_j[e]);
    }
  }
  if (sheet.layers > 1) {
    // Each particle is bonded to the one straight above it (the layers repeat one pattern),
    // touching or not: with a size dispersion a column's spheres of radius r leave a gap D - 2 r,
    // and bonding by gap alone would tie the layers together only through the spheres larger than
    // D/2. Those larger ones overlap by 2 r - D: the bond's contact offset keeps their contact
    // spring from pushing the layers apart.
    for (std::uint32_t k = 0; k + sheet.per_layer < sheet.count; ++k) {
      pairs.emplace_back(sheet.first + k, sheet.first + k + sheet.per_layer);
    }
    // and any other pair of neighbouring layers that touches within the tolerance
    NeighborList nl;
    nl.set_skin(gap_tolerance);
    nl.build(ps);
    for (std::size_t k = 0; k < nl.size(); ++k) {
      if (layer(nl.pair_i[k]) != layer(nl.pair_j[k]))
        pairs.emplace_back(nl.pair_i[k], nl.pair_j[k]);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  const std::size_t before = bonds.size();
  for (const auto& [i, j] : pairs) {
    bonds.add(i, j, radius_multiplier * std::min(ps.r[i], ps.r[j]),
              installation_overlap(ps, i, j, gap_tolerance));
  }
  return bonds.size() - before;
}

SheetStats sheet_stats(const SheetInfo& sheet, const BondStore& bonds) {
  SheetStats s;
  s.area_fraction = sheet.area_fraction;
  const std::uint32_t end = sheet.first + sheet.count;
  const std::uint32_t per = std::max<std::uint32_t>(1, sheet.per_layer);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
    if (i < sheet.first || j < sheet.first || i >= end || j >= end) continue;
    ++s.bonds;
    if ((i - sheet.first) / per == (j - sheet.first) / per) ++s.layer_bonds;
  }
  s.coordination = sheet.count > 0 ? 2.0 * static_cast<double>(s.layer_bonds) / sheet.count : 0.0;
  return s;
}

}  // namespace icedem
