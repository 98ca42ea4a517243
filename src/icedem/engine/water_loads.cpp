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

#if defined(__AVX512F__)
namespace {
// The water loads of eight prisms at a time: the operations of the particle loop's prism branch,
// both of its branches taken and chosen; f and torque are updated.
template <bool kShares>
[[gnu::always_inline]] inline void prism_lanes(const WaterLaw& water, const Vec3& g,
                                               const Batch& area, const Batch& r, const Batch& m,
                                               const Batch& share, const BVec& x, const BVec& v,
                                               const BVec& w, BVec& f, BVec& torque) {
  const Batch depth = water.prism_immersion(x.z);
  const auto dry = depth <= 0.0;
  const BasicWaterLoad<Batch> l = water.wet_prism_load(area, r, depth, v, w, g);
  f = f + select(dry, BVec{}, l.force);
  torque = torque + select(dry, BVec{}, l.moment);
  const BVec weight = m * splat<Batch>(g);
  const Batch ma = water.added_mass * water.density * l.volume;
  // vertical only: the whole plate's on every prism, or each piece's share of it
  Batch mz;
  if constexpr (kShares) {
    mz = ma + water.plate_added_mass * share * water.density * l.volume;
  } else {
    mz = ma + water.plate_added_mass * water.density * l.volume;
  }
  const BVec total = f + weight;
  const Batch horizontal = m / (m + ma), vertical = m / (m + mz);
  const BVec shared = BVec{total.x * horizontal, total.y * horizontal, total.z * vertical} - weight;
  f = select((depth > 0.0) & (l.submerged > 0.0) & (mz > 0.0), shared, f);
}
}  // namespace
#endif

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
    // which particles the loop below takes: in AVX-512 builds it leaves every prism to the
    // batches, so that a particle's arithmetic does not depend on its block's other particles
    // (the same bits whichever particles share its block, as in a rank's part of a decomposed
    // run, engine/decomposition.hpp)
    bool batched = false;
#if defined(__AVX512F__)
    if (prisms) {
      batched = true;
      if (p1 - p0 == kLanes && xsimd::all(Batch::load_unaligned(&ps.cell_area[p0]) > 0.0)) {
        BVec f = load8(&ps.f[p0]), torque = load8(&ps.torque[p0]);
        prism_lanes<kShares>(water, g, Batch::load_unaligned(&ps.cell_area[p0]),
                             Batch::load_unaligned(&ps.r[p0]), Batch::load_unaligned(&ps.m[p0]),
                             kShares ? Batch::load_unaligned(&plate_share_[p0]) : Batch(1.0),
                             load8(&ps.x[p0]), load8(&ps.v[p0]), load8(&ps.w[p0]), f, torque);
        store8(&ps.f[p0], f);
        store8(&ps.torque[p0], torque);
        continue;
      }
      // a last partial block, or one with particles that are not prisms: the lanes past the
      // block's end repeat its last particle (evaluated, never stored)
      alignas(64) Vec3 x[kLanes], v[kLanes], w[kLanes], f[kLanes], t[kLanes];
      alignas(64) double area[kLanes], r[kLanes], m[kLanes], share[kLanes];
      for (std::size_t l = 0; l < kLanes; ++l) {
        const std::size_t p = std::min(p0 + l, p1 - 1);
        x[l] = ps.x[p];
        v[l] = ps.v[p];
        w[l] = ps.w[p];
        f[l] = ps.f[p];
        t[l] = ps.torque[p];
        area[l] = ps.cell_area[p] > 0.0 ? ps.cell_area[p] : 1.0;
        r[l] = ps.r[p];
        m[l] = ps.m[p];
        share[l] = kShares ? plate_share_[p] : 1.0;
      }
      BVec bf = load8(f), bt = load8(t);
      prism_lanes<kShares>(water, g, Batch::load_aligned(area), Batch::load_aligned(r),
                           Batch::load_aligned(m), Batch::load_aligned(share), load8(x), load8(v),
                           load8(w), bf, bt);
      store8(f, bf);
      store8(t, bt);
      for (std::size_t p = p0; p < p1; ++p) {
        if (!(ps.cell_area[p] > 0.0)) continue;  // a sphere: the loop below
        ps.f[p] = f[p - p0];
        ps.torque[p] = t[p - p0];
      }
    }
#endif
    for (std::size_t p = p0; p < p1; ++p) {
      const bool prism = prisms && ps.cell_area[p] > 0.0;
      if (prism && batched) continue;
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
