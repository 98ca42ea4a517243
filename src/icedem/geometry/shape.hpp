// Common vocabulary of structure shapes: every shape answers, in its own local frame, which
// surface points a sphere touches.
#pragma once

#include <cstdint>
#include <limits>

#include "icedem/math/vec3.hpp"

namespace icedem {

// One contact between a sphere and a structure surface, in the structure's local frame.
struct WallHit {
  Vec3 point;      // contact point on the surface [m]
  Vec3 normal;     // unit normal from the surface towards the sphere centre
  double overlap;  // penetration depth r - distance (> 0) [m]
  std::int32_t
      feature;  // which part of the surface (triangle index of a mesh, 0 for convex shapes)
};

struct Aabb {
  Vec3 lo{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
  Vec3 hi{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};

  // True when a sphere of radius r centred at c may reach into the box.
  [[nodiscard]] bool near(const Vec3& c, double r) const {
    return c.x + r >= lo.x && c.x - r <= hi.x && c.y + r >= lo.y && c.y - r <= hi.y &&
           c.z + r >= lo.z && c.z - r <= hi.z;
  }
};

}  // namespace icedem
