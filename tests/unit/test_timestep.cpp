#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "icedem/engine/timestep.hpp"
#include "icedem/models/damping.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {
// Two touching spheres joined by an unbreakable, undamped bond, no gravity.
std::unique_ptr<Simulation> touching_bonded_pair() {
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, 2.5e5, 0.2, 0.0};
  prm.bond = {2.5e6, 2.5e5, 1e30, 1e30, 0.0};
  return two_spheres(prm, kD, true);
}

// Largest ratio E(t) / E(0) over `steps` steps of an undamped compressed bonded pair with a
// spin and a shear, integrated at `factor` x the stability limit.
double energy_growth(double ks_over_kn, double factor, int steps = 20000) {
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, ks_over_kn * 2.5e6, 10.0, 0.0};
  prm.bond = {2.5e6, ks_over_kn * 2.5e6, 1e30, 1e30, 0.0};
  auto sim = two_spheres(prm, 0.999 * kD, true);  // overlapping: contact spring active too
  sim->particles.v[1] = {1e-3, 2e-3, -1e-3};
  sim->particles.w[0] = {0.3, -0.2, 0.1};
  sim->prepare();
  sim->set_dt(factor * auto_time_step(*sim, 1.0, 0).critical);
  const double e0 = sim->energies().total();
  double worst = 1.0;
  for (int s = 0; s < steps; ++s) {
    sim->step();
    worst = std::max(worst, sim->energies().total() / e0);
  }
  return worst;
}
}  // namespace

TEST(TimeStep, StabilityLimitIsABoundForAnyShearStiffness) {
  // Gershgorin's bound must hold whatever Ks / Kn: just below it, energy stays bounded (Verlet's
  // energy error oscillates by at most 1 / (1 - (omega dt / 2)^2) - 1, below 2 here); far above
  // the true limit it grows without bound.
  for (double ratio : {0.1, 0.5, 1.0}) {
    EXPECT_LT(energy_growth(ratio, 0.95), 2.0) << "Ks / Kn = " << ratio;
  }
  EXPECT_GT(energy_growth(0.1, 4.0, 2000), 1e3);
}

TEST(TimeStep, DampedImpactsAtTheAutomaticStepNeverGainEnergy) {
  // heavy damping narrows velocity Verlet's stability range to omega dt <= 2 (sqrt(1 + z^2) - z)
  for (double e : {0.05, 0.1, 0.3, 0.9}) {
    SimulationParams prm = no_gravity();
    prm.contact = {2.5e6, 2.5e5, 0.3, damping_ratio_from_restitution(e)};
    // two spheres far apart: no candidate contact yet, yet the step must resolve their collision
    auto sim = two_spheres(prm, 0.2, false);
    sim->particles.v[0] = {1.0, 0.0, 0.0};
    sim->prepare();
    const TimeStepEstimate est = auto_time_step(*sim);
    // the shortest contact in closed form, pi sqrt(m_eff / Kn) with m_eff = m / 2, and the rule
    // dt = min(safety x critical, contact time / 10) with the default safety 0.5
    const double contact_time = std::numbers::pi * std::sqrt(0.5 * sim->particles.m[0] / 2.5e6);
    EXPECT_NEAR(est.contact_time, contact_time, 1e-12 * contact_time);
    EXPECT_DOUBLE_EQ(sim->dt(), std::min(0.5 * est.critical, contact_time / 10.0));
    EXPECT_LE(est.dt, est.contact_time / 10.0);
    for (int s = 0; s < 40000; ++s) sim->step();
    const double rebound = sim->particles.v[1].x - sim->particles.v[0].x;  // approach was 1 m/s
    EXPECT_GT(rebound, 0.0) << "e = " << e;
    EXPECT_LT(rebound, e) << "e = " << e;  // dissipates at least what was asked: never unstable
    // At 10 steps per contact the restitution is resolved to about 10 % for e >= 0.3 (measured:
    // -9.4 % for e = 0.3 at this impact speed, -1.2 % at 0.2 m/s); heavily damped contacts
    // (e <= 0.1) come out markedly more dissipative (docs/models.md has the table).
    if (e >= 0.3) {
      EXPECT_NEAR(rebound, e, 0.1 * e) << "e = " << e;
    }
  }
}

TEST(TimeStep, DescribesTheLimit) {
  auto sim = touching_bonded_pair();
  sim->prepare();
  const TimeStepEstimate stable = auto_time_step(*sim, 0.5, 0);
  EXPECT_EQ(stable.limit, StepLimit::translation);
  EXPECT_DOUBLE_EQ(stable.dt, 0.5 * stable.critical);
  EXPECT_NE(stable.describe().find("translational stability"), std::string::npos);
  const TimeStepEstimate resolved = auto_time_step(*sim, 0.5, 100);
  EXPECT_EQ(resolved.limit, StepLimit::contact_duration);
  // pi sqrt(m_eff / Kn) with m_eff = m / 2
  EXPECT_NEAR(resolved.contact_time,
              std::numbers::pi * std::sqrt(0.5 * sim->particles.m[0] / 2.5e6), 1e-15);
  EXPECT_DOUBLE_EQ(resolved.dt, resolved.contact_time / 100.0);
}

TEST(TimeStep, NonFiniteStateStopsTheRunNamingStepAndParticle) {
  // two spheres far apart: the NaN stays in the particle it was put in
  auto apart = two_spheres(no_gravity(), 0.2, false);
  apart->prepare();
  for (int s = 0; s < 10; ++s) apart->step();
  apart->particles.v[1].y = std::numeric_limits<double>::quiet_NaN();  // as a blow-up leaves it
  try {
    apart->step();
    FAIL() << "the run should have stopped";
  } catch (const NonFiniteState& e) {
    EXPECT_EQ(e.step(), 11u);
    EXPECT_EQ(e.particle(), 1u);
    const std::string what = e.what();
    EXPECT_NE(what.find("step 11"), std::string::npos) << what;
    EXPECT_NE(what.find("particle 1 (1 particle(s) in all)"), std::string::npos) << what;
    EXPECT_NE(what.find("try"), std::string::npos) << what;  // suggests a time step
  }
  // joined by a bond, which carries the NaN to particle 0: the first one by index is named
  auto sim = touching_bonded_pair();
  sim->prepare();
  for (int s = 0; s < 10; ++s) sim->step();
  sim->particles.v[1].y = std::numeric_limits<double>::quiet_NaN();
  try {
    sim->step();
    FAIL() << "the run should have stopped";
  } catch (const NonFiniteState& e) {
    EXPECT_EQ(e.step(), 11u);
    EXPECT_EQ(e.particle(), 0u);
    const std::string what = e.what();
    EXPECT_NE(what.find("particle 0 (2 particle(s) in all)"), std::string::npos) << what;
  }
  // an infinite position makes the drift's displacement infinite and asks for a neighbour
  // rebuild, whose cell grid it would make unbounded: the rebuild stops the run first
  auto far = two_spheres(no_gravity(), 0.2, false);
  far->prepare();
  for (int s = 0; s < 10; ++s) far->step();
  far->particles.x[1].x = std::numeric_limits<double>::infinity();
  try {
    far->step();
    FAIL() << "the run should have stopped";
  } catch (const NonFiniteState& e) {
    EXPECT_EQ(e.step(), 11u);
    EXPECT_EQ(e.particle(), 1u);
  }
}

TEST(TimeStep, ChooseTimeStepSetsTheAutomaticOrTheRequestedStep) {
  // automatic: the estimate's step
  auto a = touching_bonded_pair();
  const TimeStepEstimate est = choose_time_step(*a, 0.0, 0.5, false, "model");
  EXPECT_DOUBLE_EQ(a->dt(), est.dt);
  EXPECT_GT(est.critical, est.dt);
  // requested below the limit: used as it is
  auto b = touching_bonded_pair();
  (void)choose_time_step(*b, 0.5 * est.critical, 0.5, false, "model");
  EXPECT_DOUBLE_EQ(b->dt(), 0.5 * est.critical);
  // above the limit: refused, naming what was asked, the limit and the automatic choice
  auto c = touching_bonded_pair();
  try {
    (void)choose_time_step(*c, 3.0 * est.critical, 0.5, false, "beam");
    FAIL() << "a step above the stability limit was accepted";
  } catch (const UnstableTimeStep& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exceeds this beam's stability limit"), std::string::npos) << what;
    EXPECT_NE(what.find(fmt::format("{:.4g} s", est.critical)), std::string::npos) << what;
  }
  // ... unless allowed
  auto d = touching_bonded_pair();
  (void)choose_time_step(*d, 3.0 * est.critical, 0.5, true, "beam");
  EXPECT_DOUBLE_EQ(d->dt(), 3.0 * est.critical);
}
