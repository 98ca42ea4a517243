// Linear spring-dashpot contact with Coulomb-capped tangential spring (physics-notes section 2).
//
// A pure law: all inputs are passed in, the only state is the tangential spring displacement xi,
// passed by reference. Used for particle-particle and particle-structure contacts alike.
#pragma once

#include <cmath>
#include <type_traits>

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
  //  T is double, or a SIMD batch of doubles (one pair per lane).
  template <class T>
  [[nodiscard]] BasicVec3<T> force(const BasicVec3<T>& n, const std::type_identity_t<T>& overlap,
                                   const BasicVec3<T>& vrel, const std::type_identity_t<T>& spin,
                                   const std::type_identity_t<T>& root_m, double dt,
                                   BasicVec3<T>& xi) const {
    using std::fmax;
    using std::sqrt;
    const T vn = dot(vrel, n);  // > 0 when separating
    const T cn = 2.0 * zeta * root_m * std::sqrt(kn);
    const T fn = fmax(T(0.0), kn * overlap - cn * vn);  // no tension
    const BasicVec3<T> vt = vrel - vn * n;
    // carry the spring with the rotating contact plane, then load it by this step's slip
    xi = follow_contact_plane(xi, n, spin * dt) + vt * dt;
    const T ct = 2.0 * zeta * root_m * std::sqrt(ks);
    BasicVec3<T> ft = -ks * xi - ct * vt;
    const T ft2 = norm2(ft);
    const T cap = mu * fn;
    if constexpr (std::is_same_v<T, double>) {
      if (ft2 > cap * cap) {
        ft *= cap / std::sqrt(ft2);
        xi = ks > 0.0 ? -(ft + ct * vt) / ks : Vec3{};
      }
    } else {
      // a batch takes both branches and chooses lane by lane (same operations, same results)
      const auto slip = ft2 > cap * cap;
      const BasicVec3<T> capped = ft * (cap / sqrt(ft2));
      const BasicVec3<T> xi_slip = ks > 0.0 ? -(capped + ct * vt) / T(ks) : BasicVec3<T>{};
      ft = select(slip, capped, ft);
      xi = select(slip, xi_slip, xi);
    }
    return fn * n + ft;
  }
};

}  // namespace icedem
