#include "icedem/generate/sheet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "icedem/generate/random_sheet.hpp"
#include "icedem/generate/triangulation.hpp"
#include "icedem/math/uniform.hpp"

namespace icedem {

namespace {
// The power cells and triangulation edges of each layer (all layers have one pattern in x, y
// for random packing; the lattices' layers are triangulated one by one) and the area fraction.
void describe_layers(const ParticleStore& ps, SheetInfo& info, double d) {
  const Rectangle rect{info.lo.x - 0.5 * d, info.lo.y - 0.5 * d, info.hi.x + 0.5 * d,
                       info.hi.y + 0.5 * d};
  info.cell_area.assign(info.count, 0.0);
  double disc_area = 0.0;
  for (int l = 0; l < info.layers; ++l) {
    const std::uint32_t first = info.first + static_cast<std::uint32_t>(l) * info.per_layer;
    PlanarDiscs discs;
    for (std::uint32_t p = first; p < first + info.per_layer; ++p) {
      discs.x.push_back(ps.x[p].x);
      discs.y.push_back(ps.x[p].y);
      discs.r.push_back(ps.r[p]);
      if (l == 0) disc_area += std::numbers::pi * ps.r[p] * ps.r[p];
    }
    const PowerDiagram pd = power_diagram(discs, rect);
    for (std::uint32_t k = 0; k < info.per_layer; ++k) {
      info.cell_area[first - info.first + k] = pd.cell_area[k];
    }
    for (std::size_t e = 0; e < pd.edge_i.size(); ++e) {
      info.plane_i.push_back(first + pd.edge_i[e]);
      info.plane_j.push_back(first + pd.edge_j[e]);
    }
  }
  info.area_fraction = disc_area / rect.area();
}

SheetInfo make_random_sheet(const SheetSpec& spec, ParticleStore& ps) {
  const double d = spec.diameter;
  RandomLayerSpec layer;
  layer.rect = {spec.origin.x - 0.5 * d, spec.origin.y - 0.5 * d,
                spec.origin.x - 0.5 * d + spec.length, spec.origin.y - 0.5 * d + spec.width};
  layer.diameter = d;
  layer.size_dispersion = spec.size_dispersion;
  layer.seed = spec.seed;
  const PlanarDiscs discs = random_layer(layer);  // throws for a sheet narrower than 2 D
  // The discs are stored in strips 4 D wide along x, each strip by y: neighbours then lie close
  // in memory, and the threads' shares of the particle range are compact regions of the sheet
  // (in the generator's order they were scattered over the whole sheet, so the threads shared
  // nearly every cache line of the particle arrays).
  std::vector<std::size_t> order(discs.x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  const auto strip = [&](std::size_t k) {
    return static_cast<long>(std::floor((discs.x[k] - layer.rect.x0) / (4.0 * d)));
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const long sa = strip(a), sb = strip(b);
    if (sa != sb) return sa < sb;
    if (discs.y[a] != discs.y[b]) return discs.y[a] < discs.y[b];
    return a < b;
  });
  SheetInfo info;
  info.packing = Packing::random;
  info.first = static_cast<std::uint32_t>(ps.size());
  info.layers = sheet_layers(spec.thickness, d);
  info.lo = spec.origin;
  info.hi = {layer.rect.x1 - 0.5 * d, layer.rect.y1 - 0.5 * d,
             spec.origin.z + (info.layers - 1) * d};
  info.per_layer = static_cast<std::uint32_t>(discs.x.size());
  std::mt19937_64 gen(spec.seed ^ 0x6a09e667f3bcc909ULL);  // the jitter's own stream
  for (int l = 0; l < info.layers; ++l) {
    for (const std::size_t k : order) {
      Vec3 p{discs.x[k], discs.y[k], spec.origin.z + l * d};
      if (spec.position_jitter > 0.0) {
        p.x += spec.position_jitter * d * uniform_pm1(gen);
        p.y += spec.position_jitter * d * uniform_pm1(gen);
      }
      ps.add(p, discs.r[k], spec.density);
    }
  }
  info.count = static_cast<std::uint32_t>(ps.size()) - info.first;
  return info;
}
}  // namespace

SheetInfo make_sheet(const SheetSpec& spec, ParticleStore& ps) {
  const double d = spec.diameter;
  if (!(d > 0.0) || !(spec.length >= d) || !(spec.width >= d) || !(spec.density > 0.0)) {
    throw std::invalid_argument("sheet needs D > 0, length and width >= D, density > 0");
  }
  if (!(spec.size_dispersion >= 0.0 && spec.size_dispersion < 0.5)) {
    throw std::invalid_argument("size dispersion must lie in [0, 0.5)");
  }
  if (!(spec.position_jitter >= 0.0 && spec.position_jitter < 0.25)) {
    throw std::invalid_argument("position jitter must lie in [0, 0.25)");
  }
  if (spec.packing == Packing::random) {
    SheetInfo info = make_random_sheet(spec, ps);
    info.layer_thickness = d;
    describe_layers(ps, info, d);
    // the power cells are the random sheet's cells
    for (std::uint32_t k = 0; k < info.count; ++k) ps.cell_area[info.first + k] = info.cell_area[k];
    if (spec.mass_model == MassModel::solid) {
      set_solid_masses(ps, info.first, info.count, spec.density, info.layer_thickness);
    }
    return info;
  }
  const bool hex = spec.packing == Packing::hexagonal;
  const double row_pitch = hex ? d * std::sqrt(3.0) / 2.0 : d;
  SheetInfo info;
  info.first = static_cast<std::uint32_t>(ps.size());
  info.columns = static_cast<int>(std::floor(spec.length / d + 1e-9));
  info.rows = 1 + static_cast<int>(std::floor((spec.width - d) / row_pitch + 1e-9));
  info.layers = sheet_layers(spec.thickness, d);
  info.lo = spec.origin;
  info.hi = spec.origin +
            Vec3{(info.columns - 1) * d, (info.rows - 1) * row_pitch, (info.layers - 1) * d};
  info.layer_thickness = d;
  // the sheet's rectangle along x, which each row's cells tile
  const double x_lo = info.lo.x - 0.5 * d, x_hi = info.hi.x + 0.5 * d;
  std::mt19937_64 gen(spec.seed);
  for (int l = 0; l < info.layers; ++l) {
    for (int r = 0; r < info.rows; ++r) {
      const bool shifted = hex && (r % 2 == 1);
      const int cols = shifted ? info.columns - 1 : info.columns;
      for (int c = 0; c < cols; ++c) {
        Vec3 p = spec.origin + Vec3{(c + (shifted ? 0.5 : 0.0)) * d, r * row_pitch, l * d};
        double radius = 0.5 * d;
        if (spec.size_dispersion > 0.0) radius *= 1.0 + spec.size_dispersion * uniform_pm1(gen);
        if (spec.position_jitter > 0.0) {
          p.x += spec.position_jitter * d * uniform_pm1(gen);
          p.y += spec.position_jitter * d * uniform_pm1(gen);
        }
        ps.add(p, radius, spec.density);
      }
    }
  }
  // each particle's cell, in a pass of its own: the positions above are computed exactly as
  // they always were (a product shared with them would change how a build with fused
  // multiply-add rounds them)
  for (std::uint32_t k = info.first, l = 0; l < static_cast<std::uint32_t>(info.layers); ++l) {
    for (int r = 0; r < info.rows; ++r) {
      const bool shifted = hex && (r % 2 == 1);
      const int cols = shifted ? info.columns - 1 : info.columns;
      for (int c = 0; c < cols; ++c, ++k) {
        const double site = spec.origin.x + (c + (shifted ? 0.5 : 0.0)) * d;
        const double left = c == 0 ? x_lo : site - 0.5 * d;
        const double right = c + 1 == cols ? x_hi : site + 0.5 * d;
        ps.cell_area[k] = (right - left) * row_pitch;
      }
    }
  }
  info.count = static_cast<std::uint32_t>(ps.size()) - info.first;
  info.packing = spec.packing;
  info.per_layer = info.count / static_cast<std::uint32_t>(info.layers);
  describe_layers(ps, info, d);
  if (spec.mass_model == MassModel::solid) {
    set_solid_masses(ps, info.first, info.count, spec.density, info.layer_thickness);
  }
  return info;
}

void set_solid_masses(ParticleStore& ps, std::uint32_t first, std::uint32_t count, double density,
                      double layer_thickness) {
  for (std::uint32_t p = first; p < first + count; ++p) {
    const double area = ps.cell_area[p];
    if (!(area > 0.0)) throw std::invalid_argument("the solid mass model needs each cell's area");
    const double mass = density * area * layer_thickness;
    ps.set_mass(p, mass, mass * (area + layer_thickness * layer_thickness) / 12.0);
  }
}

std::size_t apply_edge(ParticleStore& ps, const SheetInfo& info, double diameter, Edge edge,
                       EdgeCondition condition) {
  if (condition == EdgeCondition::free) return 0;
  const bool on_x = edge == Edge::x_min || edge == Edge::x_max;
  const std::uint8_t mask =
      condition == EdgeCondition::held ? dof::translation : (on_x ? dof::tx : dof::ty);
  std::size_t n = 0;
  for (std::uint32_t p = info.first; p < info.first + info.count; ++p) {
    // the lattice site, not the jittered position, decides which line a particle belongs to
    const Vec3& x = ps.x0[p];
    const double coord = on_x ? x.x : x.y;
    const double edge_coord = edge == Edge::x_min   ? info.lo.x
                              : edge == Edge::x_max ? info.hi.x
                              : edge == Edge::y_min ? info.lo.y
                                                    : info.hi.y;
    if (std::fabs(coord - edge_coord) < 0.5 * diameter) {
      ps.held[p] |= mask;
      ++n;
    }
  }
  return n;
}

double float_sheet(ParticleStore& ps, std::uint32_t first, std::uint32_t count,
                   const WaterLaw& water) {
  if (count == 0) return 0.0;
  double mass = 0.0, zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
  for (std::uint32_t p = first; p < first + count; ++p) {
    mass += ps.m[p];
    // half the height of what floats: the prism's or the sphere's
    const double half =
        water.prism_height > 0.0 && ps.cell_area[p] > 0.0 ? 0.5 * water.prism_height : ps.r[p];
    zlo = std::min(zlo, ps.x[p].z - half);
    zhi = std::max(zhi, ps.x[p].z + half);
  }
  if (!(water.density > 0.0)) throw std::invalid_argument("water density must be positive");
  // displaced mass after shifting everything by s; increases as s decreases
  auto displaced = [&](double s) {
    double v = 0.0;
    for (std::uint32_t p = first; p < first + count; ++p) {
      v += water.submerged_volume(ps.r[p], ps.cell_area[p], ps.x[p].z + s);
    }
    return water.density * v;
  };
  double hi = water.level - zlo, lo = water.level - zhi;  // fully dry ... fully submerged
  if (displaced(lo) < mass) {
    throw std::invalid_argument("the sheet is denser than the water: it cannot float");
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (displaced(mid) > mass ? lo : hi) = mid;
  }
  const double shift = 0.5 * (lo + hi);
  for (std::uint32_t p = first; p < first + count; ++p) {
    ps.x[p].z += shift;
    ps.x0[p].z += shift;
  }
  return shift;
}

}  // namespace icedem
