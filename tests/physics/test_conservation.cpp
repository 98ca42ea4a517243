// Energy and momentum conservation, and independence of the result from the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <bit>
#include <random>

#include "icedem/core/parallel.hpp"
#include "icedem/engine/timestep.hpp"
#include "icedem/generate/bonding.hpp"
#include "icedem/generate/sheet.hpp"
#include "icedem/models/damping.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {
// A free 6 x 6 x 2 bonded block with random translational and angular velocities.
std::unique_ptr<Simulation> free_cluster(double spacing, double bond_zeta, double mu) {
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, 2.5e5, mu, 0.0};
  prm.bond = {2.5e6, 2.5e5, 1e30, 1e30, bond_zeta};
  auto sim = std::make_unique<Simulation>(prm);
  SheetSpec s;
  s.length = 6 * spacing;
  s.width = 6 * spacing;
  s.diameter = spacing;
  s.thickness = 2 * spacing;
  ParticleStore lattice;
  make_sheet(s, lattice);
  for (const Vec3& x : lattice.x) sim->particles.add(x, 0.5 * kD, kRho);
  bond_touching_pairs(sim->particles, sim->bonds, 1.01 * (spacing - kD) + 1e-9);
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t p = 0; p < sim->particles.size(); ++p) {
    sim->particles.v[p] = Vec3{u(gen), u(gen), u(gen)} * 5e-3;
    sim->particles.w[p] = Vec3{u(gen), u(gen), u(gen)} * 0.3;
  }
  return sim;
}
}  // namespace

TEST(Conservation, UndampedBondedLatticeConservesEnergy) {
  // spacing 1.001 D: bonds only, the contact springs never engage
  auto sim = free_cluster(1.001 * kD, 0.0, 0.5);
  ASSERT_EQ(sim->bonds.size(), 2u * (5 * 6 * 2) + 36u);
  sim->prepare();
  // Velocity Verlet keeps the energy error bounded, of order (omega dt)^2: at a twentieth of the
  // critical step (about 2e-6 s here) it is a few 1e-4; at 1e-5 s it would be 0.75 %.
  sim->set_dt(auto_time_step(*sim, 1.0).critical / 20.0);
  const double e0 = sim->energies().total();
  double worst = 0.0, min_bond = 1e30;
  for (int s = 0; s < 10000; ++s) {
    sim->step();
    const Energies e = sim->energies();
    worst = std::max(worst, std::fabs(e.total() - e0));
    min_bond = std::min(min_bond, e.bond);
  }
  EXPECT_LT(worst, 1e-3 * e0);                 // tolerance 0.1 % over 10,000 steps
  EXPECT_GT(sim->energies().bond, 0.05 * e0);  // the bonds really were loaded
  EXPECT_EQ(sim->breaks.size(), 0u);
}

TEST(Conservation, IsolatedClusterConservesMomentum) {
  // touching spheres: bonds, contacts, friction and dashpots all act
  auto sim = free_cluster(kD, 0.3, 0.2);
  sim->set_dt(1e-5);
  sim->prepare();
  const Vec3 p0 = sim->linear_momentum(), l0 = sim->angular_momentum();
  for (int s = 0; s < 5000; ++s) sim->step();
  const Vec3 p1 = sim->linear_momentum(), l1 = sim->angular_momentum();
  double mass = 0.0;
  for (double m : sim->particles.m) mass += m;
  // tolerance: rounding, relative to the momentum scale m |v| (and m |v| L for the angular one)
  EXPECT_LT(norm(p1 - p0), 1e-12 * mass * 5e-3);
  EXPECT_LT(norm(l1 - l0), 1e-12 * mass * 5e-3 * 0.2);
}

namespace {
// A bonded sheet broken by a cone.
std::unique_ptr<Simulation> cone_scene(int threads) {
  SimulationParams prm;
  prm.contact = {2.5e6, 2.5e5, 0.2, damping_ratio_from_restitution(0.3)};
  prm.bond = {2.5e6, 2.5e5, 0.05e6, 0.05e6, 0.2};
  prm.threads = threads;
  auto sim = std::make_unique<Simulation>(prm);
  SheetSpec s;
  s.length = 30 * kD;
  s.width = 30 * kD;
  s.thickness = kD;
  s.diameter = kD;
  s.packing = Packing::hexagonal;
  s.origin = {0.0, -15 * kD, 0.5 * kD};
  make_sheet(s, sim->particles);
  bond_touching_pairs(sim->particles, sim->bonds, 1e-6);
  sim->add_structure({"floor", Plane{}, {}, {}, {2.5e6, 2.5e5, 0.15, 0.3}, {}, {}, 0, {}});
  sim->add_structure({"cone",
                      Revolved::cone(0.3, 60.0, 0.1, 0.3, 0.5 * kD),
                      {-0.16, 0.0, 0.0},
                      {2.0, 0.0, 0.0},
                      {2.5e6, 2.5e5, 0.15, 0.3},
                      {},
                      {},
                      0,
                      {}});
  sim->prepare();
  return sim;
}

struct RunResult {
  std::uint64_t hash;
  std::vector<BondBreak> breaks;
  Vec3 load;
};
RunResult run(Simulation& sim, int steps = 3000) {
  for (int k = 0; k < steps; ++k) sim.step();
  return {sim.state_hash(), sim.breaks, sim.structures[1].force};
}

void expect_same(const RunResult& one, const RunResult& two) {
  EXPECT_EQ(one.hash, two.hash);
  ASSERT_EQ(one.breaks.size(), two.breaks.size());
  for (std::size_t k = 0; k < one.breaks.size(); ++k) {
    EXPECT_EQ(one.breaks[k].bond, two.breaks[k].bond);
    EXPECT_EQ(one.breaks[k].step, two.breaks[k].step);
  }
  EXPECT_EQ(one.load, two.load);
}

}  // namespace

TEST(Determinism, OneAndTwoThreadsGiveIdenticalState) {
  ForceParallel threaded;
  auto a = cone_scene(1);
  const RunResult one = run(*a);
  auto b = cone_scene(2);
  const RunResult two = run(*b);
  EXPECT_GT(one.breaks.size(), 10u);  // the run exercises breakage and structure contact
  expect_same(one, two);
}

TEST(Determinism, SimulationsWithDifferentThreadCountsInterleave) {
  // each simulation applies its own thread count at every step (OpenMP's setting is global)
  ForceParallel threaded;
  auto reference = cone_scene(1);
  const RunResult alone = run(*reference);
  auto a = cone_scene(1);
  auto b = cone_scene(2);
  RunResult ra{}, rb{};
  for (int k = 0; k < 30; ++k) {
    ra = run(*a, 100);
    rb = run(*b, 100);
  }
  expect_same(alone, ra);
  expect_same(alone, rb);
}

TEST(Conservation, EmptySimulationSteps) {
  Simulation sim(SimulationParams{});
  sim.prepare();
  for (int k = 0; k < 3; ++k) sim.step();
  EXPECT_EQ(sim.step_count(), 3u);
  EXPECT_EQ(sim.neighbors.size(), 0u);
}

TEST(Conservation, ElasticBounceOnAPlaneConservesEnergyIncludingTheWallSpring) {
  SimulationParams prm;
  Simulation sim(prm);
  sim.particles.add({0.0, 0.0, 0.1}, 0.5 * kD, kRho);
  sim.add_structure({"floor", Plane{}, {}, {}, {2.5e6, 2.5e5, 0.0, 0.0}, {}, {}, 0, {}});
  sim.set_dt(1e-6);  // omega dt = 0.013: Verlet's energy error (omega dt)^2 / 8 ~ 2e-5
  sim.prepare();
  const double e0 = sim.energies().total();
  double worst = 0.0;
  int in_contact = 0;
  for (int k = 0; k < 400000; ++k) {  // 0.4 s: two bounces
    sim.step();
    in_contact += sim.structures[0].contacts > 0 ? 1 : 0;
    worst = std::max(worst, std::fabs(sim.energies().total() - e0));
  }
  EXPECT_GT(in_contact, 100);
  // tolerance 1e-4 of the energy: the wall spring's share is counted while in contact
  EXPECT_LT(worst, 1e-4 * e0);
}

TEST(Contact, HistoryOfAPairThatSeparatesOnARebuildStepIsDropped) {
  // slide two spheres past each other so that friction loads the tangential spring, let them
  // separate while the neighbour list is rebuilt every step, then bring them back head-on with
  // no tangential motion: the new contact must start with an empty spring
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, 2.5e5, 0.3, damping_ratio_from_restitution(0.5)};
  Simulation sim(prm);
  sim.particles.add({0.0, 0.0, 0.0}, 0.5 * kD, kRho);
  sim.particles.add({kD - 2e-5, 0.0, 0.0}, 0.5 * kD, kRho);
  sim.particles.held[0] = sim.particles.held[1] = dof::all;
  sim.particles.v[1] = {0.0, 0.05, 0.0};
  sim.set_dt(1e-6);
  sim.prepare();
  for (int k = 0; k < 200; ++k) sim.step();
  ASSERT_GT(norm(sim.neighbors.xi[0]), 0.0);  // loaded
  sim.particles.v[1] = {0.05, 0.0, 0.0};      // separate, rebuilding every step
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    sim.rebuild_neighbors();
  }
  // and back exactly along the line of centres: no tangential motion at all
  sim.particles.x[1].y = sim.particles.x[1].z = 0.0;
  sim.particles.v[1] = {-0.05, 0.0, 0.0};
  for (int k = 0; k < 5000; ++k) sim.step();
  ASSERT_GT(norm(sim.particles.f[1]), 1.0);  // in contact again
  // a stale spring would push sideways with the full friction force, 0.3 Fn
  EXPECT_EQ(sim.particles.f[1].y, 0.0);
  EXPECT_EQ(sim.particles.f[1].z, 0.0);
}

TEST(Integration, TheNeighbourListIsRebuiltWhenTheFarthestMoverPassesHalfTheSkin) {
  // The drift takes the largest displacement since the last build (eight particles at a time in
  // SIMD lanes, the rest one by one). 19 far-apart spheres at rest but one, which moves 7e-5 m a
  // step; with a skin of 0.01 m the list is rebuilt when it has gone more than 0.005 m: after
  // steps 72 and 144 (71.4 and 142.9 steps' travel), whether the mover is in a full block (5)
  // or the last, partial one (17), for 1 and 2 threads.
  ForceParallel threaded;
  for (int threads = 1; threads <= 2; ++threads) {
    for (int mover : {5, 17}) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << ", mover " << mover);
      SimulationParams prm = no_gravity();
      prm.threads = threads;
      prm.skin = 0.01;
      Simulation sim(prm);
      for (int p = 0; p < 19; ++p) sim.particles.add({p * 1.0, 0.0, 0.0}, 0.5 * kD, kRho);
      sim.particles.v[mover] = {0.0, 0.7, 0.0};
      sim.set_dt(1e-4);
      sim.prepare();
      ASSERT_EQ(sim.neighbors.builds(), 1u);
      for (int k = 1; k <= 150; ++k) {
        sim.step();
        const std::uint64_t expected = 1u + (k >= 72 ? 1u : 0u) + (k >= 144 ? 1u : 0u);
        ASSERT_EQ(sim.neighbors.builds(), expected) << "after step " << k;
      }
    }
  }
}

TEST(Integration, TheDriftsDisplacementIsTheNeighbourListsBitForBit) {
  // The drift's largest squared displacement (SIMD blocks and the particle loop) equals the
  // neighbour list's own max_displacement2 exactly, on every step without a rebuild: 37 free
  // spheres (four full blocks and a partial one) with random velocities, one spinning fast enough
  // that its block takes the particle loop and one held still, for 1 and 2 threads.
  ForceParallel threaded;
  for (int threads = 1; threads <= 2; ++threads) {
    SCOPED_TRACE(::testing::Message() << "threads " << threads);
    SimulationParams prm = no_gravity();
    prm.threads = threads;
    prm.skin = 0.02;
    Simulation sim(prm);
    std::mt19937_64 gen(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int p = 0; p < 37; ++p) {
      sim.particles.add({p * 1.0, 0.0, 0.0}, 0.5 * kD, kRho);
      sim.particles.v[p] = Vec3{u(gen), u(gen), u(gen)} * 0.3;
    }
    sim.particles.w[20] = {0.0, 0.0, 1000.0};
    sim.particles.held[9] = dof::all;
    sim.particles.v[9] = {};
    sim.set_dt(1e-4);
    sim.prepare();
    EXPECT_EQ(sim.drift_displacement2(), 0.0);
    int compared = 0;
    for (int k = 1; k <= 600; ++k) {
      const std::uint64_t builds = sim.neighbors.builds();
      sim.step();
      if (sim.neighbors.builds() != builds) continue;  // rebuilt: the list's reference moved
      ASSERT_EQ(std::bit_cast<std::uint64_t>(sim.drift_displacement2()),
                std::bit_cast<std::uint64_t>(sim.neighbors.max_displacement2(sim.particles)))
          << "after step " << k;
      ++compared;
    }
    EXPECT_GT(compared, 500);
    EXPECT_GT(sim.neighbors.builds(), 2u);  // and it was rebuilt along the way
  }
}

TEST(Integration, EveryParticleOfABlockFallsAndSpinsAsInClosedForm) {
  // The kicks and the drift take eight particles at a time in SIMD lanes (the rest one by one).
  // 19 free, far-apart spheres under gravity (two full blocks and a partial one), some with held
  // components: x = x0 + v0 t + g t^2 / 2 for the free components (exact for the leapfrog under a
  // constant force, to rounding), held components keep their velocity, and a constant spin w
  // turns the orientation by |w| t about w (|w dt| small: the series branch; particle 9 spins
  // fast enough for the sine and cosine, so its block takes the particle-by-particle loop).
  ForceParallel threaded;
  for (int threads = 1; threads <= 2; ++threads) {
    SimulationParams prm;
    prm.gravity = {0.0, 0.0, -9.81};
    prm.threads = threads;
    Simulation sim(prm);
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Vec3> x0, v0, w0;
    for (int p = 0; p < 19; ++p) {
      sim.particles.add({p * 1.0, 0.0, 0.0}, 0.5 * kD, kRho);
      x0.push_back(sim.particles.x.back());
      v0.push_back({u(gen), u(gen), u(gen)});
      w0.push_back(p == 9 ? Vec3{0.0, 0.0, 1000.0}
                          : Vec3{2.0 * u(gen), 2.0 * u(gen), 2.0 * u(gen)});
      sim.particles.v.back() = v0.back();
      sim.particles.w.back() = w0.back();
    }
    sim.particles.held[3] = dof::tz;  // falls not: keeps its vertical velocity
    sim.particles.held[12] = dof::ty | dof::rx;
    sim.set_dt(1e-5);
    sim.prepare();
    const int steps = 200;
    for (int s = 0; s < steps; ++s) sim.step();
    const double t = steps * 1e-5;
    for (int p = 0; p < 19; ++p) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << ", particle " << p);
      const bool falls = p != 3;
      const Vec3 expected = x0[p] + v0[p] * t + Vec3{0.0, 0.0, falls ? -0.5 * 9.81 * t * t : 0.0};
      EXPECT_NEAR(sim.particles.x[p].x, expected.x, 1e-12);
      EXPECT_NEAR(sim.particles.x[p].y, expected.y, 1e-12);
      EXPECT_NEAR(sim.particles.x[p].z, expected.z, 1e-12);
      EXPECT_NEAR(sim.particles.v[p].z, v0[p].z - (falls ? 9.81 * t : 0.0), 1e-12);
      EXPECT_EQ(sim.particles.v[p].y, v0[p].y);  // no force along y
      // the orientation: rotation by w t (a constant spin: no torque on a free sphere)
      const Vec3 axis = w0[p] * (1.0 / norm(w0[p]));
      const double angle = norm(w0[p]) * t;
      const Quat& q = sim.particles.q[p];
      EXPECT_NEAR(q.w, std::cos(0.5 * angle), 1e-9);
      EXPECT_NEAR(q.x, axis.x * std::sin(0.5 * angle), 1e-9);
      EXPECT_NEAR(q.y, axis.y * std::sin(0.5 * angle), 1e-9);
      EXPECT_NEAR(q.z, axis.z * std::sin(0.5 * angle), 1e-9);
    }
  }
}
