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
  // a convex profile touches a particle once; a concave corner (a cone's shoulder under its
  // shaft) twice, once per face
  static constexpr int max_hits = 2;

  // profile: from the axis at the bottom, outwards and up, back to the axis at the top
  // (counter-clockwise in the (r, z) half-plane), a simple polygon. Convex: one contact, at the
  // closest point of the surface (feature 0). Not convex: one contact per surface edge within
  // reach (feature: the edge's index), those at a shared vertex merged into one.
  explicit Revolved(std::vector<ProfilePoint> profile);

  // Finite vertical cylinder of diameter d between local heights z_bottom and z_top.
  static Revolved cylinder(double diameter, double z_bottom, double z_top);

  // Truncated upward-breaking cone: diameter `waterline_diameter` at local height z_waterline,
  // narrowing upwards at `angle_deg` from the horizontal to `top_diameter`, `height` tall in all.
  // The waterline must lie within the cone (throws std::invalid_argument otherwise). A shaft of
  // the top diameter rises shaft_height above the top (0: a flat top).
  static Revolved cone(double waterline_diameter, double angle_deg, double top_diameter,
                       double height, double z_waterline, double shaft_height = 0.0);

  [[nodiscard]] Aabb bounds() const { return bounds_; }
  [[nodiscard]] const std::vector<ProfilePoint>& profile() const { return profile_; }
  [[nodiscard]] bool convex() const { return convex_; }

  int contacts(const Vec3& c, double r, WallHit* out) const;

 private:
  int contacts_concave(const Vec3& c, double r, WallHit* out) const;

  std::vector<ProfilePoint> profile_;
  Aabb bounds_;
  bool convex_ = true;
};

}  // namespace icedem
