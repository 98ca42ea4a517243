// Rigid triangle mesh (a structure read from STL), in its own local frame. The mesh is a surface,
// not a solid: a sphere is pushed away from the nearest surface point towards the side its centre
// is on, so open meshes and single plates work as well as closed hulls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "icedem/geometry/shape.hpp"

namespace icedem {

class TriangleMesh {
 public:
  struct Triangle {
    Vec3 a, b, c;  // the winding a -> b -> c gives the face normal (right-hand rule)
  };

  // Enough for a sphere pressed into a corner where three faces meet, with one to spare; more
  // would only add shallow contacts (the deepest are kept).
  static constexpr int max_hits = 4;

  // Throws std::invalid_argument for an empty list, or a non-finite or degenerate triangle (the
  // message names the triangle's index, counting from 0).
  explicit TriangleMesh(std::vector<Triangle> tris);

  // True when a vertex is not finite or the triangle has (numerically) zero area: its normal and
  // closest points would be meaningless. Shared with the STL reader so both reject the same set.
  [[nodiscard]] static bool degenerate(const Triangle& t);

  [[nodiscard]] Aabb bounds() const { return bounds_; }
  [[nodiscard]] std::size_t size() const { return tris_.size(); }
  [[nodiscard]] const std::vector<Triangle>& triangles() const { return tris_; }

  // Writes at most max_hits contacts of the sphere (c, r) with the surface to out and returns
  // their count. One contact per touched flat or convex patch (duplicates on shared edges and
  // vertices are merged), one per face in a concave valley; ordered by triangle index (feature).
  // Const, allocation-free and safe to call from many threads at once.
  // Known limit: at a shallow concave crease (opening wider than 90 degrees) an edge contact on
  // the crease is dropped while the sphere's centre projects onto the neighbouring face only, so
  // the contact force may jump by the difference of the two overlaps when the projection crosses.
  int contacts(const Vec3& c, double r, WallHit* out) const;

 private:
  // Per-triangle data the query needs besides the vertices.
  struct Info {
    Vec3 normal;              // unit face normal from the winding
    Vec3 lo, hi;              // the triangle's own box, for a cheap rejection
    std::int32_t cell_lo[3];  // first grid cell of that box, to visit each triangle once
  };

  [[nodiscard]] int cell_of(double x, int axis) const;

  std::vector<Triangle> tris_;
  std::vector<Info> info_;
  Aabb bounds_;

  // Uniform grid over bounds_: cell (i, j, k) lists, in compressed rows, the triangles whose box
  // overlaps it (in increasing index order).
  double inv_cell_ = 1.0;
  std::int32_t dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_;  // dims_[0]*dims_[1]*dims_[2] + 1 offsets
  std::vector<std::uint32_t> cell_tris_;
};

}  // namespace icedem
