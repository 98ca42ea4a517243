#include "icedem/models/spring_mount.hpp"

#include <array>
#include <numbers>

namespace icedem {

namespace {
constexpr std::array<double Vec3::*, 3> axes{&Vec3::x, &Vec3::y, &Vec3::z};
constexpr double two_pi = 2.0 * std::numbers::pi;
}  // namespace

Vec3 SpringMount::stiffness() const {
  Vec3 k;
  for (auto c : axes) k.*c = mass * (two_pi * frequency.*c) * (two_pi * frequency.*c);
  return k;
}

Vec3 SpringMount::dashpot() const {
  Vec3 d;
  for (auto c : axes) d.*c = 2.0 * damping_ratio.*c * mass * two_pi * frequency.*c;
  return d;
}

double SpringMount::kinetic_energy() const { return 0.5 * mass * dot(v, v); }

double SpringMount::elastic_energy() const {
  const Vec3 k = stiffness();
  double e = 0.0;
  for (auto c : axes) e += 0.5 * k.*c * u.*c * u.*c;
  return e;
}

void SpringMount::start(const Vec3& force) {
  const Vec3 k = stiffness(), d = dashpot();
  for (auto c : axes) {
    a.*c = frequency.*c > 0.0 ? (force.*c - k.*c * u.*c - d.*c * v.*c) / mass : 0.0;
  }
  last_force = force;
}

void SpringMount::kick_drift(double dt) {
  for (auto c : axes) {
    if (!(frequency.*c > 0.0)) continue;
    v.*c += 0.5 * dt * a.*c;
    u.*c += dt * v.*c;
  }
}

void SpringMount::kick(const Vec3& force, double dt) {
  const Vec3 k = stiffness(), d = dashpot();
  for (auto c : axes) {
    if (!(frequency.*c > 0.0)) continue;
    const double half = v.*c;  // v(t + dt / 2)
    const double v_start = half - 0.5 * dt * a.*c;
    // v(t + dt) = half + dt / 2 (F - k u - c v(t + dt)) / m, for v(t + dt)
    const double end =
        (half + 0.5 * dt * (force.*c - k.*c * u.*c) / mass) / (1.0 + 0.5 * dt * d.*c / mass);
    a.*c = (force.*c - k.*c * u.*c - d.*c * end) / mass;
    v.*c = end;
    // the books, trapezoidal over the step: the load's work on the displacement dt v(t + dt/2),
    // the dashpot's loss c v^2 dt
    work += 0.5 * (last_force.*c + force.*c) * dt * half;
    damping_loss += 0.5 * d.*c * (v_start * v_start + end * end) * dt;
  }
  last_force = force;
}

}  // namespace icedem
