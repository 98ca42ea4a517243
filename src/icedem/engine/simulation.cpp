#include "icedem/engine/simulation.hpp"

#include <omp.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "icedem/core/parallel.hpp"
#include "icedem/engine/batch.hpp"
#include "icedem/engine/timestep.hpp"
#include "icedem/math/fnv.hpp"

namespace icedem {

const char* StageTimes::name(int stage) {
  static constexpr std::array<const char*, count> names{
      "integration", "neighbors", "bonds", "contacts", "gather", "structures", "water"};
  return stage >= 0 && stage < count ? names[static_cast<std::size_t>(stage)] : "?";
}

double StageTimes::total() const {
  double t = 0.0;
  for (const double s : seconds) t += s;
  return t;
}

// Adds the time since its last lap to a stage (nothing when profiling is off).
class Simulation::StageClock {
 public:
  explicit StageClock(StageTimes* times) : times_(times) {
    if (times_ != nullptr) last_ = std::chrono::steady_clock::now();
  }
  void lap(StageTimes::Stage stage) {
    if (times_ == nullptr) return;
    const auto now = std::chrono::steady_clock::now();
    times_->seconds[stage] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  StageTimes* times_;
  std::chrono::steady_clock::time_point last_;
};

Simulation::Simulation(SimulationParams params) : params_(params) { use_threads(); }

void Simulation::use_threads() {
  // Every parallel loop asks for this simulation's team (num_threads): no process-wide OpenMP
  // setting is touched, so that simulations with different counts can run side by side.
  neighbors.set_threads(params_.threads);
  team_ = team_size(params_.threads);
  const auto n = static_cast<std::size_t>(team_);
  if (thread_breaks_.size() < n) {
    thread_breaks_.resize(n);
    for (auto& tb : thread_breaks_) tb.reserve(64);
  }
}

void Simulation::set_dt(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("time step must be positive");
  dt_ = dt;
}

std::size_t Simulation::add_structure(Structure s) {
  structures.push_back(std::move(s));
  return structures.size() - 1;
}

void Simulation::prepare() {
  const std::size_t n = particles.size();
  bonds.build_adjacency(n);
  // the stores grew by doubling while the model was built; nothing is added to them in a step
  particles.release_spare_capacity();
  bonds.release_spare_capacity();
  if (params_.skin <= 0.0) {
    double sum = 0.0;
    for (double r : particles.r) sum += 2.0 * r;
    params_.skin = n > 0 ? 0.1 * sum / static_cast<double>(n) : 1e-3;
  }
  neighbors.set_skin(params_.skin);
  contact_offsets_ = std::any_of(bonds.contact_offset.begin(), bonds.contact_offset.end(),
                                 [](double o) { return o != 0.0; });
  rebuild_neighbors();
  for (auto& s : structures) s.slots.assign(n * static_cast<std::size_t>(s.max_hits()), WallSlot{});
  block_sums_.assign(2 * ((n + reduction_block - 1) / reduction_block + 1), Vec3{});
  in_contact_as_i_.assign(n, 0);
  in_contact_as_j_.assign(n, 0);
  use_threads();
  update_plate_shares();
  if (dt_ <= 0.0) dt_ = auto_time_step(*this).dt;
  compute_loads(0.0);  // loads at the initial state, with no increment of the stored springs
  for (auto& s : structures) {
    if (!s.mount.active()) continue;
    s.base = s.position - s.mount.u;
    s.mount.start(s.force);
  }
  prepared_ = true;
}

void Simulation::step() {
  if (!prepared_) prepare();
  use_threads();
  StageClock clock(profile ? &stage_times : nullptr);
  // v(t + dt/2) = v + a dt/2; x(t + dt) = x + v(t + dt/2) dt
  moved2_ = kick_drift();
  move_structures();
  clock.lap(StageTimes::integration);
  time_ += dt_;
  ++step_;
  if (neighbors.needs_rebuild(moved2_)) rebuild_neighbors();
  clock.lap(StageTimes::neighbors);
  // bonds first: a bond broken now is already a plain contact in this step
  compute_loads(dt_, &clock);
  kick();  // v(t + dt) = v(t + dt/2) + a(t + dt) dt/2; stops on a non-finite state
  kick_mounts();
  clock.lap(StageTimes::integration);
  if (profile) ++stage_times.steps;
}

void Simulation::move_structures() {
  for (auto& s : structures) {
    if (s.mount.active()) {  // the mount moves as prescribed, the structure on its springs
      s.mount.kick_drift(dt_);
      s.base += s.velocity * dt_;
      s.position = s.base + s.mount.u;
    } else {
      s.position += s.velocity * dt_;
    }
  }
}

void Simulation::kick_mounts() {
  for (auto& s : structures) {
    if (s.mount.active()) s.mount.kick(s.force, dt_);  // the ice's load drives its springs
  }
}

void Simulation::rebuild_neighbors() {
  // a non-finite position would make the list's cell grid unbounded: stop, naming the particle
  for (const Vec3& x : particles.x) {
    if (!is_finite(x)) report_non_finite();
  }
  neighbors.build(particles);
  BondStore& bs = bonds;
  NeighborList& nl = neighbors;
  const std::size_t nb = bs.size();
#pragma omp parallel for schedule(static) num_threads(team_) if (nb >= parallel_min_items())
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint32_t k = nl.find(bs.i[b], bs.j[b]);
    bs.pair[b] = k;
    if (k != NeighborList::no_pair && bs.state[b] == BondState::intact) nl.bonded[k] = 1;
  }
  assign_pair_offsets();
}

void Simulation::assign_pair_offsets() {
  if (!contact_offsets_) return;
  const BondStore& bs = bonds;
  pair_offset_.assign(neighbors.size(), 0.0);
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (bs.pair[b] != NeighborList::no_pair) pair_offset_[bs.pair[b]] = bs.contact_offset[b];
  }
}

void Simulation::compute_loads(double dt_increment, StageClock* clock) {
  const auto lap = [clock](StageTimes::Stage s) {
    if (clock != nullptr) clock->lap(s);
  };
  compute_bond_loads(dt_increment);
  lap(StageTimes::bonds);
  compute_contact_loads(dt_increment);
  lap(StageTimes::contacts);
  gather_pair_loads();
  lap(StageTimes::gather);
  compute_structure_loads(dt_increment);
  lap(StageTimes::structures);
  if (params_.water_enabled) apply_water_loads();
  lap(StageTimes::water);
}

namespace {
// Advances one held-aware velocity component set: held components keep their prescribed value.
inline void add_masked(Vec3& v, const Vec3& dv, std::uint8_t held, std::uint8_t bx) {
  if (!(held & bx)) v.x += dv.x;
  if (!(held & (bx << 1))) v.y += dv.y;
  if (!(held & (bx << 2))) v.z += dv.z;
}
}  // namespace

// Geometry and relative motion of a sphere pair at its contact point (the middle of the overlap,
// or of the gap for a bond), shared by the bond and the contact loop. T is double, or a SIMD batch
// of doubles (one pair per lane).
template <class T>
struct PairKinematics {
  BasicVec3<T> n;       // unit normal from i to j
  T overlap;            // r_i + r_j - distance [m] (negative: a gap)
  BasicVec3<T> ci, cj;  // contact point relative to the centres of i and j [m]
  BasicVec3<T> vrel;    // velocity of j's material point relative to i's there [m/s]
  T spin;               // rate of rigid rotation of the pair about n [rad/s]
};

template <class T>
inline PairKinematics<T> pair_kinematics(const BasicVec3<T>& d, const T& dist, const T& ri,
                                         const T& rj, const BasicVec3<T>& vi,
                                         const BasicVec3<T>& vj, const BasicVec3<T>& wi,
                                         const BasicVec3<T>& wj) {
  PairKinematics<T> k;
  k.n = d * (1.0 / dist);
  k.overlap = ri + rj - dist;
  k.ci = k.n * (ri - 0.5 * k.overlap);
  k.cj = k.ci - d;
  k.vrel = vj + cross(wj, k.cj) - vi - cross(wi, k.ci);
  k.spin = 0.5 * dot(wi + wj, k.n);
  return k;
}

inline PairKinematics<double> pair_kinematics(const ParticleStore& ps, std::uint32_t i,
                                              std::uint32_t j, const Vec3& d, double dist) {
  return pair_kinematics(d, dist, ps.r[i], ps.r[j], ps.v[i], ps.v[j], ps.w[i], ps.w[j]);
}

// Square root of the effective mass 1 / (1/m_i + 1/m_j) (for the dashpots) [kg^0.5].
template <class T>
inline T sqrt_reduced(const T& inv_a, const T& inv_b) {
  using std::sqrt;
  return 1.0 / sqrt(inv_a + inv_b);
}

using namespace simd;

// The half kicks and the drift go eight particles at a time through SIMD batches (AVX-512 builds;
// the same operations as the particle-by-particle loop, which takes the rest: a block with a
// rotation too large for the series, the last partial block, other builds). Blocks are the unit
// of work sharing, so every particle takes the same path for any thread count.
// The drift also takes the largest squared displacement since the last neighbour build (a maximum
// is exact in any order), which the neighbour list's rebuild test needs.
double Simulation::kick_drift() {
  ParticleStore& ps = particles;
  const std::size_t n = ps.size();
  const double h = 0.5 * dt_, dt = dt_;
  const Vec3 g = params_.gravity;
  const std::size_t blocks = (n + kLanes - 1) / kLanes;
  const std::vector<Vec3>& built = neighbors.positions_at_build();
  const bool tracked = built.size() == n;  // otherwise the list is rebuilt anyway
  double worst = tracked ? 0.0 : std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(max      \
                                                    : worst) \
    num_threads(team_) if (n >= parallel_min_items())
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t p0 = blk * kLanes, p1 = std::min(n, p0 + kLanes);
#if defined(__AVX512F__)
    if (p1 - p0 == kLanes) {
      BVec v = load8(&ps.v[p0]), w = load8(&ps.w[p0]);
      add_masked(v, (load8(&ps.f[p0]) * Batch::load_unaligned(&ps.inv_m[p0]) + splat<Batch>(g)) * h,
                 &ps.held[p0], dof::tx);
      add_masked(w, load8(&ps.torque[p0]) * (Batch::load_unaligned(&ps.inv_i[p0]) * h),
                 &ps.held[p0], dof::rx);
      const BVec phi = w * dt;
      if (xsimd::all(norm2(phi) < kSmallRotation2)) {
        store8(&ps.v[p0], v);
        store8(&ps.w[p0], w);
        BVec x = load8(&ps.x[p0]);
        x += v * dt;
        store8(&ps.x[p0], x);
        store8(&ps.q[p0], normalized(quat_from_small_rotation_vector(phi) * load8(&ps.q[p0])));
        if (tracked) {
          // a NaN lane counts as 0, as std::max(worst, NaN) leaves it out in the particle loop
          const Batch d2 = fused_norm2(x - load8(&built[p0]));
          worst = std::max(worst, _mm512_reduce_max_pd(xsimd::select(d2 == d2, d2, Batch(0.0))));
        }
        continue;
      }
    }
#endif
    for (std::size_t p = p0; p < p1; ++p) {
      add_masked(ps.v[p], (ps.f[p] * ps.inv_m[p] + g) * h, ps.held[p], dof::tx);
      add_masked(ps.w[p], ps.torque[p] * (ps.inv_i[p] * h), ps.held[p], dof::rx);
      ps.x[p] += ps.v[p] * dt;
#if defined(__AVX512F__)
      // a small rotation as the batches take it (the particle in every lane): its bits do not
      // depend on the particles beside it in its block, as a rank's part of a decomposed run needs
      const BVec phi = splat<Batch>(ps.w[p]) * dt;
      if (xsimd::all(norm2(phi) < kSmallRotation2)) {
        const Quat& q0 = ps.q[p];
        const BQuat q = normalized(quat_from_small_rotation_vector(phi) *
                                   BQuat{Batch(q0.w), Batch(q0.x), Batch(q0.y), Batch(q0.z)});
        ps.q[p] = {q.w.get(0), q.x.get(0), q.y.get(0), q.z.get(0)};
      } else {
        ps.q[p] = normalized(quat_from_rotation_vector(ps.w[p] * dt) * ps.q[p]);
      }
#else
      ps.q[p] = normalized(quat_from_rotation_vector(ps.w[p] * dt) * ps.q[p]);
#endif
      if (tracked) worst = std::max(worst, fused_norm2(ps.x[p] - built[p]));
    }
  }
  return worst;
}

void Simulation::kick() {
  ParticleStore& ps = particles;
  const std::size_t n = ps.size();
  const double h = 0.5 * dt_;
  const Vec3 g = params_.gravity;
  const std::size_t blocks = (n + kLanes - 1) / kLanes;
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(||     \
                                                    : bad) \
    num_threads(team_) if (n >= parallel_min_items())
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t p0 = blk * kLanes, p1 = std::min(n, p0 + kLanes);
#if defined(__AVX512F__)
    if (p1 - p0 == kLanes) {
      BVec v = load8(&ps.v[p0]), w = load8(&ps.w[p0]);
      add_masked(v, (load8(&ps.f[p0]) * Batch::load_unaligned(&ps.inv_m[p0]) + splat<Batch>(g)) * h,
                 &ps.held[p0], dof::tx);
      add_masked(w, load8(&ps.torque[p0]) * (Batch::load_unaligned(&ps.inv_i[p0]) * h),
                 &ps.held[p0], dof::rx);
      store8(&ps.v[p0], v);
      store8(&ps.w[p0], w);
      const BVec x = load8(&ps.x[p0]);
      const Batch sum = x.x + x.y + x.z + v.x + v.y + v.z + w.x + w.y + w.z;
      bad = bad || !xsimd::all(xsimd::isfinite(sum));
      continue;
    }
#endif
    for (std::size_t p = p0; p < p1; ++p) {
      add_masked(ps.v[p], (ps.f[p] * ps.inv_m[p] + g) * h, ps.held[p], dof::tx);
      add_masked(ps.w[p], ps.torque[p] * (ps.inv_i[p] * h), ps.held[p], dof::rx);
      // a sum is finite only if all its terms are
      const double sum = ps.x[p].x + ps.x[p].y + ps.x[p].z + ps.v[p].x + ps.v[p].y + ps.v[p].z +
                         ps.w[p].x + ps.w[p].y + ps.w[p].z;
      bad = bad || !std::isfinite(sum);
    }
  }
  if (bad) report_non_finite();
}

int Simulation::simd_lanes() { return static_cast<int>(kLanes); }

void Simulation::compute_bond_loads(double dt) {
  const ParticleStore& ps = particles;
  BondStore& bs = bonds;
  NeighborList& nl = neighbors;
  const ParallelBondLaw law = params_.bond;
  const LinearContactLaw contact = params_.contact;
  const bool damped = law.zeta > 0.0 || contact.zeta > 0.0;
  const std::size_t nb = bs.size();
  const std::size_t blocks = (nb + kLanes - 1) / kLanes;
  const double now = time_;
  const std::uint64_t step = step_;
  bool any_break = false;
#pragma omp parallel for schedule(static) reduction(||           \
                                                    : any_break) \
    num_threads(team_) if (nb >= parallel_min_items())
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t b0 = blk * kLanes, lanes = std::min(kLanes, nb - b0);
    // lanes past the last bond repeat it (evaluated, never stored)
    alignas(64) std::int64_t bi[kLanes], i1[kLanes], j1[kLanes], i3[kLanes], j3[kLanes],
        pair3[kLanes];
    bool live[kLanes], has_pair[kLanes];
    std::size_t n_live = 0, n_pair = 0, a_pair = 0;
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t b = b0 + std::min(l, lanes - 1);
      bi[l] = static_cast<std::int64_t>(b);
      i1[l] = bs.i[b];
      j1[l] = bs.j[b];
      i3[l] = 3 * i1[l];
      j3[l] = 3 * j1[l];
      live[l] = l < lanes && bs.state[b] == BondState::intact;
      has_pair[l] = live[l] && bs.pair[b] != NeighborList::no_pair;
      n_live += live[l] ? 1 : 0;
      if (has_pair[l]) {
        a_pair = bs.pair[b];
        ++n_pair;
      }
    }
    if (n_live == 0) continue;
    for (std::size_t l = 0; l < kLanes; ++l) {  // lanes without a pair read some lane's pair
      const std::size_t b = static_cast<std::size_t>(bi[l]);
      pair3[l] = 3 * static_cast<std::int64_t>(has_pair[l] ? bs.pair[b] : a_pair);
    }
    const Index bidx = Index::load_aligned(bi), iidx = Index::load_aligned(i1),
                jidx = Index::load_aligned(j1), iidx3 = Index::load_aligned(i3),
                jidx3 = Index::load_aligned(j3);
    const BVec xi = gather(ps.x, iidx3), xj = gather(ps.x, jidx3);
    const BVec wi = gather(ps.w, iidx3), wj = gather(ps.w, jidx3);
    const BVec d = xj - xi;
    const PairKinematics<Batch> k =
        pair_kinematics(d, norm(d), gather(ps.r, iidx), gather(ps.r, jidx), gather(ps.v, iidx3),
                        gather(ps.v, jidx3), wi, wj);
    const BVec dw = wj - wi;
    const Batch inv_mi = gather(ps.inv_m, iidx), inv_mj = gather(ps.inv_m, jidx);
    const Batch root_m = damped ? sqrt_reduced(inv_mi, inv_mj) : Batch(0.0);
    const Batch root_i =
        law.zeta > 0.0 ? sqrt_reduced(gather(ps.inv_i, iidx), gather(ps.inv_i, jidx)) : Batch(0.0);
    const bool full = lanes == kLanes;
    const Batch rb = block_of(bs.radius, b0, full, bidx);
    const Index bidx3 = 3 * bidx;
    BasicBondElasticState<Batch> s{
        block_of(bs.fn, b0, full, bidx), block_of(bs.fs, b0, full, bidx3),
        block_of(bs.mn, b0, full, bidx), block_of(bs.ms, b0, full, bidx3)};
    const BasicBondLoads<Batch> loads =
        law.update(k.n, k.vrel, dw, k.spin, rb, root_m, root_i, dt, s);
    // the cheap bounds of the failure check; a lane over them is checked exactly below
    const Batch factor = block_of(bs.strength, b0, full, bidx);
    const StressBounds<Batch> bound = ParallelBondLaw::stress_bounds(s, rb);
    const auto safe = bound.sigma < law.sigma_c * factor && bound.tau < law.tau_c * factor;
    BVec fj = loads.force_j;
    // the contact spring acting in parallel with the bond (PFC linear parallel-bond model)
    BVec xi_new{};
    const Index pidx3 = Index::load_aligned(pair3);
    if (n_pair > 0) {
      BVec xi_c = gather(nl.xi, pidx3);
      // the overlap beyond the one the bond was made at (an offset of 0 leaves it exact)
      const Batch overlap =
          contact_offsets_ ? k.overlap - block_of(bs.contact_offset, b0, full, bidx) : k.overlap;
      const auto touching = overlap > 0.0;
      if (xsimd::any(touching)) {
        const BVec fc = contact.force(k.n, overlap, k.vrel, k.spin, root_m, dt, xi_c);
        fj += select(touching, fc, BVec{});
        xi_new = select(touching, xi_c, BVec{});
      }
    }
    const BVec out_force_i = -fj, out_moment_j = loads.moment_j + cross(k.cj, fj),
               out_moment_i = -loads.moment_j - cross(k.ci, fj);
#if defined(__AVX512F__)
    if (full && n_live == kLanes && xsimd::all(safe)) {
      // the common block: eight intact bonds, none near failure
      s.fn.store_unaligned(&bs.fn[b0]);
      s.mn.store_unaligned(&bs.mn[b0]);
      store8(&bs.fs[b0], s.fs);
      store8(&bs.ms[b0], s.ms);
      store8(&bs.force_i[b0], out_force_i);
      store8(&bs.moment_j[b0], out_moment_j);
      store8(&bs.moment_i[b0], out_moment_i);
      if (n_pair > 0) {
        const LaneVecs xi_out(xi_new);
        for (std::size_t l = 0; l < kLanes; ++l) {
          if (has_pair[l]) nl.xi[bs.pair[b0 + l]] = xi_out[l];
        }
      }
      continue;
    }
#endif
    const LaneValues fn(s.fn), mn(s.mn), maybe_fails(xsimd::select(safe, Batch(0.0), Batch(1.0)));
    const LaneVecs fs(s.fs), ms(s.ms), force_i(out_force_i), moment_j(out_moment_j),
        moment_i(out_moment_i), xi_out(xi_new);
    for (std::size_t l = 0; l < lanes; ++l) {
      if (!live[l]) continue;
      const std::size_t b = b0 + l;
      BondStress st{};
      BreakMode mode{};
      if (maybe_fails[l] != 0.0 &&
          law.fails({fn[l], fs[l], mn[l], ms[l]}, bs.radius[b], st, mode, bs.strength[b])) {
        const std::uint32_t i = bs.i[b], j = bs.j[b];
        bs.state[b] = BondState::broken;
        bs.fn[b] = 0.0;
        bs.fs[b] = bs.ms[b] = Vec3{};
        bs.mn[b] = 0.0;
        bs.force_i[b] = bs.moment_i[b] = bs.moment_j[b] = Vec3{};
        if (bs.pair[b] != NeighborList::no_pair) nl.bonded[bs.pair[b]] = 0;  // now a plain contact
        const LaneVecs ci(k.ci);
        thread_breaks_[static_cast<std::size_t>(omp_get_thread_num())].push_back(
            {now, step, static_cast<std::uint32_t>(b), ps.id[i], ps.id[j], mode, ps.x[i] + ci[l],
             st.sigma, st.tau, st.sigma_bending});
        any_break = true;
        continue;
      }
      bs.fn[b] = fn[l];
      bs.fs[b] = fs[l];
      bs.mn[b] = mn[l];
      bs.ms[b] = ms[l];
      bs.force_i[b] = force_i[l];
      bs.moment_j[b] = moment_j[l];
      bs.moment_i[b] = moment_i[l];
      if (has_pair[l]) nl.xi[bs.pair[b]] = xi_out[l];
    }
  }
  if (any_break) {
    // thread-count independent order: by bond index
    const std::size_t first = breaks.size();
    for (auto& tb : thread_breaks_) {
      breaks.insert(breaks.end(), tb.begin(), tb.end());
      tb.clear();
    }
    std::sort(breaks.begin() + static_cast<std::ptrdiff_t>(first), breaks.end(),
              [](const BondBreak& a, const BondBreak& b) { return a.bond < b.bond; });
    if (!shares_from_outside_) update_plate_shares();  // before this step's water loads
  }
}

void Simulation::compute_contact_loads(double dt) {
  const ParticleStore& ps = particles;
  NeighborList& nl = neighbors;
  const LinearContactLaw law = params_.contact;
  const std::size_t np = nl.size();
  std::uint8_t* const as_i = in_contact_as_i_.data();
  std::uint8_t* const as_j = in_contact_as_j_.data();
  const double* const offsets = contact_offsets_ ? pair_offset_.data() : nullptr;
#pragma omp parallel for schedule(static) num_threads(team_) if (np >= parallel_min_items())
  for (std::size_t k = 0; k < np; ++k) {
    if (nl.bonded[k]) continue;  // evaluated with its bond
    const std::uint32_t i = nl.pair_i[k], j = nl.pair_j[k];
    const Vec3 d = ps.x[j] - ps.x[i];
    // a broken bond's pair touches when the overlap passes the one its bond was made at
    const double offset = offsets != nullptr ? offsets[k] : 0.0;
    const double reach = ps.r[i] + ps.r[j] - offset;
    const double dist2 = norm2(d);
    if (dist2 >= reach * reach) {
      // contact lost: its tangential history goes with it (also history kept for a pair that
      // separated on a rebuild step, or that its bond had until it broke)
      nl.touching[k] = 0;
      if (!(nl.xi[k] == Vec3{})) nl.xi[k] = Vec3{};
      continue;
    }
    const PairKinematics<double> pk = pair_kinematics(ps, i, j, d, std::sqrt(dist2));
    const double root_m = law.zeta > 0.0 ? sqrt_reduced(ps.inv_m[i], ps.inv_m[j]) : 0.0;
    const Vec3 fj = law.force(pk.n, pk.overlap - offset, pk.vrel, pk.spin, root_m, dt, nl.xi[k]);
    nl.touching[k] = 1;
    // a particle's pairs can straddle two threads' shares: relaxed atomic stores (plain stores
    // on x86) of the same value
    std::atomic_ref<std::uint8_t>(as_i[i]).store(1, std::memory_order_relaxed);
    std::atomic_ref<std::uint8_t>(as_j[j]).store(1, std::memory_order_relaxed);
    nl.force_i[k] = -fj;
    nl.moment_i[k] = -cross(pk.ci, fj);
    nl.moment_j[k] = cross(pk.cj, fj);
  }
}

void Simulation::gather_pair_loads() {
  ParticleStore& ps = particles;
  const BondStore& bs = bonds;
  const NeighborList& nl = neighbors;
  const std::size_t n = ps.size();
  const Vec3* fa = applied_force.size() == n ? applied_force.data() : nullptr;
  const Vec3* ta = applied_torque.size() == n ? applied_torque.data() : nullptr;
  // which end of its bond a particle is decides the force's sign and the moment read; taken from
  // these tables rather than by a branch, which the mixed adjacency lists mispredict. f + (-1 x)
  // is f - x exactly, so the sums are those of the branch.
  const Vec3* const bond_moment[2] = {bs.moment_i.data(), bs.moment_j.data()};
  static constexpr double bond_sign[2] = {1.0, -1.0};
  std::uint8_t* const as_i = in_contact_as_i_.data();
  std::uint8_t* const as_j = in_contact_as_j_.data();
#pragma omp parallel for schedule(static) num_threads(team_) if (n >= parallel_min_items())
  for (std::size_t p = 0; p < n; ++p) {
    Vec3 f = fa ? fa[p] : Vec3{};
    Vec3 t = ta ? ta[p] : Vec3{};
    for (std::uint32_t e = bs.adj_start[p]; e < bs.adj_start[p + 1]; ++e) {
      // a broken bond's slots hold zeros: no need to look at its state
      const std::uint32_t entry = bs.adj[e], b = entry >> 1, end = entry & 1u;
      f += bond_sign[end] * bs.force_i[b];
      t += bond_moment[end][b];
    }
    // the same pairs in the same order as a loop over all of them: those skipped do not touch
    if (as_i[p]) {
      as_i[p] = 0;
      for (std::uint32_t k = nl.start[p]; k < nl.start[p + 1]; ++k) {
        if (!nl.touching[k]) continue;
        f += nl.force_i[k];
        t += nl.moment_i[k];
      }
    }
    if (as_j[p]) {
      as_j[p] = 0;
      for (std::uint32_t e = nl.by_j_start[p]; e < nl.by_j_start[p + 1]; ++e) {
        const std::uint32_t k = nl.by_j[e];
        if (!nl.touching[k]) continue;
        f -= nl.force_i[k];
        t += nl.moment_j[k];
      }
    }
    ps.f[p] = f;
    ps.torque[p] = t;
  }
}

void Simulation::compute_structure_loads(double dt) {
  ParticleStore& ps = particles;
  const std::size_t n = ps.size();
  const std::size_t nblocks = (n + reduction_block - 1) / reduction_block;
  for (std::size_t si = 0; si < structures.size(); ++si) {
    Structure& s = structures[si];
    HitLog* const log = log_hits_ ? &hit_logs_[si] : nullptr;
    std::visit(
        [&](const auto& shape) {
          constexpr int K = std::decay_t<decltype(shape)>::max_hits;
          const Aabb box = shape.bounds();
          const Vec3 origin = s.position;
          const Vec3 vwall = s.mount.active() ? s.velocity + s.mount.v : s.velocity;
          const LinearContactLaw law = s.contact;
          WallSlot* slots = s.slots.data();
          Vec3* sums = block_sums_.data();
          std::uint64_t touching = 0;
#pragma omp parallel for schedule(static) reduction(+ : touching) num_threads(team_) if (n >= parallel_min_items())
          for (std::size_t blk = 0; blk < nblocks; ++blk) {
            Vec3 bf, bm;
            const std::size_t end = std::min(n, (blk + 1) * reduction_block);
            for (std::size_t p = blk * reduction_block; p < end; ++p) {
              WallSlot* mine = slots + p * K;
              const Vec3 local = ps.x[p] - origin;
              const bool near = box.near(local, ps.r[p]);
              // far from the shape with no contact history (slots fill from the first): nothing
              // to add, nothing to clear, and the slots' cache line is not written
              if (!near && mine[0].feature < 0) continue;
              WallHit hits[K];
              const int nh = near ? shape.contacts(local, ps.r[p], hits) : 0;
              WallSlot next[K];
              for (int h = 0; h < nh; ++h) {
                next[h].feature = hits[h].feature;
                for (int o = 0; o < K; ++o) {
                  if (mine[o].feature == hits[h].feature) next[h].xi = mine[o].xi;
                }
                const Vec3 cp = hits[h].point + origin;
                const Vec3 arm = cp - ps.x[p];
                const Vec3 vrel = ps.v[p] + cross(ps.w[p], arm) - vwall;
                // a structure is immovable: the effective mass is the particle's own
                const Vec3 fp = law.force(hits[h].normal, hits[h].overlap, vrel, 0.0,
                                          std::sqrt(ps.m[p]), dt, next[h].xi);
                ps.f[p] += fp;
                ps.torque[p] += cross(arm, fp);
                const Vec3 mp = cross(hits[h].point, fp);
                bf -= fp;
                bm -= mp;
                if (log != nullptr) {
                  log->force[p * K + static_cast<std::size_t>(h)] = fp;
                  log->moment[p * K + static_cast<std::size_t>(h)] = mp;
                }
              }
              if (log != nullptr) log->count[p] = static_cast<std::uint8_t>(nh);
              for (int h = 0; h < K; ++h) mine[h] = h < nh ? next[h] : WallSlot{};
              touching += static_cast<std::uint64_t>(nh);
            }
            sums[2 * blk] = bf;
            sums[2 * blk + 1] = bm;
          }
          s.force = s.moment = Vec3{};
          for (std::size_t blk = 0; blk < nblocks; ++blk) {
            s.force += sums[2 * blk];
            s.moment += sums[2 * blk + 1];
          }
          s.contacts = touching;
        },
        s.shape);
  }
}

void Simulation::report_non_finite() const {
  const ParticleStore& ps = particles;
  const std::size_t n = ps.size();
  std::size_t first = n, count = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (is_finite(ps.x[p]) && is_finite(ps.v[p]) && is_finite(ps.w[p])) continue;
    if (first == n) first = p;
    ++count;
  }
  const std::uint32_t id = first < n ? ps.id[first] : 0;
  const double suggestion = 0.5 * std::min(dt_, auto_time_step(*this).dt);
  throw NonFiniteState(
      fmt::format(
          "non-finite state at step {} (t = {:.6g} s), particle {} ({} particle(s) in all): "
          "the time step {:.3g} s is probably too large; try {:.3g} s",
          step_, time_, id, count, dt_, suggestion),
      step_, id);
}

Energies Simulation::energies() const {
  const ParticleStore& ps = particles;
  Energies e;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    e.kinetic += 0.5 * ps.m[p] * norm2(ps.v[p]) + 0.5 * ps.inertia(p) * norm2(ps.w[p]);
    e.gravity -= ps.m[p] * dot(params_.gravity, ps.x[p]);
  }
  const ParallelBondLaw& law = params_.bond;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (bonds.state[b] != BondState::intact) continue;
    const double k_bend = law.bending_stiffness(bonds.radius[b]);
    const double k_twist = law.twisting_stiffness(bonds.radius[b]);
    e.bond += 0.5 * bonds.fn[b] * bonds.fn[b] / law.kn + 0.5 * norm2(bonds.fs[b]) / law.ks +
              0.5 * bonds.mn[b] * bonds.mn[b] / k_twist + 0.5 * norm2(bonds.ms[b]) / k_bend;
  }
  const LinearContactLaw& c = params_.contact;
  for (std::size_t k = 0; k < neighbors.size(); ++k) {
    const std::uint32_t i = neighbors.pair_i[k], j = neighbors.pair_j[k];
    // the springs act on the overlap beyond a bond's contact offset
    const double offset = contact_offsets_ && k < pair_offset_.size() ? pair_offset_[k] : 0.0;
    const double overlap = ps.r[i] + ps.r[j] - offset - norm(ps.x[j] - ps.x[i]);
    if (overlap <= 0.0) continue;
    e.contact += 0.5 * c.kn * overlap * overlap + 0.5 * c.ks * norm2(neighbors.xi[k]);
  }
  for (const Structure& st : structures) {
    std::visit(
        [&](const auto& shape) {
          constexpr int K = std::decay_t<decltype(shape)>::max_hits;
          for (std::size_t p = 0; p < ps.size(); ++p) {
            const Vec3 local = ps.x[p] - st.position;
            if (!shape.bounds().near(local, ps.r[p])) continue;
            WallHit hits[K];
            const int nh = shape.contacts(local, ps.r[p], hits);
            for (int h = 0; h < nh; ++h) {
              e.contact += 0.5 * st.contact.kn * hits[h].overlap * hits[h].overlap;
              for (int o = 0; o < K; ++o) {
                const WallSlot& slot = st.slots[p * K + static_cast<std::size_t>(o)];
                if (slot.feature == hits[h].feature)
                  e.contact += 0.5 * st.contact.ks * norm2(slot.xi);
              }
            }
          }
        },
        st.shape);
  }
  return e;
}

MemoryUse Simulation::memory_use() const {
  MemoryUse m;
  m.particles = particles.memory_bytes();
  m.bonds = bonds.memory_bytes();
  m.neighbors = neighbors.memory_bytes();
  for (const Structure& s : structures) m.structures += held_bytes(s.slots);
  m.other = held_bytes(breaks, applied_force, applied_torque, block_sums_, in_contact_as_i_,
                       in_contact_as_j_, pair_offset_, plate_share_, piece_cells_, pieces_.parent,
                       pieces_.size) +
            held_bytes(thread_breaks_);
  for (const auto& tb : thread_breaks_) m.other += held_bytes(tb);
  return m;
}

Vec3 Simulation::linear_momentum() const {
  Vec3 p;
  for (std::size_t k = 0; k < particles.size(); ++k) p += particles.m[k] * particles.v[k];
  return p;
}

Vec3 Simulation::angular_momentum() const {
  Vec3 l;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    l += particles.m[k] * cross(particles.x[k], particles.v[k]) +
         particles.inertia(k) * particles.w[k];
  }
  return l;
}

std::uint64_t Simulation::state_hash() const {
  // bytes of each double in little-endian order, whatever the host
  Fnv1a h;
  for (std::size_t p = 0; p < particles.size(); ++p) {
    for (int k = 0; k < 3; ++k) hash_double_le(h, particles.x[p][k]);
    for (int k = 0; k < 3; ++k) hash_double_le(h, particles.v[p][k]);
  }
  return h.h;
}

}  // namespace icedem
