// Potyondy-Cundall parallel bond (Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41:1329;
// physics-notes section 1). A pure law: inputs are passed in, the elastic state (normal force,
// shear force, twisting and bending moment) is passed by reference and updated incrementally.
#pragma once

#include <cmath>
#include <numbers>

#include "icedem/core/bonds.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

struct BondElasticState {
  double fn;  // normal force, tension positive [N]
  Vec3 fs;    // shear force on j [N]
  double mn;  // twisting moment on j [N m]
  Vec3 ms;    // bending moment on j [N m]
};

struct BondLoads {
  Vec3 force_j;   // total force on j (i receives the opposite) [N]
  Vec3 moment_j;  // bond moment on j, excluding the lever arm of force_j [N m]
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
  [[nodiscard]] BondLoads update(const Vec3& n, const Vec3& vrel, const Vec3& dw, double spin,
                                 double rb, double root_m, double root_i, double dt,
                                 BondElasticState& s) const {
    const double k_bend = bending_stiffness(rb), k_twist = twisting_stiffness(rb);

    // rotate the stored shear quantities with the pair and into the current contact plane
    const double turn = spin * dt;
    s.fs = follow_contact_plane(s.fs, n, turn);
    s.ms = follow_contact_plane(s.ms, n, turn);

    const double vn = dot(vrel, n);  // > 0 when separating
    const Vec3 vt = vrel - vn * n;
    const double wn = dot(dw, n);
    const Vec3 ws = dw - wn * n;

    s.fn += kn * vn * dt;        // dFn = kn_bar A dUn (tension positive)
    s.fs -= (ks * dt) * vt;      // dFs = -ks_bar A dUs
    s.mn -= k_twist * wn * dt;   // dMn = -ks_bar J dtheta_n
    s.ms -= (k_bend * dt) * ws;  // dMs = -kn_bar I dtheta_s

    BondLoads out{-s.fn * n + s.fs, s.mn * n + s.ms};
    if (zeta > 0.0) {
      // c = 2 zeta sqrt(m k) for each of the four modes; sqrt(k_bend) = sqrt(Kn) Rb / 2 and
      // sqrt(k_twist) = sqrt(Ks) Rb / sqrt(2)
      const double skn = std::sqrt(kn), sks = std::sqrt(ks);
      const double cm = 2.0 * zeta * root_m, ci = 2.0 * zeta * root_i * rb;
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

  // Failure criterion; returns true and the mode when either strength, scaled by the bond's
  // strength factor (BondStore::strength), is reached. The cheap bound |v| <= |vx| + |vy| + |vz|
  // rules out failure for most bonds without a square root.
  [[nodiscard]] bool fails(const BondElasticState& s, double rb, BondStress& st, BreakMode& mode,
                           double factor = 1.0) const {
    const double sigma_c_b = sigma_c * factor, tau_c_b = tau_c * factor;  // exact for factor 1
    const double inv_r = 1.0 / rb;
    const double inv_a = inv_r * inv_r * std::numbers::inv_pi;
    auto l1 = [](const Vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); };
    const double sigma_bound = s.fn * inv_a + 4.0 * inv_a * inv_r * l1(s.ms);
    const double tau_bound = l1(s.fs) * inv_a + 2.0 * inv_a * inv_r * std::fabs(s.mn);
    if (sigma_bound < sigma_c_b && tau_bound < tau_c_b) return false;
    st = stress(s, rb);
    const double rt = st.sigma / sigma_c_b, rs = st.tau / tau_c_b;
    if (rt < 1.0 && rs < 1.0) return false;
    mode = rt >= rs ? BreakMode::tension : BreakMode::shear;
    return true;
  }
};

}  // namespace icedem
