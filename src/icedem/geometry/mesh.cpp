#include "icedem/geometry/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace icedem {

namespace {

// Which Voronoi region of a triangle the closest point lies in. Edge and vertex hits are the ones
// neighbouring triangles report again; face hits are never shared.
enum class Region : std::uint8_t { face, edge, vertex };

struct Closest {
  Vec3 q;
  Region region;
};

// Closest point of triangle (a, b, c) to p, by Voronoi regions (Ericson, Real-Time Collision
// Detection, 2005, section 5.1.5). The denominators are |ab|^2, |ac|^2, |bc|^2 and |ab x ac|^2,
// all positive for the non-degenerate triangles the mesh accepts.
Closest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Region::vertex};
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Region::vertex};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, Region::edge};
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Region::vertex};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, Region::edge};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), Region::edge};
  }
  const double denom = 1.0 / (va + vb + vc);
  return {a + (vb * denom) * ab + (vc * denom) * ac, Region::face};
}

struct Candidate {
  Vec3 q;    // closest point on the triangle
  double d;  // its distance from the sphere centre (< r)
  std::int32_t tri;
  Region region;
  std::uint8_t rank;  // acceptance order: 0 face, 1 edge or vertex at its plane's foot, 2 other
};

// Stack buffer for the raw hits of one query (5 KiB): more than a sphere meets on any reasonably
// meshed structure. Beyond it the closest candidates are kept, which gives the same contacts
// whenever max_hits of them survive the merging (up to which of two coincident duplicates is
// named): a face hit is the closest point of its plane, so it is kept whenever an edge or vertex
// hit it would suppress is.
constexpr int max_candidates = 128;

// Total order for the overflow (closer first, then lower index), so the kept set does not depend
// on the order the grid is walked in.
bool better(const Candidate& x, const Candidate& y) {
  return x.d != y.d ? x.d < y.d : x.tri < y.tri;
}

}  // namespace

bool TriangleMesh::degenerate(const Triangle& t) {
  if (!is_finite(t.a) || !is_finite(t.b) || !is_finite(t.c)) return true;
  const double twice_area = norm(cross(t.b - t.a, t.c - t.a));
  const double longest2 = std::max({norm2(t.b - t.a), norm2(t.c - t.b), norm2(t.a - t.c)});
  // Relative to the longest edge so the test does not depend on units: rejects slivers whose
  // height is below 1e-12 of their length, where the normal is rounding noise.
  return !std::isfinite(twice_area) || !std::isfinite(longest2) || !(twice_area > 1e-12 * longest2);
}

TriangleMesh::TriangleMesh(std::vector<Triangle> tris) : tris_(std::move(tris)) {
  if (tris_.empty()) throw std::invalid_argument("a triangle mesh needs at least one triangle");
  if (tris_.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("a triangle mesh may hold at most 2^31 - 1 triangles");
  }
  const std::size_t n = tris_.size();
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  info_.resize(n);
  double extent_sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Triangle& t = tris_[k];
    if (!is_finite(t.a) || !is_finite(t.b) || !is_finite(t.c)) {
      throw std::invalid_argument("triangle " + std::to_string(k) + " has a non-finite vertex");
    }
    if (degenerate(t)) {
      throw std::invalid_argument("triangle " + std::to_string(k) + " is degenerate (zero area)");
    }
    Info& in = info_[k];
    const Vec3 nrm = cross(t.b - t.a, t.c - t.a);
    in.normal = nrm / norm(nrm);
    double extent = 0.0;
    for (int ax = 0; ax < 3; ++ax) {
      in.lo[ax] = std::min({t.a[ax], t.b[ax], t.c[ax]});
      in.hi[ax] = std::max({t.a[ax], t.b[ax], t.c[ax]});
      lo[ax] = std::min(lo[ax], in.lo[ax]);
      hi[ax] = std::max(hi[ax], in.hi[ax]);
      extent = std::max(extent, in.hi[ax] - in.lo[ax]);
    }
    extent_sum += extent;
  }
  bounds_ = {lo, hi};

  // Cells about one triangle across keep both the lists short and the cells a sphere of similar
  // size visits few. Meshes mixing tiny and huge triangles would then need too many cells or list
  // entries (a big triangle is listed in every cell its box covers): coarsen until both fit.
  const std::size_t max_cells = std::clamp<std::size_t>(8 * n, 4096, std::size_t{1} << 22);
  const std::size_t max_entries =
      std::min<std::size_t>(64 * n + 4096, std::numeric_limits<std::uint32_t>::max());
  double cell = extent_sum / static_cast<double>(n);
  std::size_t entries = 0;
  for (;; cell *= 1.5) {
    inv_cell_ = 1.0 / cell;
    std::size_t cells = 1;
    for (int ax = 0; ax < 3; ++ax) {
      const double want = std::ceil((hi[ax] - lo[ax]) * inv_cell_);
      dims_[ax] = static_cast<std::int32_t>(std::clamp(want, 1.0, double(1 << 20)));
      cells *= static_cast<std::size_t>(dims_[ax]);
    }
    if (cells > max_cells) continue;
    entries = 0;
    for (const Info& in : info_) {
      std::size_t covered = 1;
      for (int ax = 0; ax < 3; ++ax) {
        covered *= static_cast<std::size_t>(cell_of(in.hi[ax], ax) - cell_of(in.lo[ax], ax) + 1);
      }
      entries += covered;
    }
    if (entries <= max_entries) break;
  }

  const std::size_t nx = static_cast<std::size_t>(dims_[0]);
  const std::size_t ny = static_cast<std::size_t>(dims_[1]);
  const std::size_t nz = static_cast<std::size_t>(dims_[2]);
  cell_start_.assign(nx * ny * nz + 1, 0);
  cell_tris_.resize(entries);
  // Two passes over the triangles: count per cell, then fill; filling in index order leaves each
  // cell's list sorted.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t t = 0; t < n; ++t) {
      Info& in = info_[t];
      std::int32_t hi_cell[3];
      for (int ax = 0; ax < 3; ++ax) {
        in.cell_lo[ax] = cell_of(in.lo[ax], ax);
        hi_cell[ax] = cell_of(in.hi[ax], ax);
      }
      for (std::int32_t k = in.cell_lo[2]; k <= hi_cell[2]; ++k) {
        for (std::int32_t j = in.cell_lo[1]; j <= hi_cell[1]; ++j) {
          for (std::int32_t i = in.cell_lo[0]; i <= hi_cell[0]; ++i) {
            const std::size_t idx = (static_cast<std::size_t>(k) * ny + j) * nx + i;
            if (pass == 0) {
              ++cell_start_[idx + 1];
            } else {
              cell_tris_[cell_start_[idx]++] = static_cast<std::uint32_t>(t);
            }
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t idx = 1; idx < cell_start_.size(); ++idx) {
        cell_start_[idx] += cell_start_[idx - 1];
      }
    } else {
      // filling advanced each start to the next cell's start: shift back by one cell
      for (std::size_t idx = cell_start_.size() - 1; idx > 0; --idx) {
        cell_start_[idx] = cell_start_[idx - 1];
      }
      cell_start_[0] = 0;
    }
  }
}

int TriangleMesh::cell_of(double x, int axis) const {
  const double t = (x - bounds_.lo[axis]) * inv_cell_;
  if (!(t > 0.0)) return 0;  // also NaN
  if (t >= static_cast<double>(dims_[axis])) return dims_[axis] - 1;
  return static_cast<int>(t);
}

int TriangleMesh::contacts(const Vec3& c, double r, WallHit* out) const {
  if (!(r > 0.0) || !bounds_.near(c, r)) return 0;
  int q_lo[3], q_hi[3];
  for (int ax = 0; ax < 3; ++ax) {
    q_lo[ax] = cell_of(c[ax] - r, ax);
    q_hi[ax] = cell_of(c[ax] + r, ax);
  }
  const std::size_t nx = static_cast<std::size_t>(dims_[0]);
  const std::size_t ny = static_cast<std::size_t>(dims_[1]);
  const double r2 = r * r;

  Candidate buf[max_candidates];
  int n = 0;
  for (int k = q_lo[2]; k <= q_hi[2]; ++k) {
    for (int j = q_lo[1]; j <= q_hi[1]; ++j) {
      for (int i = q_lo[0]; i <= q_hi[0]; ++i) {
        const std::size_t idx = (static_cast<std::size_t>(k) * ny + j) * nx + i;
        for (std::uint32_t e = cell_start_[idx]; e < cell_start_[idx + 1]; ++e) {
          const std::uint32_t t = cell_tris_[e];
          const Info& in = info_[t];
          // A triangle listed in several visited cells is examined only in the first of them
          // (the corner of the overlap of its cell box and the query's): no visited-marks needed.
          if (i != std::max(in.cell_lo[0], q_lo[0]) || j != std::max(in.cell_lo[1], q_lo[1]) ||
              k != std::max(in.cell_lo[2], q_lo[2])) {
            continue;
          }
          double box2 = 0.0;
          for (int ax = 0; ax < 3; ++ax) {
            const double gap = std::max({in.lo[ax] - c[ax], 0.0, c[ax] - in.hi[ax]});
            box2 += gap * gap;
          }
          if (box2 > r2) continue;
          const Triangle& tri = tris_[t];
          const Closest cl = closest_on_triangle(c, tri.a, tri.b, tri.c);
          const double d = norm(c - cl.q);
          if (!(d < r)) continue;
          const Candidate cand{cl.q, d, static_cast<std::int32_t>(t), cl.region, 0};
          if (n < max_candidates) {
            buf[n++] = cand;
            if (n == max_candidates) std::make_heap(buf, buf + n, better);  // worst on top
          } else if (better(cand, buf[0])) {
            std::pop_heap(buf, buf + n, better);
            buf[n - 1] = cand;
            std::push_heap(buf, buf + n, better);
          }
        }
      }
    }
  }
  if (n == 0) return 0;

  // A centre right above a shared edge or vertex of a flat patch gets no face hit at all, yet the
  // hit there is the foot of the perpendicular on the plane just as a face hit is: rank it with
  // the faces (after them) so that it, too, merges the rim hits of its patch.
  const double tol = 1e-9 * (1.0 + r);
  for (int s = 0; s < n; ++s) {
    Candidate& x = buf[s];
    if (x.region == Region::face) continue;
    const Vec3& nrm = info_[x.tri].normal;
    const Vec3 foot = c - dot(c - tris_[x.tri].a, nrm) * nrm;
    x.rank = norm2(x.q - foot) <= tol * tol ? 1 : 2;
  }
  // Accepted in rank order, each rank by index; accepted hits are compacted to the front of buf.
  std::sort(buf, buf + n, [](const Candidate& x, const Candidate& y) {
    return x.rank != y.rank ? x.rank < y.rank : x.tri < y.tri;
  });
  int m = 0;
  for (int s = 0; s < n; ++s) {
    const Candidate x = buf[s];
    bool keep = true;
    for (int a = 0; a < m && keep; ++a) {
      const Candidate& y = buf[a];
      // The same point reported by a neighbour sharing the edge or vertex (or a duplicated
      // facet): one contact.
      if (norm2(x.q - y.q) <= tol * tol) keep = false;
      // An edge or vertex in the plane of a face already touched is the rim of a flat or convex
      // patch that face already represents. In a concave valley the faces' points lie off each
      // other's planes, so every face keeps its contact.
      if (keep && x.rank > 0 && y.rank < 2 &&
          std::abs(dot(x.q - tris_[y.tri].a, info_[y.tri].normal)) <= tol) {
        keep = false;
      }
    }
    if (keep) buf[m++] = x;
  }
  if (m > max_hits) {
    std::partial_sort(buf, buf + max_hits, buf + m, better);
    m = max_hits;
  }
  std::sort(buf, buf + m, [](const Candidate& x, const Candidate& y) { return x.tri < y.tri; });

  for (int s = 0; s < m; ++s) {
    const Candidate& x = buf[s];
    Vec3 normal;
    if (x.d > 1e-12 * (1.0 + r)) {
      normal = (c - x.q) / x.d;
    } else {
      // centre on the surface (to rounding): the direction to it is noise, the face is not
      const Vec3& face = info_[x.tri].normal;
      normal = dot(c - x.q, face) < 0.0 ? -face : face;
    }
    out[s] = {x.q, normal, r - x.d, x.tri};
  }
  return m;
}

}  // namespace icedem
