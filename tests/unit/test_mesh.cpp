// TriangleMesh: closest points, normals and overlaps of sphere contacts, merging of duplicate hits
// on shared edges and vertices, the grid against a brute-force search, and concurrent queries.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "icedem/geometry/mesh.hpp"

namespace {

using icedem::TriangleMesh;
using icedem::Vec3;
using icedem::WallHit;
using Tri = TriangleMesh::Triangle;

constexpr double tol = 1e-12;  // [m] geometric tolerance of exact constructions on a unit cube

void expect_near(const Vec3& a, const Vec3& b, double eps) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

// Quad p0..p3, counter-clockwise seen from the side its normal points to, as two triangles that
// share the diagonal p0-p2.
void add_quad(std::vector<Tri>& t, Vec3 p0, Vec3 p1, Vec3 p2, Vec3 p3) {
  t.push_back({p0, p1, p2});
  t.push_back({p0, p2, p3});
}

// Unit cube [0,1]^3 with outward normals. Indices: bottom 0-1, top 2-3 (2 is x > y, 3 is y > x,
// diagonal (0,0,1)-(1,1,1)), y=0 4-5, y=1 6-7, x=0 8-9, x=1 10-11.
std::vector<Tri> cube() {
  std::vector<Tri> t;
  add_quad(t, {0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0});
  add_quad(t, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});
  add_quad(t, {0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});
  add_quad(t, {0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0});
  add_quad(t, {0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0});
  add_quad(t, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1});
  return t;
}

// Independent of the Voronoi-region algorithm under test: project onto the plane, and if the foot
// falls outside, take the nearest of the three edges.
double brute_distance(const Vec3& p, const Tri& t) {
  const Vec3 n = cross(t.b - t.a, t.c - t.a);
  const Vec3 foot = p - (dot(p - t.a, n) / norm2(n)) * n;
  const bool inside = dot(cross(t.b - t.a, foot - t.a), n) >= 0.0 &&
                      dot(cross(t.c - t.b, foot - t.b), n) >= 0.0 &&
                      dot(cross(t.a - t.c, foot - t.c), n) >= 0.0;
  if (inside) return norm(p - foot);
  auto seg = [&](const Vec3& a, const Vec3& b) {
    const double s = std::clamp(dot(p - a, b - a) / norm2(b - a), 0.0, 1.0);
    return norm(p - (a + s * (b - a)));
  };
  return std::min({seg(t.a, t.b), seg(t.b, t.c), seg(t.c, t.a)});
}

// Bumpy 12 x 12 height field over [0,3]^2 plus one large slanted triangle across it: triangles
// of very different sizes, so a query spans many grid cells and a triangle many cells.
std::vector<Tri> terrain() {
  std::vector<Tri> t;
  const int n = 12;
  const double h = 3.0 / n;
  auto z = [](double x, double y) { return 0.3 * std::sin(3.0 * x) * std::cos(2.0 * y); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x0 = i * h, y0 = j * h, x1 = x0 + h, y1 = y0 + h;
      add_quad(t, {x0, y0, z(x0, y0)}, {x1, y0, z(x1, y0)}, {x1, y1, z(x1, y1)},
               {x0, y1, z(x0, y1)});
    }
  }
  t.push_back({{-1.0, -1.0, -1.0}, {4.0, -1.0, 1.0}, {1.5, 4.0, 2.0}});
  return t;
}

TEST(TriangleMesh, RejectsEmptyNonFiniteAndDegenerateTriangles) {
  EXPECT_THROW(TriangleMesh({}), std::invalid_argument);
  std::vector<Tri> t = cube();
  t[1].b.y = std::nan("");
  try {
    TriangleMesh m(t);
    FAIL() << "a NaN vertex was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 1 "), std::string::npos) << e.what();
  }
  t = cube();
  t[2] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};  // collinear
  try {
    TriangleMesh m(t);
    FAIL() << "a zero-area triangle was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 2 is degenerate"), std::string::npos)
        << e.what();
  }
}

TEST(TriangleMesh, BoundsAreTheTightBoxOfTheVertices) {
  const Tri t{{0.5, -1.0, 2.0}, {3.0, 0.25, -1.0}, {1.0, 4.0, 0.0}};
  const TriangleMesh m({t});
  EXPECT_EQ(m.bounds().lo, Vec3(0.5, -1.0, -1.0));  // exact: copied coordinates
  EXPECT_EQ(m.bounds().hi, Vec3(3.0, 4.0, 2.0));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.triangles()[0].c, t.c);
}

TEST(TriangleMesh, CubeFixtureHasOutwardNormals) {
  for (const Tri& t : cube()) {
    EXPECT_GT(dot(cross(t.b - t.a, t.c - t.a), t.a - Vec3(0.5, 0.5, 0.5)), 0.0);
  }
}

TEST(TriangleMesh, SphereAboveFaceCentreGivesOneContact) {
  // The face centre lies on the diagonal both top triangles share: one contact, not two.
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.5, 0.5, 1.2}, 0.3, h.data()), 1);
  expect_near(h[0].point, {0.5, 0.5, 1.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.1, tol);
  EXPECT_EQ(h[0].feature, 2);  // the lower index of the two
}

TEST(TriangleMesh, SphereNearTheSharedDiagonalGivesOnlyTheFaceContact) {
  // Centre over triangle 2 (x > y) just beside the diagonal: triangle 3's edge hit lies in the
  // plane of the accepted face and is dropped; and the mirror image.
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.5001, 0.4999, 1.05}, 0.1, h.data()), 1);
  expect_near(h[0].point, {0.5001, 0.4999, 1.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.05, tol);
  EXPECT_EQ(h[0].feature, 2);
  ASSERT_EQ(m.contacts({0.4999, 0.5001, 1.05}, 0.1, h.data()), 1);
  EXPECT_EQ(h[0].feature, 3);
}

TEST(TriangleMesh, SphereOutsideAnEdgeGivesOneContactAlongTheDiagonal) {
  // Triangles 2 (top) and 11 (x = 1) share the edge x = 1, z = 1 and both report (1, 0.5, 1).
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({1.1, 0.5, 1.1}, 0.2, h.data()), 1);
  expect_near(h[0].point, {1.0, 0.5, 1.0}, tol);
  expect_near(h[0].normal, Vec3(1.0, 0.0, 1.0) / std::sqrt(2.0), tol);
  EXPECT_NEAR(h[0].overlap, 0.2 - 0.1 * std::sqrt(2.0), tol);
  EXPECT_EQ(h[0].feature, 2);
}

TEST(TriangleMesh, SphereOverAFaceNearAConvexEdgeGivesOnlyTheFaceContact) {
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.95, 0.5, 1.1}, 0.2, h.data()), 1);  // the x = 1 edge is 0.112 away
  expect_near(h[0].point, {0.95, 0.5, 1.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.1, tol);
}

TEST(TriangleMesh, SphereOutsideAVertexGivesOneContactAlongTheBodyDiagonal) {
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({1.1, 1.1, 1.1}, 0.2, h.data()), 1);
  expect_near(h[0].point, {1.0, 1.0, 1.0}, tol);
  expect_near(h[0].normal, Vec3(1.0, 1.0, 1.0) / std::sqrt(3.0), tol);
  EXPECT_NEAR(h[0].overlap, 0.2 - 0.1 * std::sqrt(3.0), tol);
}

TEST(TriangleMesh, NoContactOutOfReachOrWithoutOverlap) {
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  // distance 0.25 exactly (1.25 - 1 is exact in binary)
  EXPECT_EQ(m.contacts({0.25, 0.5, 1.25}, 0.25 * (1.0 - 1e-9), h.data()), 0);
  EXPECT_EQ(m.contacts({0.25, 0.5, 1.25}, 0.25, h.data()), 0);  // touching: overlap 0
  EXPECT_EQ(m.contacts({0.25, 0.5, 1.25}, 0.25 * (1.0 + 1e-9), h.data()), 1);
  EXPECT_EQ(m.contacts({10.0, 10.0, 10.0}, 1.0, h.data()), 0);
  EXPECT_EQ(m.contacts({0.5, 0.5, 1.0}, 0.0, h.data()), 0);
  EXPECT_EQ(m.contacts({0.5, 0.5, 1.0}, std::nan(""), h.data()), 0);
  EXPECT_EQ(m.contacts({std::nan(""), 0.5, 1.0}, 0.1, h.data()), 0);
}

TEST(TriangleMesh, CentreOnTheSurfaceUsesTheWindingNormal) {
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.25, 0.5, 1.0}, 0.1, h.data()), 1);
  EXPECT_EQ(h[0].normal, Vec3(0.0, 0.0, 1.0));
  EXPECT_EQ(h[0].overlap, 0.1);
  EXPECT_EQ(h[0].feature, 3);
  ASSERT_EQ(m.contacts({0.25, 0.5, 0.0}, 0.1, h.data()), 1);
  EXPECT_EQ(h[0].normal, Vec3(0.0, 0.0, -1.0));  // bottom face, outward
}

TEST(TriangleMesh, CentreBehindTheSurfaceIsPushedToItsOwnSide) {
  // The mesh is a surface, not a solid: the normal always points from the surface to the centre.
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.25, 0.5, 0.95}, 0.1, h.data()), 1);
  expect_near(h[0].point, {0.25, 0.5, 1.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, -1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.05, tol);
}

// Planes z = |x| (groove, sign = +1) or z = -|x| (ridge, sign = -1), |x| <= 1, |y| <= 1, normals
// up. Triangles 0-1 on x > 0, 2-3 on x < 0.
std::vector<Tri> vee(double sign) {
  std::vector<Tri> t;
  if (sign > 0) {
    add_quad(t, {0, -1, 0}, {1, -1, 1}, {1, 1, 1}, {0, 1, 0});
    add_quad(t, {-1, -1, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 1, 1});
  } else {
    add_quad(t, {0, -1, 0}, {1, -1, -1}, {1, 1, -1}, {0, 1, 0});
    add_quad(t, {-1, -1, -1}, {0, -1, 0}, {0, 1, 0}, {-1, 1, -1});  // mirroring z keeps nz
  }
  return t;
}

TEST(TriangleMesh, SphereInAVGrooveTouchesBothFaces) {
  const TriangleMesh m(vee(1.0));
  std::array<WallHit, TriangleMesh::max_hits> h{};
  const double r = 0.4;
  ASSERT_EQ(m.contacts({0.0, 0.0, 0.5}, r, h.data()), 2);
  const double s = 1.0 / std::sqrt(2.0);
  // ordered by triangle index: the x > 0 face (1) first, then the x < 0 face (2)
  EXPECT_EQ(h[0].feature, 1);
  expect_near(h[0].point, {0.25, 0.0, 0.25}, tol);
  expect_near(h[0].normal, {-s, 0.0, s}, tol);
  EXPECT_NEAR(h[0].overlap, r - 0.5 * s, tol);
  EXPECT_EQ(h[1].feature, 2);
  expect_near(h[1].point, {-0.25, 0.0, 0.25}, tol);
  expect_near(h[1].normal, {s, 0.0, s}, tol);
  EXPECT_NEAR(h[1].overlap, r - 0.5 * s, tol);
}

TEST(TriangleMesh, SphereOnAConvexRidgeGivesOneContact) {
  const TriangleMesh m(vee(-1.0));
  for (const Tri& t : m.triangles()) EXPECT_GT(cross(t.b - t.a, t.c - t.a).z, 0.0);
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.0, 0.3, 0.2}, 0.3, h.data()), 1);
  expect_near(h[0].point, {0.0, 0.3, 0.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.1, tol);
}

TEST(TriangleMesh, SphereTouchingFiveFacesKeepsTheDeepestFour) {
  // Inside the cube, gaps to the faces x=0: 0.40, y=0: 0.45, z=0 and z=1: 0.50, y=1: 0.55,
  // x=1: 0.60 (out of reach of r = 0.58); the y = 1 contact (overlap 0.03) is the shallowest.
  const TriangleMesh m(cube());
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.4, 0.45, 0.5}, 0.58, h.data()), 4);
  for (int k = 1; k < 4; ++k) EXPECT_LT(h[k - 1].feature, h[k].feature);
  std::array<double, 4> depth{};
  for (int k = 0; k < 4; ++k) {
    EXPECT_GT(h[k].overlap, 0.05);
    depth[k] = h[k].overlap;
  }
  std::sort(depth.begin(), depth.end());
  EXPECT_NEAR(depth[0], 0.08, tol);
  EXPECT_NEAR(depth[1], 0.08, tol);
  EXPECT_NEAR(depth[2], 0.13, tol);
  EXPECT_NEAR(depth[3], 0.18, tol);
}

// Unit square at z = 0 in n x n cells of two triangles each, normals up.
std::vector<Tri> flat_grid(int n) {
  std::vector<Tri> t;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x0 = double(i) / n, y0 = double(j) / n, x1 = x0 + 1.0 / n, y1 = y0 + 1.0 / n;
      add_quad(t, {x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0});
    }
  }
  return t;
}

TEST(TriangleMesh, LargeSphereOnAFineFlatMeshGivesOneContact) {
  // 3200 triangles, about 2100 within reach: more than the candidate buffer holds.
  const TriangleMesh m(flat_grid(40));
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.503, 0.498, 0.2}, 0.5, h.data()), 1);
  expect_near(h[0].point, {0.503, 0.498, 0.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.3, tol);
}

TEST(TriangleMesh, CentreRightAboveASharedVertexOrEdgeGivesOneContact) {
  // No triangle has a face hit here; the neighbours' rim hits must still merge into one.
  const TriangleMesh m(flat_grid(40));
  std::array<WallHit, TriangleMesh::max_hits> h{};
  ASSERT_EQ(m.contacts({0.5, 0.5, 0.2}, 0.5, h.data()), 1);  // vertex shared by six triangles
  expect_near(h[0].point, {0.5, 0.5, 0.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.3, tol);
  ASSERT_EQ(m.contacts({0.5, 0.51, 0.01}, 0.05, h.data()), 1);  // on the grid line x = 0.5
  expect_near(h[0].point, {0.5, 0.51, 0.0}, tol);
  expect_near(h[0].normal, {0.0, 0.0, 1.0}, tol);
  EXPECT_NEAR(h[0].overlap, 0.04, tol);
}

TEST(TriangleMesh, GridFindsTheNearestTriangleLikeABruteForceSearch) {
  const std::vector<Tri> tris = terrain();
  const TriangleMesh m(tris);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> pos(-1.5, 4.5), rad(0.05, 0.6);
  std::array<WallHit, TriangleMesh::max_hits> h{};
  int touched = 0;
  for (int q = 0; q < 3000; ++q) {
    const Vec3 c{pos(rng), pos(rng), 0.7 * pos(rng) - 0.5};
    const double r = rad(rng);
    double dmin = 1e300;
    for (const Tri& t : tris) dmin = std::min(dmin, brute_distance(c, t));
    if (std::abs(dmin - r) < 1e-9) continue;  // too close to call for either method
    const int n = m.contacts(c, r, h.data());
    if (dmin > r) {
      EXPECT_EQ(n, 0) << "query " << q;
      continue;
    }
    ++touched;
    ASSERT_GE(n, 1) << "query " << q;
    double deepest = 0.0;
    for (int k = 0; k < n; ++k) {
      deepest = std::max(deepest, h[k].overlap);
      const Tri& t = tris[static_cast<std::size_t>(h[k].feature)];
      EXPECT_LT(brute_distance(h[k].point, t), 1e-12) << "the point lies on its triangle";
      EXPECT_NEAR(norm(c - h[k].point), r - h[k].overlap, 1e-12);
      expect_near(h[k].normal, (c - h[k].point) / norm(c - h[k].point), 1e-9);
      if (k > 0) {
        EXPECT_LT(h[k - 1].feature, h[k].feature);
      }
    }
    EXPECT_NEAR(deepest, r - dmin, 1e-12) << "query " << q;
  }
  EXPECT_GT(touched, 300);  // the sample exercises contacts, not just misses
}

TEST(TriangleMesh, ConcurrentQueriesGiveTheSerialResults) {
  const TriangleMesh m(terrain());
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> pos(-0.5, 3.5), rad(0.1, 0.8);
  struct Query {
    Vec3 c;
    double r;
  };
  std::vector<Query> queries(2000);
  for (Query& q : queries) q = {{pos(rng), pos(rng), 0.3 * pos(rng) - 0.5}, rad(rng)};
  const std::size_t per = TriangleMesh::max_hits + 1;  // count, then the hits
  auto run = [&](std::vector<WallHit>& res) {
    res.assign(queries.size() * per, WallHit{});
    for (std::size_t q = 0; q < queries.size(); ++q) {
      WallHit* out = res.data() + q * per;
      out[0].feature = m.contacts(queries[q].c, queries[q].r, out + 1);
    }
  };
  std::vector<WallHit> serial;
  run(serial);
  std::vector<std::vector<WallHit>> parallel(4);
  std::vector<std::thread> threads;
  for (auto& res : parallel) threads.emplace_back(run, std::ref(res));
  for (auto& th : threads) th.join();
  for (const auto& res : parallel) {
    for (std::size_t k = 0; k < serial.size(); ++k) {
      ASSERT_EQ(res[k].feature, serial[k].feature) << k;
      ASSERT_EQ(res[k].point, serial[k].point) << k;  // bitwise: deterministic
      ASSERT_EQ(res[k].normal, serial[k].normal) << k;
      ASSERT_EQ(res[k].overlap, serial[k].overlap) << k;
    }
  }
}

}  // namespace
