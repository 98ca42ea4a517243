// Solid of revolution about the local z axis, described by its (r, z) profile: vertical
// cylinders and truncated upward-breaking cones are both of this kind.
#pragma once

#include <string>
#include <vector>

#include "icedem/geometry/shape.hpp"

namespace icedem {

struct ProfilePoint {
  double r, z;
};

class Revolved {
 public:
  static constexpr int max_hits = 1;

  // profile: from the axis at the bottom, outwards and up, back to the axis at the top
  // (counter-clockwise in the (r, z) half-plane); must describe a convex solid.
  explicit Revolved(std::vector<ProfilePoint> profile);

  // Finite vertical cylinder of diameter d between local heights z_bottom and z_top.
  static Revolved cylinder(double diameter, double z_bottom, double z_top);

  // Truncated upward-breaking cone: diameter `waterline_diameter` at local height z_waterline,
  // narrowing upwards at `angle_deg` from the horizontal to `top_diameter`, `height` tall in all.
  // The waterline must lie within the cone (throws std::invalid_argument otherwise).
  static Revolved cone(double waterline_diameter, double angle_deg, double top_diameter,
                       double height, double z_waterline);

  [[nodiscard]] Aabb bounds() const { return bounds_; }
  [[nodiscard]] const std::vector<ProfilePoint>& profile() const { return profile_; }

  int contacts(const Vec3& c, double r, WallHit* out) const;

 private:
  std::vector<ProfilePoint> profile_;
  Aabb bounds_;
};

}  // namespace icedem
