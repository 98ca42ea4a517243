// Candidate contact pairs from a cell grid with a Verlet skin.
//
// Pairs (i < j) whose gap is below the skin are listed, sorted by (i, j), in CSR form by i, and
// transposed by j so that a per-particle gather can sum pair outputs in a fixed order. The list
// is rebuilt only when some particle has moved more than half the skin since the last build;
// the tangential history of every pair that is in both the old and the new list survives.
#pragma once

#include <cstdint>
#include <vector>

#include "icedem/core/particles.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

class NeighborList {
 public:
  // pair data, index k
  std::vector<std::uint32_t> pair_i, pair_j;  // particle indices, pair_i[k] < pair_j[k]
  std::vector<Vec3> xi;                // tangential spring displacement (contact history) [m]
  std::vector<std::uint8_t> touching;  // 1 when the pair's slots hold this step's contact load
  // 1 when an intact bond joins the pair: its contact is then evaluated in the bond loop, with
  // the bond's loads, and the pair loop skips it (set by the Simulation after each build)
  std::vector<std::uint8_t> bonded;
  std::vector<Vec3> force_i;  // force on pair_i[k] this step (pair_j[k] gets the opposite) [N]
  std::vector<Vec3> moment_i, moment_j;  // moments on pair_i[k] and pair_j[k] this step [N m]
  // CSR by i: pairs of particle p as first member are [start[p], start[p+1])
  std::vector<std::uint32_t> start;
  // by j: pair indices by_j[by_j_start[p] .. by_j_start[p+1]) have pair_j == p, ascending
  std::vector<std::uint32_t> by_j_start, by_j;

  void set_skin(double skin) { skin_ = skin; }
  // OpenMP threads of the list's parallel loops (0: the OpenMP default; core/parallel.hpp)
  void set_threads(int threads) { threads_ = threads; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] std::size_t size() const { return pair_i.size(); }
  [[nodiscard]] std::uint64_t builds() const { return builds_; }
  // Bytes the pair arrays, the cell grid and the build's scratch hold.
  [[nodiscard]] std::size_t memory_bytes() const {
    return held_bytes(pair_i, pair_j, xi, touching, bonded, force_i, moment_i, moment_j, start,
                      by_j_start, by_j) +
           held_bytes(x_at_build_, cell_of_, cell_start_, cell_items_, count_, old_start_,
                      old_pair_j_, old_xi_);
  }

  // Largest squared displacement of any particle since the last build (parallel, exact; each
  // particle's as fused_norm2, which the Simulation's drift takes bit for bit alike).
  [[nodiscard]] double max_displacement2(const ParticleStore& ps) const;
  [[nodiscard]] bool needs_rebuild(const ParticleStore& ps) const;
  // The same test on a largest squared displacement that the caller took (the Simulation takes it
  // in its drift, from positions_at_build()).
  [[nodiscard]] bool needs_rebuild(double max_displacement2) const {
    return max_displacement2 > 0.25 * skin_ * skin_;
  }
  // The positions of the last build (one per particle; empty before the first build).
  [[nodiscard]] const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }

  // Rebuilds the pair list for the particles' current positions, keeping contact history.
  void build(const ParticleStore& ps);

  // Index of pair (i, j), i < j, or no_pair when it is not in the list.
  static constexpr std::uint32_t no_pair = 0xffffffffu;
  [[nodiscard]] std::uint32_t find(std::uint32_t i, std::uint32_t j) const;

 private:
  friend struct CheckpointAccess;  // io/checkpoint.cpp: saves and restores the private state
  void bin_particles(const ParticleStore& ps);
  template <typename Visit>
  void for_each_candidate(const ParticleStore& ps, std::uint32_t i, Visit&& visit) const;

  double skin_ = 0.0;
  int threads_ = 0;
  std::uint64_t builds_ = 0;
  std::vector<Vec3> x_at_build_;
  // cell grid (scratch, reused across builds)
  Vec3 origin_;
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_items_, count_;
  // previous list, for carrying history (scratch)
  std::vector<std::uint32_t> old_start_, old_pair_j_;
  std::vector<Vec3> old_xi_;
};

}  // namespace icedem
