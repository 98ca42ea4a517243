// Automatic time step from the stiffest translational and rotational mode.
#pragma once

#include <cstdint>
#include <string>

namespace icedem {

class Simulation;

struct TimeStepEstimate {
  double dt = 0.0;        // chosen step: safety x critical [s]
  double critical = 0.0;  // 2 / omega_max [s]
  double safety = 0.0;
  bool rotational = false;     // the limiting mode is rotational
  std::uint32_t particle = 0;  // the particle with the stiffest mode
  [[nodiscard]] std::string describe() const;
};

// Upper bound on each particle's highest natural frequency by Gershgorin's theorem: a particle of
// mass m tied by springs of total stiffness K to neighbours that may move against it has
// omega^2 <= 2 K / m. K sums, over its bonds and current contact candidates, the larger of the
// normal and shear stiffness (plus, for rotation, the bending/twisting stiffness and the shear
// stiffness times the squared lever arm), and one contact with the stiffest structure.
TimeStepEstimate auto_time_step(const Simulation& sim, double safety = 0.5);

}  // namespace icedem
