// Contact points and normals of the analytic structure shapes for spheres at known positions.
#include <gtest/gtest.h>

#include <numbers>

#include "icedem/geometry/plane.hpp"
#include "icedem/geometry/revolved.hpp"

using namespace icedem;

namespace {
constexpr double kTol = 1e-12;  // [m] and [-]: exact geometry up to rounding
void expect_vec(const Vec3& a, const Vec3& b, double tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
}  // namespace

TEST(Plane, HalfSpaceContact) {
  Plane floor;
  WallHit h[1];
  ASSERT_EQ(floor.contacts({0.3, -0.2, 0.012}, 0.016, h), 1);
  expect_vec(h[0].point, {0.3, -0.2, 0.0});
  expect_vec(h[0].normal, {0.0, 0.0, 1.0});
  EXPECT_NEAR(h[0].overlap, 0.004, kTol);
  EXPECT_EQ(floor.contacts({0.0, 0.0, 0.0161}, 0.016, h), 0);
}

TEST(Cone, LateralSurfaceAtTheWaterline) {
  // HSVA-like cone: 0.61 m at the waterline z = 0, 60 degrees, top 0.25 m, 0.5 m tall
  const double a = 60.0 * std::numbers::pi / 180.0;
  const Revolved cone = Revolved::cone(0.61, 60.0, 0.25, 0.5, 0.0);
  const double r = 0.016, overlap = 0.002;
  for (double phi : {0.0, 0.7, 2.0, -2.5}) {
    const Vec3 er{std::cos(phi), std::sin(phi), 0.0};
    const Vec3 q = 0.305 * er;  // surface point at the waterline
    const Vec3 n = std::sin(a) * er + Vec3{0.0, 0.0, std::cos(a)};  // outward, upward normal
    WallHit h[1];
    ASSERT_EQ(cone.contacts(q + (r - overlap) * n, r, h), 1);
    expect_vec(h[0].point, q);
    expect_vec(h[0].normal, n);
    EXPECT_NEAR(h[0].overlap, overlap, kTol);
    EXPECT_EQ(cone.contacts(q + (r + 1e-6) * n, r, h), 0);  // just out of reach
  }
}

TEST(Cone, TopCapAndRimAndInside) {
  const Revolved cone = Revolved::cone(0.61, 60.0, 0.25, 0.5, 0.0);
  const double z_top = (0.305 - 0.125) * std::tan(60.0 * std::numbers::pi / 180.0);
  WallHit h[1];
  // on the flat top
  ASSERT_EQ(cone.contacts({0.05, 0.0, z_top + 0.015}, 0.016, h), 1);
  expect_vec(h[0].point, {0.05, 0.0, z_top});
  expect_vec(h[0].normal, {0.0, 0.0, 1.0});
  EXPECT_NEAR(h[0].overlap, 0.001, kTol);
  // beyond the rim of the top: the closest point is the rim edge, normal along the offset
  const Vec3 c{0.125 + 0.01, 0.0, z_top + 0.01};
  ASSERT_EQ(cone.contacts(c, 0.016, h), 1);
  expect_vec(h[0].point, {0.125, 0.0, z_top});
  expect_vec(h[0].normal, Vec3{1.0, 0.0, 1.0} / std::sqrt(2.0));
  EXPECT_NEAR(h[0].overlap, 0.016 - 0.01 * std::sqrt(2.0), kTol);
  // centre just inside the lateral surface: pushed out along the outward normal
  const double a = 60.0 * std::numbers::pi / 180.0;
  const Vec3 n{std::sin(a), 0.0, std::cos(a)};
  ASSERT_EQ(cone.contacts(Vec3{0.305, 0.0, 0.0} - 0.003 * n, 0.016, h), 1);
  expect_vec(h[0].normal, n);
  EXPECT_NEAR(h[0].overlap, 0.019, kTol);
}

TEST(Cone, ShaftAboveTheTop) {
  // the HSVA-like cone with a 0.6 m shaft of the top diameter: a particle beside the shaft is
  // pushed out horizontally, one at the cone's shoulder along the bisector, none on the old top
  const Revolved cone = Revolved::cone(0.61, 60.0, 0.25, 0.5, 0.0, 0.6);
  EXPECT_FALSE(cone.convex());
  EXPECT_TRUE(Revolved::cone(0.61, 60.0, 0.25, 0.5, 0.0).convex());
  const double z_top = (0.305 - 0.125) * std::tan(60.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(cone.bounds().hi.z, z_top + 0.6, kTol);
  WallHit h[1];
  for (double phi : {0.0, 1.3, -2.2}) {
    const Vec3 er{std::cos(phi), std::sin(phi), 0.0};
    ASSERT_EQ(cone.contacts(Vec3{0.0, 0.0, z_top + 0.3} + (0.125 + 0.014) * er, 0.016, h), 1);
    expect_vec(h[0].point, Vec3{0.0, 0.0, z_top + 0.3} + 0.125 * er);
    expect_vec(h[0].normal, er);
    EXPECT_NEAR(h[0].overlap, 0.002, kTol);
  }
  // in the shoulder between the lateral surface and the shaft
  const double a = 60.0 * std::numbers::pi / 180.0;
  const Vec3 bisector =
      Vec3{1.0 + std::sin(a), 0.0, std::cos(a)} /
      std::sqrt((1.0 + std::sin(a)) * (1.0 + std::sin(a)) + std::cos(a) * std::cos(a));
  // the corner is concave from outside: a particle in it touches both faces, each along its
  // normal, at 0.01 sin 75 degrees from each
  WallHit two[2];
  ASSERT_EQ(cone.contacts(Vec3{0.125, 0.0, z_top} + 0.01 * bisector, 0.016, two), 2);
  const Vec3 slope_normal{std::sin(a), 0.0, std::cos(a)};
  const bool shaft_first = two[0].normal.x > 0.99;
  expect_vec(two[shaft_first ? 0 : 1].normal, {1.0, 0.0, 0.0});
  expect_vec(two[shaft_first ? 1 : 0].normal, slope_normal);
  for (const WallHit& w : two) {
    EXPECT_NEAR(w.overlap, 0.016 - 0.01 * std::sin(75.0 * std::numbers::pi / 180.0), kTol);
  }
  EXPECT_NE(two[0].feature, two[1].feature);
  // the rim of the shaft's top is a convex corner: one contact
  ASSERT_EQ(cone.contacts({0.125 + 0.01, 0.0, z_top + 0.6 + 0.01}, 0.016, two), 1);
  expect_vec(two[0].normal, Vec3{1.0, 0.0, 1.0} / std::sqrt(2.0));
  // the centre of the old flat top is now inside the shaft: pushed out through its side
  ASSERT_EQ(cone.contacts({0.1, 0.0, z_top + 0.1}, 0.016, h), 1);
  expect_vec(h[0].normal, {1.0, 0.0, 0.0});
  EXPECT_NEAR(h[0].overlap, 0.016 + 0.025, kTol);
  // above the shaft: its flat top
  ASSERT_EQ(cone.contacts({0.0, 0.0, z_top + 0.6 + 0.015}, 0.016, h), 1);
  expect_vec(h[0].normal, {0.0, 0.0, 1.0});
  EXPECT_THROW(Revolved::cone(0.61, 60.0, 0.25, 0.5, 0.0, -0.1), std::invalid_argument);
}

TEST(Cone, RejectsInvalidGeometry) {
  // 0.1 m tall cone whose bottom stays above the waterline
  EXPECT_THROW(Revolved::cone(0.61, 60.0, 0.25, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(Revolved::cone(0.61, 95.0, 0.25, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(Revolved::cone(0.25, 60.0, 0.61, 0.5, 0.0), std::invalid_argument);
}

TEST(Cylinder, SideAndBottom) {
  const Revolved cyl = Revolved::cylinder(0.5, -1.0, 1.0);
  WallHit h[1];
  ASSERT_EQ(cyl.contacts({0.0, 0.26, 0.3}, 0.016, h), 1);
  expect_vec(h[0].point, {0.0, 0.25, 0.3});
  expect_vec(h[0].normal, {0.0, 1.0, 0.0});
  EXPECT_NEAR(h[0].overlap, 0.006, kTol);
  ASSERT_EQ(cyl.contacts({0.1, 0.0, -1.01}, 0.016, h), 1);
  expect_vec(h[0].normal, {0.0, 0.0, -1.0});
  EXPECT_EQ(cyl.contacts({0.0, 0.27, 0.3}, 0.016, h), 0);
}
