// Automatic time step from the stiffest mode (contact plus bond, translational and rotational),
// the dashpots, and the duration of the shortest contact.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace icedem {

class Simulation;

enum class StepLimit : std::uint8_t { translation, rotation, contact_duration };

struct TimeStepEstimate {
  double dt = 0.0;            // chosen step [s]
  double critical = 0.0;      // stability limit of velocity Verlet with the dashpots [s]
  double contact_time = 0.0;  // shortest contact duration pi sqrt(m_eff / Kn) [s]
  double safety = 0.0;
  int steps_per_contact = 0;
  StepLimit limit = StepLimit::translation;
  std::uint32_t particle = 0;  // the particle with the stiffest mode
  [[nodiscard]] std::string describe() const;
};

// dt = min(safety x critical, contact_time / steps_per_contact).
//  critical: the largest natural frequency is bounded by Gershgorin's theorem on the mass-weighted
//  stiffness matrix (each degree of freedom's row: its own stiffness plus the couplings to the
//  neighbours' translations and, through the lever arm, rotations), over every bond, every
//  contact candidate, at least one particle contact per particle and one contact with the
//  stiffest structure; velocity Verlet with a dashpot of damping ratio zeta is stable for
//  omega dt <= 2 (sqrt(1 + zeta^2) - zeta), with the largest zeta of all the laws.
//  contact_time: so that a collision is resolved by enough steps for its restitution.
TimeStepEstimate auto_time_step(const Simulation& sim, double safety = 0.5,
                                int steps_per_contact = 10);

// A time step set above the stability limit (and not allowed to be).
class UnstableTimeStep : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The one place that sets a prepared simulation's step: `requested` when it is > 0, else the
// automatic one. A requested step above the stability limit throws UnstableTimeStep ("{dt} s
// exceeds this {what}'s stability limit ...") unless `allow_unstable`. Returns the estimate.
TimeStepEstimate choose_time_step(Simulation& sim, double requested, double safety,
                                  bool allow_unstable, const std::string& what);

}  // namespace icedem
