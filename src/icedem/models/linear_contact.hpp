// Linear spring-dashpot contact with Coulomb-capped tangential spring (physics-notes section 2).
//
// A pure law: all inputs are passed in, the only state is the tangential spring displacement xi,
// passed by reference. Used for particle-particle and particle-structure contacts alike.
#pragma once

#include <cmath>

#include "icedem/math/vec3.hpp"

namespace icedem {

struct LinearContactLaw {
  double kn = 0.0;    // normal stiffness [N/m]
  double ks = 0.0;    // tangential stiffness [N/m]
  double mu = 0.0;    // Coulomb friction coefficient [-]
  double zeta = 0.0;  // damping ratio (from the restitution coefficient) [-]

  // Returns the force on the second body ("j", the one n points to) for overlap > 0.
  //  n: unit normal from the first body to the second; overlap [m]; vrel: velocity of the second
  //  body's surface point relative to the first's at the contact point [m/s]; spin: rate at which
  //  the pair rotates about n [rad/s]; root_m: square root of the effective mass [kg^0.5] (used
  //  by the dashpot only); dt: the step [s].
  //  xi: tangential spring displacement [m], updated in place.
  [[nodiscard]] Vec3 force(const Vec3& n, double overlap, const Vec3& vrel, double spin,
                           double root_m, double dt, Vec3& xi) const {
    const double vn = dot(vrel, n);  // > 0 when separating
    const double cn = 2.0 * zeta * root_m * std::sqrt(kn);
    const double fn = std::fmax(0.0, kn * overlap - cn * vn);  // no tension
    const Vec3 vt = vrel - vn * n;
    // carry the spring with the rotating contact plane, then load it by this step's slip
    xi = follow_contact_plane(xi, n, spin * dt) + vt * dt;
    const double ct = 2.0 * zeta * root_m * std::sqrt(ks);
    Vec3 ft = -ks * xi - ct * vt;
    const double ft2 = norm2(ft);
    const double cap = mu * fn;
    if (ft2 > cap * cap) {
      ft *= cap / std::sqrt(ft2);
      xi = ks > 0.0 ? -(ft + ct * vt) / ks : Vec3{};
    }
    return fn * n + ft;
  }
};

}  // namespace icedem
