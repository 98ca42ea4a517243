// Unit quaternion for particle orientation (w + xi + yj + zk).
#pragma once

#include <cmath>

#include "icedem/math/vec3.hpp"

namespace icedem {

// T is double, or a SIMD batch of doubles (one particle per lane).
template <class T>
struct BasicQuat {
  T w = T(1.0), x = T(0.0), y = T(0.0), z = T(0.0);
};
using Quat = BasicQuat<double>;

template <class T>
constexpr BasicQuat<T> operator*(const BasicQuat<T>& a, const BasicQuat<T>& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

template <class T>
inline BasicQuat<T> normalized(const BasicQuat<T>& q) {
  using std::sqrt;
  const T s = 1.0 / sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

// Rotation by a small vector phi (|phi|^2 below kSmallRotation2): the series of cos(a/2) and
// sin(a/2)/a, exact to rounding for a < 1e-4.
inline constexpr double kSmallRotation2 = 1e-8;
template <class T>
inline BasicQuat<T> quat_from_small_rotation_vector(const BasicVec3<T>& phi) {
  const T a2 = norm2(phi);
  const T s = 0.5 - a2 / 48.0;
  return {1.0 - a2 / 8.0, phi.x * s, phi.y * s, phi.z * s};
}

// Rotation by the vector phi (axis phi/|phi|, angle |phi|) as a unit quaternion.
inline Quat quat_from_rotation_vector(const Vec3& phi) {
  const double a2 = norm2(phi);
  if (a2 < kSmallRotation2) return quat_from_small_rotation_vector(phi);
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
