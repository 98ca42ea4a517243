// Structure loads in a running simulation: a sphere resting on a mesh plate, on a cone, and a
// moving plane carrying a particle.
#include <gtest/gtest.h>

#include <numbers>

#include "icedem/models/damping.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {
constexpr double kKn = 2.5e6, kKs = 2.5e5, kG = 9.81;

Structure make(std::string name, Shape shape, Vec3 position = {}, Vec3 velocity = {}) {
  return {std::move(name),
          std::move(shape),
          position,
          velocity,
          {kKn, kKs, 0.3, damping_ratio_from_restitution(0.3)},
          {},
          {},
          0,
          {}};
}

// Settles one sphere under gravity on the structure and returns the simulation.
std::unique_ptr<Simulation> settle_on(Structure s, Vec3 start, std::uint8_t held = dof::none) {
  SimulationParams prm;
  prm.contact = {kKn, kKs, 0.3, 0.0};
  auto sim = std::make_unique<Simulation>(prm);
  sim->particles.add(start, 0.5 * kD, kRho);
  sim->particles.held[0] = held;
  sim->add_structure(std::move(s));
  sim->set_dt(1e-5);
  sim->prepare();
  for (int k = 0; k < 40000; ++k) sim->step();
  return sim;
}
}  // namespace

TEST(Structures, SphereRestingOnAMeshPlateLoadsItWithItsWeight) {
  // a 1 m square plate of two triangles, normal +z, offset so that the load has a moment
  const TriangleMesh plate({{{-0.5, -0.5, 0.0}, {0.5, -0.5, 0.0}, {0.5, 0.5, 0.0}},
                            {{-0.5, -0.5, 0.0}, {0.5, 0.5, 0.0}, {-0.5, 0.5, 0.0}}});
  auto sim = settle_on(make("plate", plate), {0.3, 0.1, 0.5 * kD});
  const double w = sim->particles.m[0] * kG;
  const Structure& s = sim->structures[0];
  // static equilibrium (tolerance 1e-6 of the weight after 0.4 s of damped settling)
  EXPECT_NEAR(s.force.z, -w, 1e-6 * w);
  EXPECT_NEAR(s.force.x, 0.0, 1e-6 * w);
  EXPECT_NEAR(s.moment.x, -0.1 * w, 1e-6 * w);  // (0.3, 0.1, 0) x (0, 0, -w)
  EXPECT_NEAR(s.moment.y, 0.3 * w, 1e-6 * w);
  EXPECT_EQ(s.contacts, 1u);
  EXPECT_NEAR(0.5 * kD - sim->particles.x[0].z, w / kKn, 1e-6 * w / kKn);  // overlap m g / Kn
}

TEST(Structures, SphereOnAGentleConeSlopeIsHeldByFriction) {
  // A sphere free to turn would roll down any slope (there is no rolling resistance); with its
  // rotation held it is a block, and on a 15 degree cone (tan 15 deg = 0.27 < mu = 0.3) it stays
  // put: the cone carries its whole weight, w cos(a) normal to the slope, w sin(a) as friction.
  const double a = 15.0 * std::numbers::pi / 180.0;
  const Revolved cone = Revolved::cone(1.0, 15.0, 0.2, 0.3, 0.0);
  const Vec3 n{std::sin(a), 0.0, std::cos(a)};
  const Vec3 q{0.4, 0.0, (0.5 - 0.4) * std::tan(a)};  // surface point, 0.4 m from the axis
  auto sim = settle_on(make("cone", cone), q + 0.5 * kD * n, dof::rotation);
  const double w = sim->particles.m[0] * kG;
  EXPECT_NEAR(sim->structures[0].force.z, -w, 1e-5 * w);
  EXPECT_NEAR(norm(sim->particles.v[0]), 0.0, 1e-6);
  // contact force split: normal part w cos(a) along n, friction w sin(a) along the slope
  const Vec3 f_on_particle = -sim->structures[0].force;
  EXPECT_NEAR(dot(f_on_particle, n), w * std::cos(a), 1e-5 * w);
}

TEST(Structures, MovingPlaneKicksAParticleAwayWithItsRestitution) {
  SimulationParams prm = no_gravity();
  Simulation sim(prm);
  sim.particles.add({0.0, 0.0, 0.05}, 0.5 * kD, kRho);
  sim.add_structure(make("pusher", Plane{}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.5}));
  // a contact lasts pi sqrt(m / Kn) = 2.5e-4 s: resolve it with 250 steps (at 25 steps, dt = 1e-5
  // s, the dashpot, which sees half-step velocities, gives e = 0.27 instead of 0.30)
  sim.set_dt(1e-6);
  sim.prepare();
  for (int k = 0; k < 200000; ++k) sim.step();  // 0.2 s: the plane reaches the particle at 0.068 s
  // after an inelastic impact (e = 0.3) the particle leaves at 0.5 (1 + e) m/s: faster than the
  // plane, which never catches it again
  EXPECT_NEAR(sim.particles.v[0].z, 0.5 * 1.3, 0.01 * 0.65);
  EXPECT_NEAR(sim.structures[0].position.z, 0.1, 1e-9);
  EXPECT_EQ(sim.structures[0].contacts, 0u);
}
