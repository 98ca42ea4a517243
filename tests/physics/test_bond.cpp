// Parallel bond against closed-form answers: strength in tension, bending, twist; the sign of
// the normal force in the failure criterion; a bonded cantilever.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "icedem/generate/bonding.hpp"
#include "icedem/models/parallel_bond.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {
constexpr double kKn = 2.5e6, kKs = 2.5e5, kSigma = 0.16e6;
constexpr double kR = 0.5 * kD;

SimulationParams bond_params(double sigma = kSigma, double tau = kSigma) {
  SimulationParams p = no_gravity();
  p.contact = {kKn, kKs, 0.2, 0.0};
  p.bond = {kKn, kKs, sigma, tau, 0.0};
  return p;
}

// Two bonded spheres with every degree of freedom held at prescribed velocities.
std::unique_ptr<Simulation> driven_pair(const SimulationParams& prm) {
  auto sim = two_spheres(prm, kD, true);
  sim->particles.held[0] = sim->particles.held[1] = dof::all;
  sim->set_dt(1e-6);
  return sim;
}

void run_until_break(Simulation& sim, int max_steps) {
  sim.prepare();
  for (int s = 0; s < max_steps && sim.breaks.empty(); ++s) sim.step();
}
}  // namespace

TEST(Bond, PulledApartBreaksAtSigmaTimesArea) {
  auto sim = driven_pair(bond_params());
  sim->particles.v[1] = {1e-3, 0.0, 0.0};  // 1 nm per step: 2e-5 of the break force per step
  double last_fn = 0.0;
  sim->prepare();
  for (int s = 0; s < 200000 && sim->breaks.empty(); ++s) {
    sim->step();
    if (sim->breaks.empty()) last_fn = sim->bonds.fn[0];
  }
  ASSERT_EQ(sim->breaks.size(), 1u);
  const double a = std::numbers::pi * kR * kR;
  EXPECT_NEAR(last_fn, kSigma * a, 0.005 * kSigma * a);  // tolerance 0.5 %
  EXPECT_NEAR(sim->breaks[0].sigma, kSigma, 0.005 * kSigma);
  EXPECT_EQ(sim->breaks[0].mode, BreakMode::tension);
  EXPECT_NEAR(sim->breaks[0].location.x, kR, 1e-4);        // mid-gap
  EXPECT_LT(sim->breaks[0].sigma_bending, 1e-6 * kSigma);  // no moment: all axial
  // elastic: Fn = Kn x elongation before failure (tolerance 0.5 %)
  EXPECT_NEAR(last_fn / kKn, sim->particles.x[1].x - kD, 0.005 * last_fn / kKn);
  EXPECT_EQ(sim->bonds.state[0], BondState::broken);
}

TEST(Bond, PureBendingBreaksAtSigmaITimesOverR) {
  auto sim = driven_pair(bond_params());
  // opposite spins about y leave the bond centre at rest: pure bending, dtheta = 2 w dt
  sim->particles.w[0] = {0.0, -0.05, 0.0};
  sim->particles.w[1] = {0.0, 0.05, 0.0};
  double last_m = 0.0;
  sim->prepare();
  for (int s = 0; s < 400000 && sim->breaks.empty(); ++s) {
    sim->step();
    if (sim->breaks.empty()) last_m = norm(sim->bonds.ms[0]);
  }
  ASSERT_EQ(sim->breaks.size(), 1u);
  const double inertia = std::numbers::pi * std::pow(kR, 4) / 4.0;
  EXPECT_NEAR(last_m, kSigma * inertia / kR, 0.005 * kSigma * inertia / kR);  // 0.5 %
  EXPECT_EQ(sim->breaks[0].mode, BreakMode::tension);
  EXPECT_NEAR(std::fabs(sim->bonds.fn[0]), 0.0, 1e-12);
  // no axial force: the whole peak stress is bending stress
  EXPECT_NEAR(sim->breaks[0].sigma_bending, sim->breaks[0].sigma, 1e-9 * kSigma);
}

TEST(Bond, PureTwistBreaksInShearAtTauJOverR) {
  auto sim = driven_pair(bond_params(1e30, kSigma));
  sim->particles.w[0] = {-0.05, 0.0, 0.0};
  sim->particles.w[1] = {0.05, 0.0, 0.0};
  double last_m = 0.0;
  sim->prepare();
  for (int s = 0; s < 800000 && sim->breaks.empty(); ++s) {
    sim->step();
    if (sim->breaks.empty()) last_m = std::fabs(sim->bonds.mn[0]);
  }
  ASSERT_EQ(sim->breaks.size(), 1u);
  const double polar = std::numbers::pi * std::pow(kR, 4) / 2.0;
  EXPECT_NEAR(last_m, kSigma * polar / kR, 0.005 * kSigma * polar / kR);
  EXPECT_EQ(sim->breaks[0].mode, BreakMode::shear);
}

TEST(Bond, CompressionRaisesTheBendingStrength) {
  // Potyondy & Cundall: sigma = Fn/A + |Ms| R / I with Fn tension positive, so a compressed bond
  // breaks at a larger moment, (sigma_c - Fn/A) I / R. (The paper's Eq. 1 has the sign reversed.)
  auto sim = driven_pair(bond_params());
  sim->prepare();
  sim->particles.v[1] = {-1e-3, 0.0, 0.0};
  for (int s = 0; s < 20000; ++s) sim->step();  // 20 um of compression
  sim->particles.v[1] = {};
  const double fn = sim->bonds.fn[0];
  ASSERT_LT(fn, -40.0);
  sim->particles.w[0] = {0.0, -0.05, 0.0};
  sim->particles.w[1] = {0.0, 0.05, 0.0};
  double last_m = 0.0;
  for (int s = 0; s < 800000 && sim->breaks.empty(); ++s) {
    sim->step();
    if (sim->breaks.empty()) last_m = norm(sim->bonds.ms[0]);
  }
  ASSERT_EQ(sim->breaks.size(), 1u);
  const double a = std::numbers::pi * kR * kR, inertia = a * kR * kR / 4.0;
  const double expected = (kSigma - fn / a) * inertia / kR;
  EXPECT_NEAR(last_m, expected, 0.005 * expected);
  EXPECT_GT(last_m, 1.3 * kSigma * inertia / kR);
}

TEST(Bond, BrokenPairFallsBackToFrictionalContact) {
  auto sim = driven_pair(bond_params());
  sim->particles.v[1] = {1e-2, 0.0, 0.0};
  run_until_break(*sim, 100000);
  ASSERT_EQ(sim->breaks.size(), 1u);
  // push the pair together again: only the no-tension contact acts
  sim->particles.v[1] = {-1e-2, 0.0, 0.0};
  double max_pull = 0.0;  // force on particle 1 towards particle 0 (tension)
  for (int s = 0; s < 20000; ++s) {
    sim->step();
    max_pull = std::max(max_pull, -sim->particles.f[1].x);
  }
  EXPECT_GT(sim->particles.f[1].x, 0.0);  // compressed: pushed back
  EXPECT_NEAR(sim->particles.f[1].x, kKn * (kD - sim->particles.x[1].x), 1e-6);
  EXPECT_EQ(max_pull, 0.0);  // never pulled
}

// Spheres bonded while they overlap by delta0 (a random sheet's columns of larger spheres): the
// contact spring beside the bond acts on the overlap beyond delta0, before and after the bond
// breaks, so that the pair starts free of stress.
TEST(Bond, SpheresBondedWhileOverlappingStartFreeOfStress) {
  constexpr double kDistance = 0.8 * kD;  // delta0 = 0.2 D
  auto sim = two_spheres(bond_params(), kDistance, false);
  const double offset = installation_overlap(sim->particles, 0, 1, 1e-6 * kD);
  EXPECT_NEAR(offset, 0.2 * kD, 1e-15);
  sim->bonds.add(0, 1, kR, offset);
  sim->set_dt(1e-6);
  sim->prepare();
  for (int s = 0; s < 1000; ++s) sim->step();
  // without the offset the contact would push them apart with Kn delta0 = 16 kN
  EXPECT_EQ(sim->particles.f[1], Vec3{});
  EXPECT_EQ(sim->particles.v[1], Vec3{});
  EXPECT_EQ(sim->particles.x[1].x, kDistance);
  EXPECT_TRUE(sim->breaks.empty());
}

TEST(Bond, TheContactOfAnOverlappingBondActsOnTheOverlapBeyondItsOffsetIntactOrBroken) {
  constexpr double kDistance = 0.8 * kD, kOffset = 0.2 * kD, kExtra = 1e-5;  // pushed 10 um closer
  for (const bool broken : {false, true}) {
    SCOPED_TRACE(broken ? "broken bond: a plain contact" : "intact bond");
    auto sim = two_spheres(bond_params(), kDistance - kExtra, false);
    sim->bonds.add(0, 1, kR, kOffset);
    if (broken) sim->bonds.state[0] = BondState::broken;
    sim->set_dt(1e-6);
    sim->prepare();  // the loads at the start: the bond's incremental springs hold nothing yet
    EXPECT_NEAR(sim->particles.f[1].x, kKn * kExtra, 1e-9 * kKn * kExtra);
    EXPECT_NEAR(sim->particles.f[0].x, -kKn * kExtra, 1e-9 * kKn * kExtra);
  }
  // a broken pair overlapping by less than its offset does not touch
  auto sim = two_spheres(bond_params(), kDistance + kExtra, false);
  sim->bonds.add(0, 1, kR, kOffset);
  sim->bonds.state[0] = BondState::broken;
  sim->set_dt(1e-6);
  sim->prepare();
  EXPECT_EQ(sim->particles.f[1], Vec3{});
  for (int s = 0; s < 100; ++s) sim->step();
  EXPECT_EQ(sim->particles.v[1], Vec3{});
  EXPECT_EQ(sim->energies().contact, 0.0);  // nor does it store energy
  // after a neighbour rebuild that moves the pair's index in the list, the pair keeps its
  // offset: particles 0 and 1 (a pair before it in the list) part, and pair (2, 3) moves to
  // index 0
  Simulation moved(bond_params());
  moved.particles.add({0.0, 5.0 * kD, 0.0}, 0.5 * kD, kRho);
  moved.particles.add({1.02 * kD, 5.0 * kD, 0.0}, 0.5 * kD, kRho);
  moved.particles.add({0.0, 0.0, 0.0}, 0.5 * kD, kRho);
  moved.particles.add({kDistance - kExtra, 0.0, 0.0}, 0.5 * kD, kRho);
  moved.bonds.add(2, 3, kR, kOffset);
  moved.bonds.state[0] = BondState::broken;
  moved.set_dt(1e-6);
  moved.prepare();
  ASSERT_EQ(moved.neighbors.size(), 2u);
  EXPECT_EQ(moved.bonds.pair[0], 1u);
  EXPECT_NEAR(moved.particles.f[3].x, kKn * kExtra, 1e-9 * kKn * kExtra);
  moved.particles.x[1].y += 10.0 * kD;
  moved.rebuild_neighbors();
  ASSERT_EQ(moved.neighbors.size(), 1u);
  EXPECT_EQ(moved.bonds.pair[0], 0u);
  moved.step();
  EXPECT_NEAR(moved.particles.f[3].x, kKn * kExtra, 1e-3 * kKn * kExtra);
  EXPECT_NEAR(moved.energies().contact, 0.5 * kKn * kExtra * kExtra,
              1e-2 * 0.5 * kKn * kExtra * kExtra);
}

TEST(Bond, CantileverTipDeflectionMatchesDiscreteBeam) {
  // A straight chain of N + 1 bonded spheres clamped at particle 0, tip load P at particle N.
  // Each bond carries the shear P and, at its centre, the moment P (N - k - 1/2) L0, so
  //   theta_{k+1} - theta_k = P L0 (N - k - 1/2) / kb,   kb = Kn Rb^2 / 4
  //   u_{k+1} - u_k = P / Ks + L0 (theta_k + theta_{k+1}) / 2.
  constexpr int n = 10;
  constexpr double p_load = 0.02;  // [N], small: deflection well below 1e-3 of the length
  SimulationParams prm = bond_params(1e30, 1e30);
  prm.bond.zeta = 0.7;  // bond dashpot to reach the static state
  Simulation sim(prm);
  for (int k = 0; k <= n; ++k) sim.particles.add({k * kD, 0.0, 0.0}, kR, kRho);
  for (int k = 0; k < n; ++k) sim.bonds.add(k, k + 1, kR);
  sim.particles.held[0] = dof::all;
  sim.applied_force.assign(n + 1, Vec3{});
  sim.applied_force[n] = {0.0, 0.0, -p_load};
  sim.prepare();
  // The dashpot damps the local modes quickly, the slow first bending mode (about 23 Hz) only
  // lightly: average the tip position over the second half of 400,000 steps (~200 periods).
  double tip_sum = 0.0;
  int samples = 0;
  for (int s = 0; s < 400000; ++s) {
    sim.step();
    if (s >= 200000) {
      tip_sum -= sim.particles.x[n].z;
      ++samples;
    }
  }
  double theta = 0.0, u = 0.0;
  const double kb = kKn * kR * kR / 4.0;
  for (int k = 0; k < n; ++k) {
    const double next = theta + p_load * kD * (n - k - 0.5) / kb;
    u += p_load / kKs + kD * (theta + next) / 2.0;
    theta = next;
  }
  const double tip = tip_sum / samples;
  EXPECT_NEAR(tip, u, 0.02 * u);  // tolerance 2 %
}

namespace {
// A 3 x 6 bonded patch (27 bonds: three full blocks of eight and a partial one) whose particles
// move at held, random velocities and whose bonds carry a random elastic state; the rows sit a
// little closer than D, so that every bond along x also has a contact spring in parallel. Bond 5
// is broken beforehand and bond 11 is made weak enough to break in the step.
std::unique_ptr<Simulation> random_patch(int threads) {
  SimulationParams prm = bond_params();
  prm.contact.zeta = 0.1;  // the dashpots take the effective masses
  prm.threads = threads;
  auto sim = std::make_unique<Simulation>(prm);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& ps = sim->particles;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 6; ++c) ps.add({c * 0.999 * kD, r * 1.001 * kD, 0.0}, 0.5 * kD, kRho);
  }
  for (std::uint32_t p = 0; p < ps.size(); ++p) {
    ps.v[p] = {0.01 * u(gen), 0.01 * u(gen), 0.01 * u(gen)};
    ps.w[p] = {0.5 * u(gen), 0.5 * u(gen), 0.5 * u(gen)};
    ps.held[p] = dof::all;  // the kicks leave the velocities as they are
  }
  for (std::uint32_t r = 0; r < 3; ++r) {
    for (std::uint32_t c = 0; c < 6; ++c) {
      if (c + 1 < 6) sim->bonds.add(6 * r + c, 6 * r + c + 1, 0.5 * kR);
      if (r + 1 < 3) sim->bonds.add(6 * r + c, 6 * (r + 1) + c, 0.5 * kR);
    }
  }
  auto& bs = sim->bonds;
  for (std::size_t b = 0; b < bs.size(); ++b) {
    bs.fn[b] = 0.2 * u(gen);
    bs.fs[b] = {0.1 * u(gen), 0.1 * u(gen), 0.1 * u(gen)};
    bs.mn[b] = 1e-4 * u(gen);
    bs.ms[b] = {1e-4 * u(gen), 1e-4 * u(gen), 1e-4 * u(gen)};
  }
  sim->set_dt(1e-6);
  sim->prepare();
  bs.state[5] = BondState::broken;
  bs.fn[5] = bs.mn[5] = 0.0;
  bs.fs[5] = bs.ms[5] = bs.force_i[5] = bs.moment_i[5] = bs.moment_j[5] = Vec3{};
  bs.strength[11] = 1e-6;
  return sim;
}
}  // namespace

TEST(BondKernel, EveryLaneGivesTheScalarLawsLoads) {
  // The bond loop evaluates eight bonds at a time in SIMD lanes; each bond's loads must be those
  // of the scalar laws applied to it alone (to rounding: the two forms may fuse multiply-adds
  // differently), for a partial block, a broken and a breaking bond, with 1 to 3 threads.
  ForceParallel threaded;
  for (int threads = 1; threads <= 3; ++threads) {
    auto sim = random_patch(threads);
    const ParticleStore before_p = sim->particles;
    const BondStore before = sim->bonds;
    const NeighborList before_nl = sim->neighbors;
    const double dt = sim->dt();
    sim->step();
    const SimulationParams& prm = sim->params();
    const BondStore& bs = sim->bonds;
    std::size_t with_contact = 0;
    for (std::size_t b = 0; b < bs.size(); ++b) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << ", bond " << b);
      if (b == 5) {
        EXPECT_EQ(bs.state[b], BondState::broken);
        EXPECT_TRUE(bs.force_i[b] == Vec3{});
        continue;
      }
      if (b == 11) {
        EXPECT_EQ(bs.state[b], BondState::broken);
        ASSERT_EQ(sim->breaks.size(), 1u);
        EXPECT_EQ(sim->breaks[0].bond, 11u);
        continue;
      }
      const std::uint32_t i = bs.i[b], j = bs.j[b];
      const auto& ps = before_p;
      const Vec3 xi = ps.x[i] + ps.v[i] * dt, xj = ps.x[j] + ps.v[j] * dt;  // after the drift
      const Vec3 d = xj - xi;
      const double dist = norm(d);
      const Vec3 n = d * (1.0 / dist);
      const double overlap = ps.r[i] + ps.r[j] - dist;
      const Vec3 ci = n * (ps.r[i] - 0.5 * overlap), cj = ci - d;
      const Vec3 vrel = ps.v[j] + cross(ps.w[j], cj) - ps.v[i] - cross(ps.w[i], ci);
      const double spin = 0.5 * dot(ps.w[i] + ps.w[j], n);
      const double root_m = 1.0 / std::sqrt(ps.inv_m[i] + ps.inv_m[j]);
      BondElasticState s{before.fn[b], before.fs[b], before.mn[b], before.ms[b]};
      const BondLoads loads =
          prm.bond.update(n, vrel, ps.w[j] - ps.w[i], spin, bs.radius[b], root_m, 0.0, dt, s);
      Vec3 fj = loads.force_j;
      if (overlap > 0.0) {
        Vec3 xi_spring = before_nl.xi[before.pair[b]];
        fj += prm.contact.force(n, overlap, vrel, spin, root_m, dt, xi_spring);
        ++with_contact;
      }
      const auto near = [](const Vec3& a, const Vec3& e) {
        const double scale = 1e-12 * (norm(e) + 1e-30);
        EXPECT_NEAR(a.x, e.x, scale);
        EXPECT_NEAR(a.y, e.y, scale);
        EXPECT_NEAR(a.z, e.z, scale);
      };
      EXPECT_NEAR(bs.fn[b], s.fn, 1e-12 * std::fabs(s.fn));
      EXPECT_NEAR(bs.mn[b], s.mn, 1e-12 * std::fabs(s.mn));
      near(bs.fs[b], s.fs);
      near(bs.ms[b], s.ms);
      near(bs.force_i[b], -fj);
      near(bs.moment_j[b], loads.moment_j + cross(cj, fj));
      near(bs.moment_i[b], -loads.moment_j - cross(ci, fj));
    }
    EXPECT_EQ(with_contact, 14u);  // the bonds along x (3 rows of 5) but bond 11, which breaks
  }
}

TEST(Gather, EveryParticleSumsItsBondsAndEveryTouchingPair) {
  // The gather reads a particle's pair slots only where the contact loop flagged it as a member
  // of a touching pair. Its sums must be those of a loop over every pair in the same order, bit
  // for bit: a random cluster with many overlaps, bonds among some of the pairs (one broken
  // beforehand), on 1 to 3 threads, over a few steps.
  ForceParallel threaded;
  for (int threads = 1; threads <= 3; ++threads) {
    SimulationParams prm = bond_params(1e12, 1e12);  // bonds that do not break
    prm.threads = threads;
    Simulation sim(prm);
    std::mt19937_64 gen(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto& ps = sim.particles;
    for (int p = 0; p < 40; ++p) {
      ps.add({5.0 * kD * u(gen), 5.0 * kD * u(gen), 0.2 * kD * (u(gen) - 0.5)}, kR, kRho);
      ps.v[p] = {0.01 * (u(gen) - 0.5), 0.01 * (u(gen) - 0.5), 0.0};
    }
    int bonded = 0;
    for (std::uint32_t i = 0; i < ps.size(); ++i) {
      for (std::uint32_t j = i + 1; j < ps.size(); ++j) {
        if (norm(ps.x[j] - ps.x[i]) < 1.02 * kD && (i + j) % 3 == 0) {
          sim.bonds.add(i, j, 0.5 * kR);
          ++bonded;
        }
      }
    }
    ASSERT_GT(bonded, 3);
    sim.set_dt(1e-6);
    sim.prepare();
    sim.bonds.state[0] = BondState::broken;  // a broken bond: a plain contact from now on
    sim.bonds.force_i[0] = sim.bonds.moment_i[0] = sim.bonds.moment_j[0] = Vec3{};
    for (int s = 0; s < 5; ++s) sim.step();
    const BondStore& bs = sim.bonds;
    const NeighborList& nl = sim.neighbors;
    std::size_t touching = 0;
    for (std::size_t k = 0; k < nl.size(); ++k) touching += nl.touching[k];
    EXPECT_GT(touching, 5u);
    for (std::uint32_t p = 0; p < ps.size(); ++p) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << ", particle " << p);
      Vec3 f, t;
      for (std::uint32_t e = bs.adj_start[p]; e < bs.adj_start[p + 1]; ++e) {
        const std::uint32_t b = bs.adj[e] >> 1;
        if (bs.adj[e] & 1u) {
          f -= bs.force_i[b];
          t += bs.moment_j[b];
        } else {
          f += bs.force_i[b];
          t += bs.moment_i[b];
        }
      }
      for (std::uint32_t k = nl.start[p]; k < nl.start[p + 1]; ++k) {
        if (!nl.touching[k]) continue;
        f += nl.force_i[k];
        t += nl.moment_i[k];
      }
      for (std::uint32_t e = nl.by_j_start[p]; e < nl.by_j_start[p + 1]; ++e) {
        const std::uint32_t k = nl.by_j[e];
        if (!nl.touching[k]) continue;
        f -= nl.force_i[k];
        t += nl.moment_j[k];
      }
      EXPECT_TRUE(ps.f[p] == f) << ps.f[p].x << " " << f.x;
      EXPECT_TRUE(ps.torque[p] == t) << ps.torque[p].x << " " << t.x;
    }
  }
}
