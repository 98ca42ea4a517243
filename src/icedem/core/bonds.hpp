// Parallel bonds between particle pairs, in struct-of-arrays layout.
//
// Each step the bond loop writes only the bond's own output slots (force and moments on its two
// particles); a per-particle gather then sums those slots in a fixed order through the
// particle->bond adjacency. No two threads ever write the same memory and the sums do not depend
// on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "icedem/core/memory.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

enum class BondState : std::uint8_t { intact, broken };
enum class BreakMode : std::uint8_t { tension, shear };

struct BondStore {
  // topology and geometry (set at creation)
  std::vector<std::uint32_t> i, j;  // particle indices, i < j
  std::vector<double> radius;       // bond disc radius Rb = lambda min(Ri, Rj) [m]
  std::vector<BondState> state;
  std::vector<std::uint32_t> pair;  // the bonded pair's index in the neighbour list (or none)
  // the overlap of the pair's spheres when the bond was made (0 for spheres that touched or had a
  // gap) [m]: the pair's contact spring, in parallel with the bond and after it breaks, acts on
  // the overlap beyond it, so that spheres bonded while overlapping start free of stress (PFC's
  // incremental contact model starts from zero force the same way)
  std::vector<double> contact_offset;
  // strength factor: the bond breaks at factor x the law's tensile and shear strengths (1 unless
  // the strengths scatter, models/strength_scatter.hpp); read by the failure check every step
  std::vector<double> strength;
  // elastic state carried between steps (Potyondy & Cundall 2004 incremental form)
  std::vector<double> fn;  // normal force, tension positive [N]
  std::vector<Vec3> fs;    // shear force on particle j [N]
  std::vector<double> mn;  // twisting moment on particle j about n [N m]
  std::vector<Vec3> ms;    // bending moment on particle j [N m]
  // per-step outputs, gathered onto the particles
  std::vector<Vec3> force_i;   // force on particle i (particle j receives the opposite) [N]
  std::vector<Vec3> moment_i;  // moment on particle i [N m]
  std::vector<Vec3> moment_j;  // moment on particle j [N m]
  // particle -> bond adjacency (CSR): entries of particle p are adj[adj_start[p] ..
  // adj_start[p+1]), each (bond index << 1) | (1 if p is the bond's j).
  std::vector<std::uint32_t> adj_start;
  std::vector<std::uint32_t> adj;

  [[nodiscard]] std::size_t size() const { return i.size(); }

  void add(std::uint32_t a, std::uint32_t b, double disc_radius, double overlap_offset = 0.0) {
    i.push_back(a < b ? a : b);
    j.push_back(a < b ? b : a);
    radius.push_back(disc_radius);
    state.push_back(BondState::intact);
    pair.push_back(0xffffffffu);
    contact_offset.push_back(overlap_offset);
    strength.push_back(1.0);
    fn.push_back(0.0);
    fs.emplace_back();
    mn.push_back(0.0);
    ms.emplace_back();
    force_i.emplace_back();
    moment_i.emplace_back();
    moment_j.emplace_back();
  }

  [[nodiscard]] std::size_t intact_count() const {
    std::size_t n = 0;
    for (auto s : state) n += s == BondState::intact ? 1 : 0;
    return n;
  }

  // Bytes the arrays hold (181 per bond, with its two adjacency entries, when they hold no spare
  // capacity; plus 4 per particle for adj_start).
  [[nodiscard]] std::size_t memory_bytes() const {
    return held_bytes(i, j, radius, state, pair, contact_offset, strength, fn, fs, mn, ms, force_i,
                      moment_i, moment_j, adj_start, adj);
  }
  // Gives back the spare capacity that adding one bond at a time left (Simulation::prepare).
  void release_spare_capacity() {
    release_spare(i, j, radius, state, pair, contact_offset, strength, fn, fs, mn, ms, force_i,
                  moment_i, moment_j, adj_start, adj);
  }

  // Rebuilds the particle->bond adjacency for n_particles particles (call after adding bonds).
  void build_adjacency(std::size_t n_particles);
};

// One bond failure, as written to the break record.
struct BondBreak {
  double time = 0.0;  // [s]
  std::uint64_t step = 0;
  std::uint32_t bond = 0;                        // bond index
  std::uint32_t particle_i = 0, particle_j = 0;  // stable particle ids
  BreakMode mode = BreakMode::tension;
  Vec3 location;               // bond centre at failure [m]
  double sigma = 0.0;          // peak tensile stress at failure [Pa]
  double tau = 0.0;            // peak shear stress at failure [Pa]
  double sigma_bending = 0.0;  // the part of sigma from the bending moment [Pa]
};

}  // namespace icedem
