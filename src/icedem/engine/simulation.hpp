// The simulation: particle, bond and contact state, the structures, and one velocity-Verlet step.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/core/bonds.hpp"
#include "icedem/core/particles.hpp"
#include "icedem/geometry/structure.hpp"
#include "icedem/math/union_find.hpp"
#include "icedem/models/linear_contact.hpp"
#include "icedem/models/parallel_bond.hpp"
#include "icedem/models/water.hpp"
#include "icedem/neighbor/neighbor_list.hpp"

namespace icedem {

struct SimulationParams {
  Vec3 gravity{0.0, 0.0, -9.81};  // [m/s^2]
  LinearContactLaw contact;       // particle-particle contact
  ParallelBondLaw bond;           // parallel bonds
  bool water_enabled = false;     // still water: buoyancy and drag on every particle
  WaterLaw water;
  double skin = 0.0;  // Verlet skin [m]; 0: a tenth of the mean particle diameter
  int threads = 0;    // OpenMP threads; 0: the OpenMP default
};

// Thrown when a position, velocity or load stops being finite.
class NonFiniteState : public std::runtime_error {
 public:
  NonFiniteState(const std::string& what, std::uint64_t step, std::uint32_t particle)
      : std::runtime_error(what), step_(step), particle_(particle) {}
  [[nodiscard]] std::uint64_t step() const { return step_; }
  [[nodiscard]] std::uint32_t particle() const { return particle_; }

 private:
  std::uint64_t step_;
  std::uint32_t particle_;
};

// Wall-clock time spent in each stage of the step, summed over the steps taken while
// Simulation::profile is on (for `icedem run --profile` and the benchmark).
struct StageTimes {
  enum Stage : std::uint8_t {
    integration,  // the two half kicks and the drift, and moving the structures
    neighbors,    // the rebuild test and the rebuilds of the neighbour list
    bonds,        // the parallel bonds: forces, moments, failure
    contacts,     // particle-particle contacts
    gather,       // each particle's sum of its bond and contact loads
    structures,   // particle-structure contacts and the structures' loads
    water,        // buoyancy, drag and added mass
    count
  };
  std::array<double, count> seconds{};  // [s]
  std::uint64_t steps = 0;
  static const char* name(int stage);
  [[nodiscard]] double total() const;  // [s]
};

// Bytes a simulation's stores hold (their capacity), by store.
struct MemoryUse {
  std::size_t particles = 0;   // ParticleStore
  std::size_t bonds = 0;       // BondStore, with its particle->bond adjacency
  std::size_t neighbors = 0;   // NeighborList: pairs, contact history, cell grid, scratch
  std::size_t structures = 0;  // the structures' per-particle contact slots
  std::size_t other = 0;       // break record, applied loads, per-thread scratch
  [[nodiscard]] std::size_t total() const {
    return particles + bonds + neighbors + structures + other;
  }
};

struct Energies {
  double kinetic = 0.0;  // translational + rotational [J]
  double gravity = 0.0;  // potential energy in the gravity field, zero at z = 0 [J]
  double bond = 0.0;     // elastic energy stored in intact bonds [J]
  double contact = 0.0;  // elastic energy in particle contact springs [J]
  [[nodiscard]] double total() const { return kinetic + gravity + bond + contact; }
};

class Simulation {
 public:
  ParticleStore particles;
  BondStore bonds;
  NeighborList neighbors;
  std::vector<Structure> structures;
  std::vector<BondBreak> breaks;  // every bond failure so far, in time order
  // Constant external loads per particle (empty, or one entry per particle) [N], [N m].
  std::vector<Vec3> applied_force, applied_torque;
  // On: step() adds the wall-clock time of each of its stages to stage_times (two clock reads
  // per stage; off, none). The results do not depend on it.
  bool profile = false;
  StageTimes stage_times;

  explicit Simulation(SimulationParams params);

  [[nodiscard]] const SimulationParams& params() const { return params_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  [[nodiscard]] double dt() const { return dt_; }
  void set_dt(double dt);

  std::size_t add_structure(Structure s);

  // Builds adjacency, neighbour list and the loads at the initial state. Call once after the
  // particles, bonds and structures are in place, and before step().
  void prepare();

  // Advances by one step of dt().
  void step();

  // Rebuilds the neighbour list now (step() does so whenever the skin requires it) and links each
  // bond to its pair in the list.
  void rebuild_neighbors();

  [[nodiscard]] Energies energies() const;
  [[nodiscard]] MemoryUse memory_use() const;
  [[nodiscard]] Vec3 linear_momentum() const;
  [[nodiscard]] Vec3 angular_momentum() const;  // about the origin
  // Lanes of the SIMD batches the bond loop, the kicks and the water loads use (8 with AVX-512;
  // the build's).
  [[nodiscard]] static int simd_lanes();
  // The largest squared displacement of a particle since the last neighbour build, as the last
  // step's drift took it (before that step's rebuild, if any) [m^2]; 0 before the first step.
  [[nodiscard]] double drift_displacement2() const { return moved2_; }
  // FNV-1a hash of positions and velocities (bit patterns), for determinism checks.
  [[nodiscard]] std::uint64_t state_hash() const;
  // Each particle's share of the plate added mass (WaterLaw::plate_share of its piece, the
  // particles joined to it by intact bonds) when the plate added mass is on with
  // WaterLaw::plate_piece_length (otherwise empty: every particle's share is 1). Set by prepare(),
  // after every step in which a bond breaks (before that step's water loads) and when a
  // checkpoint is restored.
  [[nodiscard]] const std::vector<double>& plate_shares() const { return plate_share_; }

 private:
  friend struct CheckpointAccess;      // io/checkpoint.cpp: saves and restores the private state
  friend class DistributedSimulation;  // engine/decomposition.cpp: steps a rank's part by stage
  void use_threads();
  // Moves each structure by a step: as prescribed, or on its springs from the mount's motion.
  void move_structures();
  // Each mounted structure's springs take the ice's load of the step.
  void kick_mounts();
  // Returns the largest squared displacement of a particle since the last neighbour build
  // (+inf when the list holds no positions for these particles: it must be rebuilt).
  [[nodiscard]] double kick_drift();
  class StageClock;
  void compute_loads(double dt_increment, StageClock* clock = nullptr);
  void compute_bond_loads(double dt_increment);
  void compute_contact_loads(double dt_increment);
  void gather_pair_loads();
  void compute_structure_loads(double dt_increment);
  void apply_water_loads();
  template <bool kShares>  // with each piece's share of the plate added mass
  void water_loads();
  void kick();
  [[noreturn]] void report_non_finite() const;
  // Fills pair_offset_ from the bonds' contact offsets and their pairs (after a neighbour build
  // or a checkpoint's restore).
  void assign_pair_offsets();
  // Recounts the pieces and sets plate_share_ (after prepare, a break or a checkpoint's restore).
  void update_plate_shares();

  SimulationParams params_;
  double time_ = 0.0;
  double dt_ = 0.0;
  std::uint64_t step_ = 0;
  double moved2_ = 0.0;  // drift_displacement2()
  bool prepared_ = false;
  int team_ = 1;  // threads of the step's parallel loops (use_threads)
  // scratch reused every step (no allocation while stepping)
  std::vector<std::vector<BondBreak>> thread_breaks_;
  std::vector<Vec3> block_sums_;
  // 1 where a particle is the i (first) or the j (second) of a touching contact in this step: set
  // by the contact loop, read and cleared by the gather, which then skips the neighbour pairs of
  // particles without contacts (most of an intact sheet)
  std::vector<std::uint8_t> in_contact_as_i_, in_contact_as_j_;
  // whether any bond has a contact offset (BondStore::contact_offset); only then does
  // pair_offset_ hold, for each neighbour pair, its bond's offset (0 for unbonded pairs): a
  // broken bond's pair keeps its offset as a plain contact
  bool contact_offsets_ = false;
  std::vector<double> pair_offset_;
  std::vector<double> plate_share_;  // plate_shares()
  // a rank's part of a decomposed run: the plate shares are set from the whole sheet's pieces
  // by its driver, not recounted here from the part's bonds
  bool shares_from_outside_ = false;
  // Each particle's contacts with a structure in the last step, one log per structure, kept
  // (log_hits_) for a decomposed run's driver, which sums every rank's hits in the order one
  // process sums them. count[p]: the particle's hits (the driver zeroes it before the step's
  // structure loads); force and moment [p * max_hits + h]: the hit's terms of the structure's
  // force and moment, as the structure's sums take them.
  struct HitLog {
    std::vector<std::uint8_t> count;
    std::vector<Vec3> force, moment;
  };
  bool log_hits_ = false;
  std::vector<HitLog> hit_logs_;
  UnionFind pieces_{0};  // update_plate_shares' scratch
  std::vector<double> piece_cells_;
};

// Number of particles summed together before block sums are added in order: sums over particles
// do not depend on how the blocks are spread over threads.
inline constexpr std::size_t reduction_block = 512;

}  // namespace icedem
