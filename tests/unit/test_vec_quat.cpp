#include <gtest/gtest.h>

#include <numbers>

#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"

using namespace icedem;

TEST(Vec3, FollowContactPlaneKeepsMagnitudeAndRemovesNormalPart) {
  const Vec3 n = Vec3{1.0, 1.0, 0.0} / std::sqrt(2.0);
  const Vec3 a{3.0, 1.0, 2.0};
  const Vec3 r = follow_contact_plane(a, n);
  EXPECT_NEAR(dot(r, n), 0.0, 1e-14);
  EXPECT_NEAR(norm(r), norm(a), 1e-14);
  EXPECT_EQ(follow_contact_plane(Vec3{}, n), Vec3{});
  // small drift of the normal: the series branch, same answer to rounding
  const Vec3 m = Vec3{1e-4, 0.0, 1.0} / std::sqrt(1.0 + 1e-8);
  const Vec3 u = follow_contact_plane({1.0, 0.0, 0.0}, m);
  EXPECT_NEAR(norm(u), 1.0, 1e-15);
  EXPECT_NEAR(dot(u, m), 0.0, 1e-15);
}

TEST(Vec3, SteadySpinKeepsTheStoredShearLength) {
  // a million steps of 1e-3 rad about n: the vector turns round but keeps its length
  const Vec3 n{0.0, 0.0, 1.0};
  Vec3 a{1.0, 0.0, 0.0};
  for (int k = 0; k < 1000000; ++k) a = follow_contact_plane(a, n, 1e-3);
  EXPECT_NEAR(norm(a), 1.0, 1e-9);
}

TEST(Quat, RotationVectorRotatesByItsAngle) {
  const Quat q = quat_from_rotation_vector({0.0, 0.0, std::numbers::pi / 2});
  const Vec3 v = rotate(q, {1.0, 0.0, 0.0});
  EXPECT_NEAR(v.x, 0.0, 1e-15);
  EXPECT_NEAR(v.y, 1.0, 1e-15);
  // small-angle branch agrees with the exact one to rounding (tolerance 1e-15)
  const Quat a = quat_from_rotation_vector({0.9e-4, 0.0, 0.0});
  EXPECT_NEAR(a.x, std::sin(0.45e-4), 1e-15);
  EXPECT_NEAR(a.w, std::cos(0.45e-4), 1e-15);
}

TEST(Quat, CompositionIsRotationOfRotation) {
  const Quat qa = quat_from_rotation_vector({0.3, -0.2, 0.5});
  const Quat qb = quat_from_rotation_vector({-0.1, 0.7, 0.2});
  const Vec3 v{0.2, -1.0, 0.4};
  const Vec3 once = rotate(qb * qa, v), twice = rotate(qb, rotate(qa, v));
  EXPECT_NEAR(norm(once - twice), 0.0, 1e-14);
}
