// Three-component vector of doubles used for positions, velocities, forces and moments (SI units).
#pragma once

#include <cmath>

namespace icedem {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr double operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr double& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }
constexpr bool operator==(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(const Vec3& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(norm2(a)); }
inline bool is_finite(const Vec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// Component of a perpendicular to the unit vector n.
constexpr Vec3 tangential_part(const Vec3& a, const Vec3& n) { return a - dot(a, n) * n; }

// Carries a stored shear vector with the contact: turns it by the angle `turn` about the unit
// normal n (the pair's rigid spin over the step), projects it onto the plane normal to n and
// restores its length (Potyondy & Cundall 2004: stored shear quantities follow the contact plane).
inline Vec3 follow_contact_plane(const Vec3& a, const Vec3& n, double turn = 0.0) {
  const double before = norm2(a);
  if (before == 0.0) return a;
  Vec3 t = a + turn * cross(n, a);
  t -= dot(t, n) * n;
  const double after = norm2(t);
  if (after == 0.0) return Vec3{};
  // rescale by (after / before)^(-1/2); the contact plane moves little in one step, so the series
  // in e = 1 - after / before (error below e^3 ~ 1e-18 for |e| < 1e-6) saves a square root
  const double e = 1.0 - after / before;
  if (std::fabs(e) < 1e-6) return t * (1.0 + e * (0.5 + 0.375 * e));
  return t * std::sqrt(before / after);
}

}  // namespace icedem
