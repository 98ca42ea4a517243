// Unit quaternion for particle orientation (w + xi + yj + zk).
#pragma once

#include <cmath>

#include "icedem/math/vec3.hpp"

namespace icedem {

struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

constexpr Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quat normalized(const Quat& q) {
  const double s = 1.0 / std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

// Rotation by the vector phi (axis phi/|phi|, angle |phi|) as a unit quaternion.
inline Quat quat_from_rotation_vector(const Vec3& phi) {
  const double a2 = norm2(phi);
  if (a2 < 1e-8) {
    // series of cos(a/2) and sin(a/2)/a, exact to rounding for a < 1e-4
    return {1.0 - a2 / 8.0, phi.x * (0.5 - a2 / 48.0), phi.y * (0.5 - a2 / 48.0),
            phi.z * (0.5 - a2 / 48.0)};
  }
  const double angle = std::sqrt(a2);
  const double s = std::sin(0.5 * angle) / angle;
  return {std::cos(0.5 * angle), phi.x * s, phi.y * s, phi.z * s};
}

// Rotates the vector v by the unit quaternion q.
constexpr Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}

}  // namespace icedem
