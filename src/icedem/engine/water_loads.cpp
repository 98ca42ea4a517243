// The water loads of the step (buoyancy, drag, the added masses) and each piece's share of the
// plate added mass: part of Simulation, beside simulation.cpp.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "icedem/core/parallel.hpp"
#include "icedem/engine/batch.hpp"
#include "icedem/engine/simulation.hpp"

namespace icedem {

using namespace simd;

void Simulation::apply_water_loads() {
  // two instances, so that the loop without the pieces' shares is the one it was before them
  // (bit for bit: the compiler's fused multiply-adds follow the expressions' shape)
  if (plate_share_.empty()) {
    water_loads<false>();
  } else {
    water_loads<true>();
  }
}

template <bool kShares>
void Simulation::water_loads() {
  ParticleStore& ps = particles;
  const std::size_t n = ps.size();
  const WaterLaw water = params_.water;
  const Vec3 g = params_.gravity;
  const bool prisms = water.prism_height > 0.0;  // the solid-ice mass model
  const std::size_t blocks = (n + kLanes - 1) / kLanes;
#pragma omp parallel for schedule(static) num_threads(team_) if (n >= parallel_min_items())
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t p0 = blk * kLanes, p1 = std::min(n, p0 + kLanes);
#if defined(__AVX512F__)
    // eight prisms at a time: the operations of the loop below, both branches taken and chosen
    if (prisms && p1 - p0 == kLanes) {
      const Batch area = Batch::load_unaligned(&ps.cell_area[p0]);
      if (xsimd::all(area > 0.0)) {
        const Batch depth = water.prism_immersion(load8(&ps.x[p0]).z);
        const auto dry = depth <= 0.0;
        const BasicWaterLoad<Batch> l = water.wet_prism_load(
            area, Batch::load_unaligned(&ps.r[p0]), depth, load8(&ps.v[p0]), load8(&ps.w[p0]), g);
        BVec f = load8(&ps.f[p0]) + select(dry, BVec{}, l.force);
        store8(&ps.torque[p0], load8(&ps.torque[p0]) + select(dry, BVec{}, l.moment));
        const Batch m = Batch::load_unaligned(&ps.m[p0]);
        const BVec weight = m * splat<Batch>(g);
        const Batch ma = water.added_mass * water.density * l.volume;
        // vertical only: the whole plate's on every prism, or each piece's share of it
        Batch mz;
        if constexpr (kShares) {
          mz = ma + water.plate_added_mass * Batch::load_unaligned(&plate_share_[p0]) *
                        water.density * l.volume;
        } else {
          mz = ma + water.plate_added_mass * water.density * l.volume;
        }
        const BVec total = f + weight;
        const Batch horizontal = m / (m + ma), vertical = m / (m + mz);
        const BVec shared =
            BVec{total.x * horizontal, total.y * horizontal, total.z * vertical} - weight;
        f = select((depth > 0.0) & (l.submerged > 0.0) & (mz > 0.0), shared, f);
        store8(&ps.f[p0], f);
        continue;
      }
    }
#endif
    for (std::size_t p = p0; p < p1; ++p) {
      const bool prism = prisms && ps.cell_area[p] > 0.0;
      const WaterLoad l =
          prism ? water.prism_load(ps.cell_area[p], ps.r[p], ps.x[p].z, ps.v[p], ps.w[p], g)
                : water.load(ps.r[p], ps.x[p].z, ps.v[p], ps.w[p], g);
      ps.f[p] += l.force;
      ps.torque[p] += l.moment;
      if (l.submerged <= 0.0) continue;
      // (m + m_a) a = F + m g, with F every load but gravity (this is the last one added);
      // the kick computes a = f / m + g, so f becomes (F + m g) m / (m + m_a) - m g
      const double m = ps.m[p];
      const Vec3 weight = m * g;
      if (prism) {
        const double ma = water.added_mass * water.density * l.volume;
        double mz;  // vertical only: the whole plate's, or each piece's share of it
        if constexpr (kShares) {
          mz = ma + water.plate_added_mass * plate_share_[p] * water.density * l.volume;
        } else {
          mz = ma + water.plate_added_mass * water.density * l.volume;
        }
        if (mz <= 0.0) continue;
        const Vec3 total = ps.f[p] + weight;
        const double horizontal = m / (m + ma), vertical = m / (m + mz);
        ps.f[p] = Vec3{total.x * horizontal, total.y * horizontal, total.z * vertical} - weight;
      } else if (water.added_mass > 0.0) {
        const double r = ps.r[p];
        const double ma = water.added_mass * water.density * l.submerged * 4.0 / 3.0 *
                          std::numbers::pi * r * r * r;
        ps.f[p] = (ps.f[p] + weight) * (m / (m + ma)) - weight;
      }
    }
  }
}

void Simulation::update_plate_shares() {
  const std::size_t n = particles.size();
  const WaterLaw& water = params_.water;
  plate_share_.clear();
  if (!(water.plate_added_mass > 0.0 && water.plate_piece_length > 0.0)) return;
  plate_share_.assign(n, 1.0);
  // the pieces: one sequential pass over the intact bonds (the same for any thread count), in
  // scratch kept between calls
  UnionFind& pieces = pieces_;
  pieces.reset(n);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (bonds.state[b] == BondState::intact) pieces.unite(bonds.i[b], bonds.j[b]);
  }
  std::vector<double>& cells = piece_cells_;  // each root's cell area
  cells.assign(n, 0.0);
  for (std::size_t p = 0; p < n; ++p)
    cells[pieces.find(static_cast<std::uint32_t>(p))] += particles.cell_area[p];
  for (std::size_t p = 0; p < n; ++p)
    plate_share_[p] = water.plate_share(cells[pieces.find(static_cast<std::uint32_t>(p))]);
}

}  // namespace icedem
