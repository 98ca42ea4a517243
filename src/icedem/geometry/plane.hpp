// Infinite plane acting as a half-space: particles are pushed out along its normal.
#pragma once

#include "icedem/geometry/shape.hpp"

namespace icedem {

struct Plane {
  Vec3 normal{0.0, 0.0, 1.0};  // unit normal pointing into the particles' side (through the origin)

  static constexpr int max_hits = 1;

  [[nodiscard]] Aabb bounds() const { return {}; }

  int contacts(const Vec3& c, double r, WallHit* out) const {
    const double d = dot(c, normal);
    if (d >= r) return 0;
    out[0] = {c - d * normal, normal, r - d, 0};
    return 1;
  }
};

}  // namespace icedem
