// Still water acting on a sphere: buoyancy of the submerged spherical cap and quadratic drag on
// translation and rotation relative to the water (physics-notes section 3). A pure law. With the
// solid-ice mass model a particle of the sheet stands for a vertical prism of its cell's plan area
// and the layer thickness instead: its buoyancy grows linearly with its immersion.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "icedem/math/vec3.hpp"

namespace icedem {

// T is double, or a SIMD batch of doubles (one particle per lane).
template <class T>
struct BasicWaterLoad {
  BasicVec3<T> force;   // [N]
  BasicVec3<T> moment;  // about the sphere's centre [N m]
  T submerged;          // submerged fraction of the sphere's (or prism's) volume [-]
  T volume;             // submerged volume [m^3]
};
using WaterLoad = BasicWaterLoad<double>;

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
  // t_l, the solid-ice mass model: a particle with a cell area (ParticleStore::cell_area) is a
  // vertical prism of that plan area and this height, centred on the particle [m]; 0: every
  // particle is a sphere (mass model "sphere")
  double prism_height = 0.0;
  // C_z: the water under a floating plate adds C_z rho_w V_sub to a prism's vertical mass only
  // (the plate added mass rho_w L / (2 pi) per unit area, shared by the prisms in proportion to
  // their submerged volume); applied by the Simulation [-]
  double plate_added_mass = 0.0;
  // Each piece its own (water.plate_added_mass_per_piece): l_c [m], the plate's characteristic
  // length. The prisms of a piece (particles joined by intact bonds; the Simulation finds them) of
  // plan area A carry plate_share(A) of C_z. 0: every prism carries the whole plate's.
  double plate_piece_length = 0.0;
  // the sheet's layers: a piece's plan area is its cells' area over this [-]
  double plate_layers = 1.0;

  // The share of C_z of a piece whose cells have the area `cells` [m^2]: the half-space added
  // mass of a heaving disc of the piece's plan area A, (4 / (3 pi)) rho_w a per unit area with
  // a = sqrt(A / pi), up to the plate's rho_w l_c: min(1, (4 / (3 pi)) a / l_c). 1 without a
  // piece length.
  [[nodiscard]] double plate_share(double cells) const {
    if (!(plate_piece_length > 0.0)) return 1.0;
    const double a = std::sqrt(cells / plate_layers / std::numbers::pi);
    return std::min(1.0, 4.0 / (3.0 * std::numbers::pi) * a / plate_piece_length);
  }
  // The plan area from which a piece carries the whole plate's: a = 3 pi / 4 l_c [m^2].
  [[nodiscard]] double plate_whole_area() const {
    const double a = 0.75 * std::numbers::pi * plate_piece_length;
    return std::numbers::pi * a * a;
  }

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
    if (depth <= 0.0) return {{}, {}, 0.0, 0.0};
    const double vol = cap_volume(r, depth);
    const double frac = vol / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    WaterLoad out{-density * vol * g, {}, frac, vol};
    const Vec3 u = v - current;
    out.force -= (0.5 * density * drag * std::numbers::pi * r * r * frac * norm(u)) * u;
    const double r2 = r * r;
    out.moment = -(0.5 * density * rotational_drag * r2 * r2 * r * frac * norm(w)) * w;
    return out;
  }

  // Loads on a prism of plan area `area` and height prism_height centred at `centre_z` (the
  // particle, of radius r, moving at v and spinning at w). Buoyancy rho_w g area d_sub, d_sub the
  // immersion clamped to [0, t_l], acts through the centre: the prism's centre of buoyancy lies
  // under the cell's centre, and its orientation is not modelled (the sheet's righting moment comes
  // from the different immersions of its cells). Drag on the submerged faces, the same Cd:
  // vertically on the bottom face, -1/2 rho_w Cd area |u| u_z; horizontally on a side face of the
  // cell's width sqrt(area) and the submerged depth, -1/2 rho_w Cd sqrt(area) d_sub |u| u_xy;
  // the rotational drag is the sphere's, with the prism's submerged fraction.
  [[nodiscard]] WaterLoad prism_load(double area, double r, double centre_z, const Vec3& v,
                                     const Vec3& w, const Vec3& g) const {
    const double depth = prism_immersion(centre_z);
    if (depth <= 0.0) return {{}, {}, 0.0, 0.0};
    return wet_prism_load(area, r, depth, v, w, g);
  }
  // The immersion of a prism's bottom face below the water level (negative: above it) [m].
  template <class T>
  [[nodiscard]] T prism_immersion(const T& centre_z) const {
    return level - (centre_z - 0.5 * prism_height);
  }
  // prism_load's terms at a positive immersion `depth`; the Simulation also evaluates them on
  // SIMD batches of particles (T a batch of doubles), with the same operations.
  template <class T>
  [[nodiscard]] BasicWaterLoad<T> wet_prism_load(const T& area, const T& r, const T& depth,
                                                 const BasicVec3<T>& v, const BasicVec3<T>& w,
                                                 const Vec3& g) const {
    using std::min;
    using std::sqrt;
    const T wet = min(depth, T(prism_height));
    const T vol = area * wet;
    BasicWaterLoad<T> out{-density * vol * splat<T>(g), {}, wet / prism_height, vol};
    const BasicVec3<T> u = v - splat<T>(current);
    const T c = 0.5 * density * drag * norm(u);
    const T side = c * sqrt(area) * wet, bottom = c * area;
    out.force -= BasicVec3<T>{side * u.x, side * u.y, bottom * u.z};
    const T r2 = r * r;
    out.moment = -(0.5 * density * rotational_drag * r2 * r2 * r * out.submerged * norm(w)) * w;
    return out;
  }

  // Submerged volume of a particle of radius r and cell area `area` centred at `centre_z`: its
  // prism's when prism_height > 0 and area > 0, else its sphere's cap [m^3].
  [[nodiscard]] double submerged_volume(double r, double area, double centre_z) const {
    if (prism_height > 0.0 && area > 0.0) {
      return area * std::clamp(level - (centre_z - 0.5 * prism_height), 0.0, prism_height);
    }
    return cap_volume(r, level - (centre_z - r));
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
