// Small scenes shared by the tests.
#pragma once

#include <omp.h>

#include <memory>

#include "icedem/core/parallel.hpp"
#include "icedem/engine/simulation.hpp"

namespace icedem::testing {

// A small cone scenario read by the scenario tests: a 0.6 m x 0.4 m sheet of one 32 mm layer
// against a 0.2 m cone, 0.01 s.
inline constexpr const char* kSmallConeToml = R"([ice]
length = 0.6
width = 0.4
thickness = "32 mm"
particle_diameter = 0.032
[bond]
strength = "160 kPa"
[structure]
kind = "cone"
waterline_diameter = 0.2
top_diameter = 0.08
velocity = 0.2
[run]
duration = 0.01
)";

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

// Runs with the small-scene serial cut-off disabled, so that the loops really are threaded.
struct ForceParallel {
  std::size_t saved = parallel_min_items();
  ForceParallel() { set_parallel_min_items(0); }
  ~ForceParallel() {
    set_parallel_min_items(saved);
    omp_set_num_threads(omp_get_num_procs());
  }
};

}  // namespace icedem::testing
