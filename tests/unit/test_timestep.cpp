#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "icedem/core/timestep.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

TEST(TimeStep, BondedPairBoundIsTheExactPairFrequency) {
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, 2.5e5, 0.2, 0.0};
  prm.bond = {2.5e6, 2.5e5, 1e30, 1e30, 0.0};
  auto sim = two_spheres(prm, kD, true);
  sim->prepare();
  const TimeStepEstimate est = auto_time_step(*sim, 0.5);
  // compressed pair: bond and contact springs in parallel, omega^2 = 2 (2 Kn) / m exactly
  const double m = sim->particles.m[0];
  EXPECT_NEAR(est.critical, 2.0 / std::sqrt(4.0 * 2.5e6 / m), 1e-12);
  EXPECT_FALSE(est.rotational);
  EXPECT_DOUBLE_EQ(est.dt, 0.5 * est.critical);
  EXPECT_DOUBLE_EQ(sim->dt(), est.dt);  // prepare() chose it
  EXPECT_NE(est.describe().find("translational"), std::string::npos);
}

TEST(TimeStep, ChosenStepIsStableAndTwiceCriticalIsNot) {
  auto energy_growth = [](double factor) {
    SimulationParams prm = no_gravity();
    prm.contact = {2.5e6, 2.5e5, 0.2, 0.0};
    prm.bond = {2.5e6, 2.5e5, 1e30, 1e30, 0.0};
    auto sim = two_spheres(prm, kD, true);
    sim->particles.v[1] = {1e-3, 0.0, 0.0};
    sim->prepare();
    sim->set_dt(factor * auto_time_step(*sim, 1.0).critical);
    const double e0 = sim->energies().total();
    double worst = 1.0;
    for (int s = 0; s < 20000; ++s) {
      sim->step();
      worst = std::max(worst, sim->energies().total() / e0);
    }
    return worst;
  };
  // Verlet's energy error stays bounded below the critical step: at omega dt = 1 (safety 0.5)
  // the energy oscillates by at most 1 / (1 - (omega dt / 2)^2) - 1 = 33 %; beyond it, it grows.
  EXPECT_LT(energy_growth(0.5), 1.34);
  EXPECT_GT(energy_growth(2.0), 1e3);
}

TEST(TimeStep, NonFiniteStateStopsTheRunNamingStepAndParticle) {
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, 2.5e5, 0.2, 0.0};
  prm.bond = {2.5e6, 2.5e5, 1e30, 1e30, 0.0};
  auto sim = two_spheres(prm, kD, true);
  sim->prepare();
  for (int s = 0; s < 10; ++s) sim->step();
  sim->particles.v[1].y = std::numeric_limits<double>::quiet_NaN();  // as a blow-up leaves it
  try {
    sim->step();
    FAIL() << "the run should have stopped";
  } catch (const NonFiniteState& e) {
    EXPECT_EQ(e.step(), 11u);
    EXPECT_LE(e.particle(), 1u);  // the bond has carried the NaN to particle 0 as well
    const std::string what = e.what();
    EXPECT_NE(what.find("step 11"), std::string::npos) << what;
    EXPECT_NE(what.find("particle " + std::to_string(e.particle())), std::string::npos) << what;
    EXPECT_NE(what.find("try"), std::string::npos) << what;  // suggests a time step
  }
}
