#include "icedem/neighbor/neighbor_list.hpp"

#include <algorithm>

#include <cmath>
#include "icedem/core/parallel.hpp"

namespace icedem {

double NeighborList::max_displacement2(const ParticleStore& ps) const {
  const std::size_t n = ps.size();
  if (x_at_build_.size() != n) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max      \
                                                    : worst) \
    num_threads(team_size(threads_)) if (n >= parallel_min_items())
  for (std::size_t p = 0; p < n; ++p)
    worst = std::max(worst, fused_norm2(ps.x[p] - x_at_build_[p]));
  return worst;
}

bool NeighborList::needs_rebuild(const ParticleStore& ps) const {
  return needs_rebuild(max_displacement2(ps));
}

void NeighborList::bin_particles(const ParticleStore& ps) {
  const std::size_t n = ps.size();
  if (n == 0) {  // nothing to bin (and no bounds to take)
    origin_ = {};
    nx_ = ny_ = nz_ = 1;
    cell_of_.clear();
    cell_start_.assign(2, 0);
    cell_items_.clear();
    return;
  }
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = -lo;
  double rmax = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], ps.x[p][k]);
      hi[k] = std::max(hi[k], ps.x[p][k]);
    }
    rmax = std::max(rmax, ps.r[p]);
  }
  cell_ = std::max(2.0 * rmax + skin_, 1e-12);
  // keep the grid within a few cells per particle even for a scattered cloud
  const double limit = 8.0 * static_cast<double>(n) + 1024.0;
  for (;;) {
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) cells *= std::floor((hi[k] - lo[k]) / cell_) + 1.0;
    if (cells <= limit) break;
    cell_ *= std::cbrt(cells / limit) * 1.01;
  }
  origin_ = lo;
  nx_ = static_cast<int>((hi.x - lo.x) / cell_) + 1;
  ny_ = static_cast<int>((hi.y - lo.y) / cell_) + 1;
  nz_ = static_cast<int>((hi.z - lo.z) / cell_) + 1;
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  cell_of_.resize(n);
  count_.assign(ncell + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3 s = (ps.x[p] - origin_) / cell_;
    const auto cx = std::min(static_cast<int>(s.x), nx_ - 1);
    const auto cy = std::min(static_cast<int>(s.y), ny_ - 1);
    const auto cz = std::min(static_cast<int>(s.z), nz_ - 1);
    cell_of_[p] = static_cast<std::uint32_t>((static_cast<std::size_t>(cz) * ny_ + cy) * nx_ + cx);
    ++count_[cell_of_[p] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) count_[c + 1] += count_[c];
  cell_start_.assign(count_.begin(), count_.end());
  cell_items_.resize(n);
  for (std::size_t p = 0; p < n; ++p)
    cell_items_[count_[cell_of_[p]]++] = static_cast<std::uint32_t>(p);
}

template <typename Visit>
void NeighborList::for_each_candidate(const ParticleStore& ps, std::uint32_t i,
                                      Visit&& visit) const {
  const std::uint32_t c = cell_of_[i];
  const int cx = static_cast<int>(c % nx_);
  const int cy = static_cast<int>((c / nx_) % ny_);
  const int cz = static_cast<int>(c / (static_cast<std::size_t>(nx_) * ny_));
  const Vec3 xi_ = ps.x[i];
  const double ri = ps.r[i];
  for (int dz = -1; dz <= 1; ++dz) {
    const int z = cz + dz;
    if (z < 0 || z >= nz_) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= ny_) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx;
        if (x < 0 || x >= nx_) continue;
        const std::size_t cell = (static_cast<std::size_t>(z) * ny_ + y) * nx_ + x;
        for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
          const std::uint32_t j = cell_items_[s];
          if (j <= i) continue;
          const double reach = ri + ps.r[j] + skin_;
          if (norm2(ps.x[j] - xi_) < reach * reach) visit(j);
        }
      }
    }
  }
}

std::uint32_t NeighborList::find(std::uint32_t i, std::uint32_t j) const {
  const auto first = pair_j.begin() + start[i], last = pair_j.begin() + start[i + 1];
  const auto it = std::lower_bound(first, last, j);
  return it != last && *it == j ? static_cast<std::uint32_t>(it - pair_j.begin()) : no_pair;
}

void NeighborList::build(const ParticleStore& ps) {
  const std::size_t n = ps.size();
  // keep the previous list to carry the contact history over
  old_start_.swap(start);
  old_pair_j_.swap(pair_j);
  old_xi_.swap(xi);
  const bool have_old = old_start_.size() == n + 1;

  bin_particles(ps);
  start.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256) \
    num_threads(team_size(threads_)) if (n >= parallel_min_items())
  for (std::size_t p = 0; p < n; ++p) {
    std::uint32_t k = 0;
    for_each_candidate(ps, static_cast<std::uint32_t>(p), [&](std::uint32_t) { ++k; });
    start[p + 1] = k;
  }
  for (std::size_t p = 0; p < n; ++p) start[p + 1] += start[p];
  const std::size_t np = start[n];
  pair_i.resize(np);
  pair_j.resize(np);
  xi.resize(np);
  touching.assign(np, 0);
  bonded.assign(np, 0);
  force_i.assign(np, Vec3{});
  moment_i.assign(np, Vec3{});
  moment_j.assign(np, Vec3{});
#pragma omp parallel for schedule(dynamic, 256) \
    num_threads(team_size(threads_)) if (n >= parallel_min_items())
  for (std::size_t p = 0; p < n; ++p) {
    std::uint32_t k = start[p];
    const auto i = static_cast<std::uint32_t>(p);
    for_each_candidate(ps, i, [&](std::uint32_t j) {
      pair_i[k] = i;
      pair_j[k++] = j;
    });
    std::sort(pair_j.begin() + start[p], pair_j.begin() + start[p + 1]);
    // carry history: both lists hold particle p's partners in ascending order
    std::uint32_t o = have_old ? old_start_[p] : 0;
    const std::uint32_t o_end = have_old ? old_start_[p + 1] : 0;
    for (std::uint32_t s = start[p]; s < start[p + 1]; ++s) {
      while (o < o_end && old_pair_j_[o] < pair_j[s]) ++o;
      xi[s] = (o < o_end && old_pair_j_[o] == pair_j[s]) ? old_xi_[o] : Vec3{};
    }
  }
  // transpose by j (counting sort keeps pair order within each particle)
  by_j_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++by_j_start[pair_j[k] + 1];
  for (std::size_t p = 0; p < n; ++p) by_j_start[p + 1] += by_j_start[p];
  by_j.resize(np);
  count_.assign(by_j_start.begin(), by_j_start.end());
  for (std::size_t k = 0; k < np; ++k) by_j[count_[pair_j[k]]++] = static_cast<std::uint32_t>(k);

  x_at_build_.assign(ps.x.begin(), ps.x.end());
  ++builds_;
}

}  // namespace icedem
