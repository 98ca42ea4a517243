// Particle state in struct-of-arrays layout.
//
// Hot arrays (position, velocity, force, ...) are read by every loop of the step and are kept
// apart, each contiguous, so that loops over particles stream through memory and vectorise. The
// array index is the particle's slot in this store; `id` is its stable identity (kept distinct so
// that particles may later be reordered or migrate between ranks without renaming them).
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "icedem/core/memory.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

// Degrees of freedom that are held at their current (prescribed) velocity.
namespace dof {
inline constexpr std::uint8_t none = 0;
inline constexpr std::uint8_t tx = 1, ty = 2, tz = 4;
inline constexpr std::uint8_t rx = 8, ry = 16, rz = 32;
inline constexpr std::uint8_t translation = tx | ty | tz;
inline constexpr std::uint8_t rotation = rx | ry | rz;
inline constexpr std::uint8_t all = translation | rotation;
}  // namespace dof

struct ParticleStore {
  // hot: read or written every step
  std::vector<Vec3> x;             // position [m]
  std::vector<Vec3> v;             // velocity [m/s]
  std::vector<Vec3> w;             // angular velocity [rad/s]
  std::vector<Vec3> f;             // force [N]
  std::vector<Vec3> torque;        // [N m]
  std::vector<Quat> q;             // orientation
  std::vector<double> r;           // radius [m]
  std::vector<double> inv_m;       // 1 / mass [1/kg]
  std::vector<double> inv_i;       // 1 / moment of inertia [1/(kg m^2)] (isotropic)
  std::vector<std::uint8_t> held;  // dof:: bit mask of held degrees of freedom
  // cold: set at creation, read for output and diagnostics
  std::vector<double> m;          // mass [kg]
  std::vector<Vec3> x0;           // position at creation [m] (for displacement output)
  std::vector<std::uint32_t> id;  // stable identity
  // plan-view area of the particle's cell of the ice sheet [m^2], set by the sheet generator
  // (lattice cell or power cell, clipped to the sheet); 0: not part of a sheet. The solid-ice
  // mass model makes the particle a prism of this area and the layer thickness.
  std::vector<double> cell_area;

  [[nodiscard]] std::size_t size() const { return x.size(); }

  // Adds a solid sphere of radius r [m] and density rho [kg/m^3] at position p; returns its index.
  // (I = 2/5 m r^2; set_mass changes both.)
  std::uint32_t add(const Vec3& p, double radius, double density) {
    const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    const double inertia = 0.4 * mass * radius * radius;
    const auto index = static_cast<std::uint32_t>(x.size());
    x.push_back(p);
    v.emplace_back();
    w.emplace_back();
    f.emplace_back();
    torque.emplace_back();
    q.emplace_back();
    r.push_back(radius);
    inv_m.push_back(1.0 / mass);
    inv_i.push_back(1.0 / inertia);
    held.push_back(dof::none);
    m.push_back(mass);
    x0.push_back(p);
    id.push_back(index);
    cell_area.push_back(0.0);
    return index;
  }

  // Gives particle k another mass [kg] and (isotropic) moment of inertia [kg m^2].
  void set_mass(std::size_t k, double mass, double inertia) {
    m[k] = mass;
    inv_m[k] = 1.0 / mass;
    inv_i[k] = 1.0 / inertia;
  }

  [[nodiscard]] double inertia(std::size_t k) const { return 1.0 / inv_i[k]; }

  // Bytes the arrays hold (221 per particle when they hold no spare capacity).
  [[nodiscard]] std::size_t memory_bytes() const {
    return held_bytes(x, v, w, f, torque, q, r, inv_m, inv_i, held, m, x0, id, cell_area);
  }
  // Gives back the spare capacity that adding one particle at a time left (Simulation::prepare).
  void release_spare_capacity() {
    release_spare(x, v, w, f, torque, q, r, inv_m, inv_i, held, m, x0, id, cell_area);
  }
};

}  // namespace icedem
