// Potyondy-Cundall parallel bond (Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41:1329;
// physics-notes section 1). A pure law: inputs are passed in, the elastic state (normal force,
// shear force, twisting and bending moment) is passed by reference and updated incrementally.
#pragma once

#include <cmath>
#include <numbers>
#include <type_traits>

#include "icedem/core/bonds.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

// T is double, or a SIMD batch of doubles (one bond per lane).
template <class T>
struct BasicBondElasticState {
  T fn;             // normal force, tension positive [N]
  BasicVec3<T> fs;  // shear force on j [N]
  T mn;             // twisting moment on j [N m]
  BasicVec3<T> ms;  // bending moment on j [N m]
};
using BondElasticState = BasicBondElasticState<double>;

template <class T>
struct BasicBondLoads {
  BasicVec3<T> force_j;   // total force on j (i receives the opposite) [N]
  BasicVec3<T> moment_j;  // bond moment on j, excluding the lever arm of force_j [N m]
};
using BondLoads = BasicBondLoads<double>;

// Upper bounds of the peak tensile and shear stress (see ParallelBondLaw::fails).
template <class T>
struct StressBounds {
  T sigma, tau;
};

// Peak stresses on the rim of the bond disc.
struct BondStress {
  double sigma;          // peak tensile stress [Pa]
  double tau;            // peak shear stress [Pa]
  double sigma_bending;  // the bending part of sigma, |Ms| Rb / I [Pa]
};

struct ParallelBondLaw {
  double kn = 0.0;       // normal stiffness Kn = kn_bar A [N/m]
  double ks = 0.0;       // shear stiffness Ks = ks_bar A [N/m]
  double sigma_c = 0.0;  // tensile strength [Pa]
  double tau_c = 0.0;    // shear strength [Pa]
  double zeta = 0.0;     // optional bond dashpot damping ratio [-]

  // Moment stiffnesses of the disc from the stiffnesses per unit area kn_bar = Kn / A and
  // ks_bar = Ks / A: bending kn_bar I = Kn Rb^2 / 4, twisting ks_bar J = Ks Rb^2 / 2 [N m/rad].
  [[nodiscard]] double bending_stiffness(double rb) const { return 0.25 * kn * rb * rb; }
  [[nodiscard]] double twisting_stiffness(double rb) const { return 0.5 * ks * rb * rb; }

  // Advances the elastic state by one step and returns the bond's loads.
  //  n: unit normal from i to j; vrel: velocity of j's material point at the bond centre relative
  //  to i's [m/s]; dw: w_j - w_i [rad/s]; spin: rate of rigid rotation of the pair about n [rad/s];
  //  rb: disc radius [m]; root_m, root_i: square roots of the pair's effective mass [kg] and
  //  moment of inertia [kg m^2] (used by the dashpot only); dt: the step [s].
  template <class T>
  [[nodiscard]] BasicBondLoads<T> update(const BasicVec3<T>& n, const BasicVec3<T>& vrel,
                                         const BasicVec3<T>& dw,
                                         const std::type_identity_t<T>& spin,
                                         const std::type_identity_t<T>& rb,
                                         const std::type_identity_t<T>& root_m,
                                         const std::type_identity_t<T>& root_i, double dt,
                                         BasicBondElasticState<T>& s) const {
    const T k_bend = 0.25 * kn * rb * rb, k_twist = 0.5 * ks * rb * rb;  // as the two above

    // rotate the stored shear quantities with the pair and into the current contact plane
    const T turn = spin * dt;
    s.fs = follow_contact_plane(s.fs, n, turn);
    s.ms = follow_contact_plane(s.ms, n, turn);

    const T vn = dot(vrel, n);  // > 0 when separating
    const BasicVec3<T> vt = vrel - vn * n;
    const T wn = dot(dw, n);
    const BasicVec3<T> ws = dw - wn * n;

    s.fn += kn * vn * dt;        // dFn = kn_bar A dUn (tension positive)
    s.fs -= (ks * dt) * vt;      // dFs = -ks_bar A dUs
    s.mn -= k_twist * wn * dt;   // dMn = -ks_bar J dtheta_n
    s.ms -= (k_bend * dt) * ws;  // dMs = -kn_bar I dtheta_s

    BasicBondLoads<T> out{-s.fn * n + s.fs, s.mn * n + s.ms};
    if (zeta > 0.0) {
      // c = 2 zeta sqrt(m k) for each of the four modes; sqrt(k_bend) = sqrt(Kn) Rb / 2 and
      // sqrt(k_twist) = sqrt(Ks) Rb / sqrt(2)
      const double skn = std::sqrt(kn), sks = std::sqrt(ks);
      const T cm = 2.0 * zeta * root_m, ci = 2.0 * zeta * root_i * rb;
      out.force_j -= cm * (skn * vn * n + sks * vt);
      out.moment_j -= ci * (sks * std::numbers::sqrt2 * 0.5 * wn * n + 0.5 * skn * ws);
    }
    return out;
  }

  // Peak rim stresses [paper Eq. 1 and 3 with the sign of Eq. 1 corrected: tension raises the
  // tensile stress]: sigma = Fn/A + |Ms| Rb / I, tau = |Fs|/A + |Mn| Rb / J, where
  // Rb / I = 4 / (pi Rb^3) and Rb / J = 2 / (pi Rb^3).
  [[nodiscard]] static BondStress stress(const BondElasticState& s, double rb) {
    const double inv_r = 1.0 / rb;
    const double inv_a = inv_r * inv_r * std::numbers::inv_pi;
    const double bending = 4.0 * inv_a * inv_r * norm(s.ms);
    return {s.fn * inv_a + bending, norm(s.fs) * inv_a + 2.0 * inv_a * inv_r * std::fabs(s.mn),
            bending};
  }

  // The cheap bounds of the failure check: |v| <= |vx| + |vy| + |vz|.
  template <class T>
  [[nodiscard]] static StressBounds<T> stress_bounds(const BasicBondElasticState<T>& s,
                                                     const std::type_identity_t<T>& rb) {
    using std::abs;
    const T inv_r = 1.0 / rb;
    const T inv_a = inv_r * inv_r * std::numbers::inv_pi;
    auto l1 = [](const BasicVec3<T>& v) { return abs(v.x) + abs(v.y) + abs(v.z); };
    return {s.fn * inv_a + 4.0 * inv_a * inv_r * l1(s.ms),
            l1(s.fs) * inv_a + 2.0 * inv_a * inv_r * abs(s.mn)};
  }

  // Failure criterion; returns true and the mode when either strength, scaled by the bond's
  // strength factor (BondStore::strength), is reached. The cheap bounds rule out failure for most
  // bonds without a square root.
  [[nodiscard]] bool fails(const BondElasticState& s, double rb, BondStress& st, BreakMode& mode,
                           double factor = 1.0) const {
    const double sigma_c_b = sigma_c * factor, tau_c_b = tau_c * factor;  // exact for factor 1
    const StressBounds<double> bound = stress_bounds(s, rb);
    const double sigma_bound = bound.sigma, tau_bound = bound.tau;
    if (sigma_bound < sigma_c_b && tau_bound < tau_c_b) return false;
    st = stress(s, rb);
    const double rt = st.sigma / sigma_c_b, rs = st.tau / tau_c_b;
    if (rt < 1.0 && rs < 1.0) return false;
    mode = rt >= rs ? BreakMode::tension : BreakMode::shear;
    return true;
  }
};

}  // namespace icedem
