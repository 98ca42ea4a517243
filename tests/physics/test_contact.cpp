// Contact law against closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "icedem/models/damping.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {
constexpr double kKn = 2.5e6, kKs = 2.5e5;

struct Impact {
  double restitution;
  double duration;
};

// Head-on impact of two equal spheres approaching at 0.1 m/s each.
Impact head_on(double e) {
  SimulationParams prm = no_gravity();
  prm.contact = {kKn, kKs, 0.3, damping_ratio_from_restitution(e)};
  auto sim = two_spheres(prm, kD + 1e-4, false);
  sim->particles.v[0] = {0.1, 0.0, 0.0};
  sim->particles.v[1] = {-0.1, 0.0, 0.0};
  const double m_eff = 0.5 * sim->particles.m[0];
  sim->set_dt(std::numbers::pi * std::sqrt(m_eff / kKn) / 2000.0);
  sim->prepare();
  double t_in = -1.0, t_out = -1.0;
  for (int s = 0; s < 200000 && t_out < 0.0; ++s) {
    sim->step();
    const bool touching =
        sim->neighbors.size() == 1 && sim->neighbors.touching[0] && norm(sim->particles.f[0]) > 0.0;
    if (touching && t_in < 0.0) t_in = sim->time() - 0.5 * sim->dt();
    if (!touching && t_in >= 0.0) t_out = sim->time() - 0.5 * sim->dt();
  }
  const double v_after = sim->particles.v[1].x - sim->particles.v[0].x;
  return {v_after / 0.2, t_out - t_in};
}
}  // namespace

TEST(Damping, ExactInversionOfTheNoTensionModel) {
  for (double e : {0.05, 0.1, 0.3, 0.5, 0.9, 0.99}) {
    EXPECT_NEAR(restitution_no_tension(damping_ratio_from_restitution(e)), e, 1e-12);
  }
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
  EXPECT_THROW(damping_ratio_from_restitution(0.0), std::invalid_argument);
  EXPECT_THROW(damping_ratio_from_restitution(1.1), std::invalid_argument);
  // the textbook ratio for e = 0.3 (0.358) gives e = 0.397 once the force may not pull
  EXPECT_NEAR(restitution_no_tension(0.358), 0.397, 0.001);
}

TEST(Contact, HeadOnImpactRecoversRestitutionWithin1Percent) {
  for (double e : {0.1, 0.3, 0.9}) {
    const Impact im = head_on(e);
    EXPECT_NEAR(im.restitution, e, 0.01 * e) << "e = " << e;
    // duration of the no-tension damped contact, closed form (tolerance 1 %)
    const double m_eff = 0.5 * kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(0.5 * kD, 3);
    const double t0 = std::numbers::pi * std::sqrt(m_eff / kKn);
    EXPECT_NEAR(im.duration, t0 * contact_duration_no_tension(damping_ratio_from_restitution(e)),
                0.01 * t0)
        << "e = " << e;
  }
}

TEST(Contact, ElasticImpactLastsHalfAPeriod) {
  const Impact im = head_on(1.0);
  const double m_eff = 0.5 * kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(0.5 * kD, 3);
  EXPECT_NEAR(im.duration, std::numbers::pi * std::sqrt(m_eff / kKn),
              0.01 * std::numbers::pi * std::sqrt(m_eff / kKn));
  EXPECT_NEAR(im.restitution, 1.0, 0.01);
}

TEST(Contact, FreeFallIsExact) {
  SimulationParams prm;
  Simulation sim(prm);
  sim.particles.add({0.0, 0.0, 10.0}, 0.5 * kD, kRho);
  sim.particles.v[0] = {0.5, 0.0, 2.0};
  sim.set_dt(1e-4);
  sim.prepare();
  for (int s = 0; s < 5000; ++s) sim.step();
  const double t = sim.time();
  // velocity Verlet integrates constant acceleration exactly (tolerance: rounding, 1e-9 m)
  EXPECT_NEAR(sim.particles.x[0].z, 10.0 + 2.0 * t - 0.5 * 9.81 * t * t, 1e-9);
  EXPECT_NEAR(sim.particles.x[0].x, 0.5 * t, 1e-9);
  EXPECT_NEAR(sim.particles.v[0].z, 2.0 - 9.81 * t, 1e-9);
}

TEST(Contact, SphereSlidingOnAPlaneDeceleratesAtMuG) {
  constexpr double mu = 0.3, g = 9.81;
  SimulationParams prm;
  prm.contact = {kKn, kKs, 0.2, 0.0};
  Simulation sim(prm);
  sim.particles.add({0.0, 0.0, 0.5 * kD}, 0.5 * kD, kRho);
  Structure floor{"floor", Plane{}, {}, {}, {kKn, kKs, mu, damping_ratio_from_restitution(0.2)},
                  {},      {},      0,  {}};
  sim.add_structure(std::move(floor));
  sim.set_dt(1e-5);
  sim.prepare();
  for (int s = 0; s < 20000; ++s) sim.step();  // settle on the floor (0.2 s)
  sim.particles.v[0] = {1.0, 0.0, 0.0};
  sim.particles.w[0] = {};
  for (int s = 0; s < 1000; ++s) sim.step();  // let the tangential spring load up
  const double t1 = sim.time(), v1 = sim.particles.v[0].x;
  for (int s = 0; s < 5000; ++s) sim.step();  // 0.05 s of sliding (slip lasts 2 v0 / (7 mu g))
  const double t2 = sim.time(), v2 = sim.particles.v[0].x;
  const double decel = (v1 - v2) / (t2 - t1);
  EXPECT_NEAR(decel, mu * g, 0.01 * mu * g);  // tolerance 1 %
  // the friction torque spins the sphere up: dw/dt = 5 mu g / (2 R)
  EXPECT_NEAR(sim.particles.w[0].y, 5.0 * mu * g / kD * t2 - 5.0 * mu * g / kD * (t1 - 0.01),
              0.05 * sim.particles.w[0].y);
}
