// Disjoint sets of the indices 0..n-1 (union by size, path halving): the pieces of a bonded
// sheet, for the breaking-length analysis and the engine's plate added mass.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace icedem {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  std::vector<std::size_t> size;  // of a root's set
  explicit UnionFind(std::size_t n) { reset(n); }
  // n sets of one each again (the arrays keep their capacity: no allocation for the same n)
  void reset(std::size_t n) {
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0u);
    size.assign(n, 1);
  }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {  // roots
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
  // Joins the sets of a and b (any members); false if they were one already.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    join(a, b);
    return true;
  }
};

}  // namespace icedem
