// The regular (weighted Delaunay) triangulation of a layer of discs in the plane, weights r^2,
// and the power (Laguerre) cells of its dual clipped to a rectangle. CGAL lives in
// triangulation.cpp only (it compiles slowly).
#pragma once

#include <cstdint>
#include <vector>

namespace icedem {

struct PlanarDiscs {
  std::vector<double> x, y, r;  // centres and radii [m]
};

struct Rectangle {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  [[nodiscard]] double area() const { return (x1 - x0) * (y1 - y0); }
};

struct PowerDiagram {
  // the triangulation's finite edges as index pairs, edge_i < edge_j, sorted by (i, j)
  std::vector<std::uint32_t> edge_i, edge_j;
  // per disc: the area of its power cell clipped to the rectangle [m^2]; the areas sum to the
  // rectangle's area (a disc hidden by the weights, possible only for overlapping discs, has 0)
  std::vector<double> cell_area;
};

// The regular triangulation of the discs (CGAL::Regular_triangulation_2 with exact predicates)
// and the clipped power cells. Needs at least one disc.
PowerDiagram power_diagram(const PlanarDiscs& discs, const Rectangle& clip);

}  // namespace icedem
