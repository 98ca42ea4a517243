// Still water acting on a sphere: buoyancy of the submerged spherical cap and quadratic drag on
// translation and rotation relative to the water (physics-notes section 3). A pure law.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "icedem/math/vec3.hpp"

namespace icedem {

struct WaterLoad {
  Vec3 force;        // [N]
  Vec3 moment;       // about the sphere's centre [N m]
  double submerged;  // submerged fraction of the sphere's volume [-]
};

struct WaterLaw {
  double density = 1000.0;        // rho_w [kg/m^3]
  double level = 0.0;             // elevation of the still water surface [m]
  double drag = 0.4;              // Cd, translational drag coefficient [-]
  double rotational_drag = 0.01;  // Cm, rotational drag coefficient [-]
  Vec3 current;                   // water velocity [m/s]
  // Ca: the water moved with an accelerating sphere adds Ca rho_w V_sub to its translational
  // mass (0.5 for a fully submerged sphere in unbounded potential flow) [-]; applied by the
  // Simulation, which knows the total load
  double added_mass = 0.0;

  // Volume of the cap of a sphere of radius r immersed to depth d in [0, 2r]: pi d^2 (3r - d) / 3.
  static double cap_volume(double r, double d) {
    d = std::clamp(d, 0.0, 2.0 * r);
    return std::numbers::pi * d * d * (3.0 * r - d) / 3.0;
  }

  // Loads on a sphere of radius r centred at z-elevation `centre_z` moving at v, spinning at w,
  // under gravity g (buoyancy acts against it). The centre of buoyancy lies on the vertical
  // through the centre, so for vertical gravity buoyancy has no moment about the centre.
  // Drag acts on the submerged part: projected area A_sub = pi r^2 x submerged fraction,
  // F = -1/2 rho_w Cd A_sub |u| u with u = v - current; M = -1/2 rho_w Cm r^5 f |w| w.
  [[nodiscard]] WaterLoad load(double r, double centre_z, const Vec3& v, const Vec3& w,
                               const Vec3& g) const {
    const double depth = level - (centre_z - r);
    if (depth <= 0.0) return {{}, {}, 0.0};
    const double vol = cap_volume(r, depth);
    const double frac = vol / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    WaterLoad out{-density * vol * g, {}, frac};
    const Vec3 u = v - current;
    out.force -= (0.5 * density * drag * std::numbers::pi * r * r * frac * norm(u)) * u;
    const double r2 = r * r;
    out.moment = -(0.5 * density * rotational_drag * r2 * r2 * r * frac * norm(w)) * w;
    return out;
  }
};

// Draft (immersion depth) of a sphere of radius r and density rho floating in water of density
// rho_w > rho: the depth whose cap volume displaces the sphere's weight (bisection).
inline double floating_draft(double r, double rho, double rho_w) {
  const double target = rho / rho_w * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  double lo = 0.0, hi = 2.0 * r;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (WaterLaw::cap_volume(r, mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace icedem
