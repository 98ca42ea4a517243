// A structure on springs: one degree of freedom per axis, each a mass on a spring and a viscous
// dashpot (natural frequency f, damping ratio zeta), moved by the load the ice exerts on it
// relative to its mount, which keeps its prescribed motion:
//   m u'' + c u' + k u = F(t),  k = m (2 pi f)^2,  c = 2 zeta m (2 pi f)   (per axis)
// Integrated in the particles' time step by velocity Verlet (kick-drift-kick: symplectic, so that
// the undamped energy stays within O(dt^2) of its start for any run length), the dashpot taken
// implicitly in the closing half kick. The work of the load, the elastic and kinetic energies and
// the energy the dashpot took are kept (trapezoidal in time), so that their balance can be
// checked: work = kinetic + elastic + damping loss.
#pragma once

#include "icedem/math/vec3.hpp"

namespace icedem {

struct SpringMount {
  double mass = 0.0;   // [kg]; 0: no mount (the structure moves as prescribed)
  Vec3 frequency;      // natural frequency per axis [Hz]; 0: held along that axis
  Vec3 damping_ratio;  // per axis [-]
  // state, relative to the mount (the structure's position is the mount's + u)
  Vec3 u, v, a;               // displacement [m], velocity [m/s], acceleration [m/s^2]
  Vec3 last_force;            // the load of the last step [N]
  double work = 0.0;          // of the load on the structure's motion relative to the mount [J]
  double damping_loss = 0.0;  // taken by the dashpots [J]

  [[nodiscard]] bool active() const { return mass > 0.0; }
  [[nodiscard]] Vec3 stiffness() const;         // k per axis [N/m]
  [[nodiscard]] Vec3 dashpot() const;           // c per axis [N s/m]
  [[nodiscard]] double kinetic_energy() const;  // [J]
  [[nodiscard]] double elastic_energy() const;  // [J]

  // The acceleration under the load `force` at the present u and v (at the start of a run).
  void start(const Vec3& force);
  // First half of a step: v += a dt / 2, u += v dt (held axes stay at 0).
  void kick_drift(double dt);
  // Second half, with the load at the new position: a = (F - k u - c v) / m, v += a dt / 2 (the
  // dashpot's c v at the step's end, solved for), and the energy books.
  void kick(const Vec3& force, double dt);
};

}  // namespace icedem
