#include "icedem/generate/triangulation.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace icedem {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb0 = CGAL::Regular_triangulation_vertex_base_2<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K, Vb0>;
using Fb = CGAL::Regular_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Rt = CGAL::Regular_triangulation_2<K, Tds>;

struct P {
  double x, y;
};

// Keeps the part of the polygon where a x + b y <= c (Sutherland-Hodgman, one half-plane).
void clip(std::vector<P>& poly, std::vector<P>& out, double a, double b, double c) {
  out.clear();
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const P& p = poly[k];
    const P& q = poly[(k + 1) % n];
    const double fp = a * p.x + b * p.y - c, fq = a * q.x + b * q.y - c;
    if (fp <= 0.0) out.push_back(p);
    if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) {
      const double t = fp / (fp - fq);
      out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
    }
  }
  poly.swap(out);
}

double polygon_area(const std::vector<P>& poly) {
  double a = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const P& p = poly[k];
    const P& q = poly[(k + 1) % poly.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

}  // namespace

PowerDiagram power_diagram(const PlanarDiscs& discs, const Rectangle& rect) {
  const std::size_t n = discs.x.size();
  if (n == 0 || discs.y.size() != n || discs.r.size() != n) {
    throw std::invalid_argument("power_diagram needs at least one disc");
  }
  std::vector<std::pair<K::Weighted_point_2, std::uint32_t>> points;
  points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    points.emplace_back(
        K::Weighted_point_2(K::Point_2(discs.x[k], discs.y[k]), discs.r[k] * discs.r[k]),
        static_cast<std::uint32_t>(k));
  }
  Rt rt;
  rt.insert(points.begin(), points.end());  // spatially sorted inside: the order is CGAL's

  PowerDiagram pd;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * n);
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const auto f = e->first;
    const int i = e->second;
    std::uint32_t a = f->vertex(Rt::cw(i))->info(), b = f->vertex(Rt::ccw(i))->info();
    if (a > b) std::swap(a, b);
    edges.emplace_back(a, b);
  }
  std::sort(edges.begin(), edges.end());
  pd.edge_i.reserve(edges.size());
  pd.edge_j.reserve(edges.size());
  for (const auto& [a, b] : edges) {
    pd.edge_i.push_back(a);
    pd.edge_j.push_back(b);
  }

  // the power cell of a disc is bounded by the power bisectors with its triangulation neighbours
  std::vector<std::uint32_t> start(n + 1, 0), adj(2 * edges.size());
  for (const auto& [a, b] : edges) {
    ++start[a + 1];
    ++start[b + 1];
  }
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& [a, b] : edges) {
    adj[fill[a]++] = b;
    adj[fill[b]++] = a;
  }
  std::vector<bool> present(n, false);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    present[v->info()] = true;
  }
  pd.cell_area.assign(n, 0.0);
  std::vector<P> poly, scratch;
  for (std::size_t k = 0; k < n; ++k) {
    if (!present[k]) continue;  // hidden: an empty cell
    // coordinates relative to the disc's centre
    const double cx = discs.x[k], cy = discs.y[k], wk = discs.r[k] * discs.r[k];
    poly = {{rect.x0 - cx, rect.y0 - cy},
            {rect.x1 - cx, rect.y0 - cy},
            {rect.x1 - cx, rect.y1 - cy},
            {rect.x0 - cx, rect.y1 - cy}};
    for (std::uint32_t m = start[k]; m < start[k + 1] && !poly.empty(); ++m) {
      const std::uint32_t j = adj[m];
      const double dx = discs.x[j] - cx, dy = discs.y[j] - cy, wj = discs.r[j] * discs.r[j];
      // |p|^2 - wk <= |p - d|^2 - wj  <=>  2 p.d <= |d|^2 - wj + wk
      clip(poly, scratch, 2.0 * dx, 2.0 * dy, dx * dx + dy * dy - wj + wk);
    }
    pd.cell_area[k] = poly.size() >= 3 ? polygon_area(poly) : 0.0;
  }
  return pd;
}

}  // namespace icedem
