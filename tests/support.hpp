// Small scenes shared by the tests.
#pragma once

#include <memory>

#include "icedem/core/simulation.hpp"

namespace icedem::testing {

inline constexpr double kD = 0.032;    // particle diameter [m]
inline constexpr double kRho = 920.0;  // ice density [kg/m^3]

// Two spheres of diameter kD on the x axis, centre distance `distance`, no gravity.
inline std::unique_ptr<Simulation> two_spheres(const SimulationParams& prm, double distance,
                                               bool bonded) {
  auto sim = std::make_unique<Simulation>(prm);
  sim->particles.add({0.0, 0.0, 0.0}, 0.5 * kD, kRho);
  sim->particles.add({distance, 0.0, 0.0}, 0.5 * kD, kRho);
  if (bonded) sim->bonds.add(0, 1, 0.5 * kD);
  return sim;
}

inline SimulationParams no_gravity(SimulationParams p = {}) {
  p.gravity = {};
  return p;
}

}  // namespace icedem::testing
