// Potyondy-Cundall parallel bond (Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41:1329;
// physics-notes section 1). A pure law: inputs are passed in, the elastic state (normal force,
// shear force, twisting and bending moment) is passed by reference and updated incrementally.
#pragma once

#include <cmath>
#include <numbers>

#include "icedem/core/bonds.hpp"
#include "icedem/core/vec3.hpp"

namespace icedem {

// Section properties of a bond disc of radius rb [paper Eq. 2].
struct BondSection {
  double area;     // A = pi Rb^2 [m^2]
  double inertia;  // I = pi Rb^4 / 4 [m^4]
  double polar;    // J = pi Rb^4 / 2 [m^4]
  static BondSection of(double rb) {
    const double a = std::numbers::pi * rb * rb;
    return {a, 0.25 * a * rb * rb, 0.5 * a * rb * rb};
  }
};

struct BondElasticState {
  double fn;  // normal force, tension positive [N]
  Vec3 fs;    // shear force on j [N]
  double mn;  // twisting moment on j [N m]
  Vec3 ms;    // bending moment on j [N m]
};

struct BondLoads {
  Vec3 force_j;   // total force on j (i receives the opposite) [N]
  Vec3 moment_j;  // bond moment on j, excluding the lever arm of force_j [N m]
  double sigma;   // peak tensile stress on the disc rim [Pa]
  double tau;     // peak shear stress on the disc rim [Pa]
};

struct ParallelBondLaw {
  double kn = 0.0;       // normal stiffness Kn = kn_bar A [N/m]
  double ks = 0.0;       // shear stiffness Ks = ks_bar A [N/m]
  double sigma_c = 0.0;  // tensile strength [Pa]
  double tau_c = 0.0;    // shear strength [Pa]
  double zeta = 0.0;     // optional bond dashpot damping ratio [-]

  // Advances the elastic state by one step and returns the bond's loads.
  //  n: unit normal from i to j; vrel: velocity of j's material point at the bond centre relative
  //  to i's [m/s]; dw: w_j - w_i [rad/s]; spin: rate of rigid rotation of the pair about n [rad/s];
  //  m_eff [kg] and i_eff [kg m^2]: effective mass and moment of inertia (for the dashpot).
  [[nodiscard]] BondLoads update(const Vec3& n, const Vec3& vrel, const Vec3& dw, double spin,
                                 double rb, double m_eff, double i_eff, double dt,
                                 BondElasticState& s) const {
    const BondSection sec = BondSection::of(rb);
    // Stiffnesses per unit area (kn_bar = Kn / A) give the moment stiffnesses of the disc.
    const double kn_bar = kn / sec.area, ks_bar = ks / sec.area;
    const double k_bend = kn_bar * sec.inertia, k_twist = ks_bar * sec.polar;

    // rotate the stored shear quantities with the pair and into the current contact plane
    const double turn = spin * dt;
    s.fs = rotate_into_plane(s.fs + turn * cross(n, s.fs), n);
    s.ms = rotate_into_plane(s.ms + turn * cross(n, s.ms), n);

    const double vn = dot(vrel, n);  // > 0 when separating
    const Vec3 vt = vrel - vn * n;
    const double wn = dot(dw, n);
    const Vec3 ws = dw - wn * n;

    s.fn += kn * vn * dt;        // dFn = kn_bar A dUn (tension positive)
    s.fs -= (ks * dt) * vt;      // dFs = -ks_bar A dUs
    s.mn -= k_twist * wn * dt;   // dMn = -ks_bar J dtheta_n
    s.ms -= (k_bend * dt) * ws;  // dMs = -kn_bar I dtheta_s

    BondLoads out{};
    out.force_j = -s.fn * n + s.fs;
    out.moment_j = s.mn * n + s.ms;
    if (zeta > 0.0) {
      const double rm = std::sqrt(m_eff), ri = std::sqrt(i_eff);
      out.force_j -= (2.0 * zeta * rm) * (std::sqrt(kn) * vn * n + std::sqrt(ks) * vt);
      out.moment_j -= (2.0 * zeta * ri) * (std::sqrt(k_twist) * wn * n + std::sqrt(k_bend) * ws);
    }
    // Peak rim stresses [paper Eq. 1 and 3 with the sign of Eq. 1 corrected: tension raises the
    // tensile stress]: sigma = Fn/A + |Ms| Rb / I, tau = |Fs|/A + |Mn| Rb / J.
    out.sigma = s.fn / sec.area + norm(s.ms) * rb / sec.inertia;
    out.tau = norm(s.fs) / sec.area + std::fabs(s.mn) * rb / sec.polar;
    return out;
  }

  // Failure criterion; returns true and the mode when either strength is reached.
  [[nodiscard]] bool fails(const BondLoads& l, BreakMode& mode) const {
    const double rt = l.sigma / sigma_c, rs = l.tau / tau_c;
    if (rt < 1.0 && rs < 1.0) return false;
    mode = rt >= rs ? BreakMode::tension : BreakMode::shear;
    return true;
  }
};

}  // namespace icedem
