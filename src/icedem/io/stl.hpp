// Reader for STL triangle meshes, ASCII or binary, the usual export format of CAD tools for the
// hull of a structure.
#pragma once

#include <string>
#include <vector>

#include "icedem/geometry/mesh.hpp"
#include "icedem/io/input_error.hpp"

namespace icedem {

// The facets of an STL file, in file order, with their vertices as stored. The stored facet
// normals are ignored: exporters often write zeros or stale values, the winding a -> b -> c is what
// tools agree on. Binary is recognised by the size 84 + 50 * count of its header's count (a
// binary header may itself start with "solid"), anything else is read as ASCII. Several
// "solid ... endsolid" blocks in one ASCII file are read one after the other.
// Throws InputError(path, line, "", message): line is the ASCII line (0 for binary files and for
// errors that concern the whole file), for a missing or unreadable file, a truncated binary file,
// an unexpected token (naming what was expected), a non-numeric or non-finite coordinate, a file
// without triangles, or a degenerate triangle k (counting from 0).
std::vector<TriangleMesh::Triangle> parse_stl(const std::string& path);

// parse_stl with every coordinate multiplied by scale (finite, > 0: e.g. 1e-3 for a file in
// millimetres), as a mesh. Throws InputError as parse_stl does, also for a bad scale.
TriangleMesh read_stl(const std::string& path, double scale = 1.0);

}  // namespace icedem
