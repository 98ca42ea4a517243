// Infinitely long circular cylinder about a horizontal axis through the local origin: the roller
// supports and the loading nose of a three-point bending test.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>

#include "icedem/geometry/shape.hpp"

namespace icedem {

struct Rod {
  Vec3 axis{0.0, 1.0, 0.0};  // unit vector along the rod
  double radius = 0.0;       // [m]

  static constexpr int max_hits = 1;

  Rod() = default;
  Rod(const Vec3& a, double r) : axis(a), radius(r) {
    const double len = norm(a);
    if (!(r > 0.0) || !std::isfinite(r)) throw std::invalid_argument("rod radius must be positive");
    if (!(len > 0.0) || !std::isfinite(len))
      throw std::invalid_argument("rod axis must not be zero");
    axis = a / len;
  }

  // Unbounded along the axis; the other two directions are bounded by the radius where the axis
  // is one of the coordinate axes.
  [[nodiscard]] Aabb bounds() const {
    Aabb b;
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const bool along = std::fabs(axis[k]) > 0.0;
      b.lo[k] = along ? -inf : -radius;
      b.hi[k] = along ? inf : radius;
    }
    return b;
  }

  int contacts(const Vec3& c, double r, WallHit* out) const {
    const Vec3 radial = c - dot(c, axis) * axis;  // from the axis to the centre
    const double dist = norm(radial);
    const double overlap = radius + r - dist;
    if (overlap <= 0.0 || !(dist > 0.0)) return 0;
    const Vec3 n = radial / dist;
    out[0] = {c - radial + radius * n, n, overlap, 0};
    return 1;
  }
};

}  // namespace icedem
