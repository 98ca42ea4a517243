#include "icedem/core/bonds.hpp"

namespace icedem {

void BondStore::build_adjacency(std::size_t n_particles) {
  adj_start.assign(n_particles + 1, 0);
  for (std::size_t b = 0; b < size(); ++b) {
    ++adj_start[i[b] + 1];
    ++adj_start[j[b] + 1];
  }
  for (std::size_t p = 0; p < n_particles; ++p) adj_start[p + 1] += adj_start[p];
  adj.assign(adj_start[n_particles], 0);
  std::vector<std::uint32_t> fill(adj_start.begin(), adj_start.end() - 1);
  // Bonds are visited in index order, so each particle's entries are sorted by bond index.
  for (std::size_t b = 0; b < size(); ++b) {
    const auto bi = static_cast<std::uint32_t>(b);
    adj[fill[i[b]]++] = bi << 1;
    adj[fill[j[b]]++] = (bi << 1) | 1u;
  }
}

}  // namespace icedem
