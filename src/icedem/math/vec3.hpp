// Three-component vector of doubles used for positions, velocities, forces and moments (SI units).
#pragma once

#include <cmath>
#include <type_traits>

namespace icedem {

// The components are of type T: double, or a SIMD batch of doubles (the bond kernel evaluates the
// same vector algebra for several bonds at once, one bond per lane).
template <class T>
struct BasicVec3 {
  T x = T(0.0), y = T(0.0), z = T(0.0);

  constexpr BasicVec3() = default;
  constexpr BasicVec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}

  constexpr BasicVec3& operator+=(const BasicVec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr BasicVec3& operator-=(const BasicVec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr BasicVec3& operator*=(const std::type_identity_t<T>& s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr T operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr T& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
};

using Vec3 = BasicVec3<double>;

template <class T>
constexpr BasicVec3<T> operator+(BasicVec3<T> a, const BasicVec3<T>& b) {
  return a += b;
}
template <class T>
constexpr BasicVec3<T> operator-(BasicVec3<T> a, const BasicVec3<T>& b) {
  return a -= b;
}
template <class T>
constexpr BasicVec3<T> operator-(const BasicVec3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
constexpr BasicVec3<T> operator*(BasicVec3<T> a, const std::type_identity_t<T>& s) {
  return a *= s;
}
template <class T>
constexpr BasicVec3<T> operator*(const std::type_identity_t<T>& s, BasicVec3<T> a) {
  return a *= s;
}
template <class T>
constexpr BasicVec3<T> operator/(const BasicVec3<T>& a, const std::type_identity_t<T>& s) {
  return {a.x / s, a.y / s, a.z / s};
}
constexpr bool operator==(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

template <class T>
constexpr T dot(const BasicVec3<T>& a, const BasicVec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr BasicVec3<T> cross(const BasicVec3<T>& a, const BasicVec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
constexpr T norm2(const BasicVec3<T>& a) {
  return dot(a, a);
}
template <class T>
inline T norm(const BasicVec3<T>& a) {
  using std::sqrt;
  return sqrt(norm2(a));
}
// |a|^2 with its multiply-adds written out (z z + (y y + x x), each fused), so that a SIMD batch
// form with the same fused operations rounds alike whatever the compiler contracts (the
// Simulation's drift has one; xsimd's own fma is not fused on every architecture: on AVX-512 it
// is a multiply and an add, which the compiler may contract either way).
inline double fused_norm2(const Vec3& a) {
  return std::fma(a.z, a.z, std::fma(a.y, a.y, a.x * a.x));
}
inline bool is_finite(const Vec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// Lane-wise choice, the scalar form of a SIMD select (the batch form is found by argument-dependent
// lookup): the kernels that run on batches take both branches and choose.
constexpr double select(bool c, double a, double b) { return c ? a : b; }
template <class M, class T>
constexpr BasicVec3<T> select(const M& c, const BasicVec3<T>& a, const BasicVec3<T>& b) {
  return {select(c, a.x, b.x), select(c, a.y, b.y), select(c, a.z, b.z)};
}

// a with every component broadcast to T (a itself for T = double).
template <class T>
constexpr BasicVec3<T> splat(const Vec3& a) {
  return {T(a.x), T(a.y), T(a.z)};
}

// Component of a perpendicular to the unit vector n.
constexpr Vec3 tangential_part(const Vec3& a, const Vec3& n) { return a - dot(a, n) * n; }

// Carries a stored shear vector with the contact: turns it by the angle `turn` about the unit
// normal n (the pair's rigid spin over the step), projects it onto the plane normal to n and
// restores its length (Potyondy & Cundall 2004: stored shear quantities follow the contact plane).
template <class T>
inline BasicVec3<T> follow_contact_plane(const BasicVec3<T>& a, const BasicVec3<T>& n,
                                         const std::type_identity_t<T>& turn = T(0.0)) {
  using std::abs;
  using std::sqrt;
  const T before = norm2(a);
  if constexpr (std::is_same_v<T, double>) {
    if (before == 0.0) return a;
  }
  BasicVec3<T> t = a + turn * cross(n, a);
  t -= dot(t, n) * n;
  const T after = norm2(t);
  if constexpr (std::is_same_v<T, double>) {
    if (after == 0.0) return Vec3{};
  }
  // rescale by (after / before)^(-1/2); the contact plane moves little in one step, so the series
  // in e = 1 - after / before (error below e^3 ~ 1e-18 for |e| < 1e-6) saves a square root
  const T e = 1.0 - after / before;
  if constexpr (std::is_same_v<T, double>) {
    if (std::fabs(e) < 1e-6) return t * (1.0 + e * (0.5 + 0.375 * e));
    return t * std::sqrt(before / after);
  } else {
    // a batch takes every branch and chooses lane by lane (same operations, same results)
    const T scale = select(abs(e) < 1e-6, 1.0 + e * (0.5 + 0.375 * e), sqrt(before / after));
    const BasicVec3<T> zero{};
    return select(before == 0.0, a, select(after == 0.0, zero, t * scale));
  }
}

}  // namespace icedem
