// One simulation over the ranks of a Communicator: slabs along x (the drive), each rank stepping
// the particles of its slab and copies (ghosts) of those within a halo of it, with the same
// results, bit for bit, as one process (Simulation) for any rank count.
//
// How the bits stay the same (docs/mpi.md):
// - a rank's particles and bonds are stored in global-id order, so every per-particle sum (the
//   gather over bonds and contact pairs) runs in one process's order;
// - a bond or pair whose particles are both on a rank is evaluated there from bitwise copies,
//   so two ranks holding it agree on its forces, its history and its breaking without a message;
//   each break is recorded once, by the owner of its first particle;
// - ghosts take their owner's force and torque every step (one exchange), so that their kicks
//   and drifts are their owner's;
// - the structures' loads are summed from every rank's hits in global-id order in the blocks one
//   process uses (Simulation's reduction_block), never by a floating-point all-reduce;
// - the neighbour rebuild is decided on the largest displacement over the ranks (a maximum is
//   exact), and at each rebuild the cuts move to balance the particle counts (integers: never
//   timings), particles migrate with their state, bonds, contact and structure history;
// - each piece's share of the plate added mass comes from the whole sheet's bond graph, which
//   every rank keeps (a byte per bond) and updates from the step's breaks.
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "icedem/engine/communicator.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/math/union_find.hpp"

namespace icedem {

// Thrown (on every rank alike, before any message) when the ranks would cut the model into slabs
// narrower than the halo: each rank would then hold more copies of its neighbours' particles
// than particles of its own.
class TooManyRanks : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What a rank sent in the steps taken so far.
struct Traffic {
  std::uint64_t bytes = 0;        // payload bytes to other ranks
  std::uint64_t messages = 0;     // non-empty messages to other ranks
  std::uint64_t collectives = 0;  // exchanges, gathers and maxima this rank took part in
};

class DistributedSimulation {
 public:
  // `whole`: the prepared model with particle ids 0..n-1 in store order, the same on every rank
  // (each builds it from the same scenario); read only here: the caller may drop it afterwards.
  // Sends nothing: every rank cuts the same model alike.
  DistributedSimulation(const Simulation& whole, Communicator& comm);

  // Throws TooManyRanks when `ranks` would cut `whole` (prepared) into slabs narrower than the
  // halo; what the constructor checks first, for a caller that checks before it writes anything.
  static void check_ranks(const Simulation& whole, int ranks);

  // Advances by one step of dt() on every rank. Collective.
  void step();

  // This rank's particles (owned and ghosts, in global-id order), bonds, pairs and structures.
  [[nodiscard]] Simulation& local() { return local_; }
  [[nodiscard]] const Simulation& local() const { return local_; }
  [[nodiscard]] double time() const { return local_.time(); }
  [[nodiscard]] std::uint64_t step_count() const { return local_.step_count(); }
  [[nodiscard]] double dt() const { return local_.dt(); }
  [[nodiscard]] bool owns(std::size_t local_index) const { return owned_[local_index] != 0; }
  [[nodiscard]] std::size_t owned_count() const;
  [[nodiscard]] std::size_t global_particles() const { return n_global_; }
  [[nodiscard]] std::size_t global_bonds() const { return g_bond_i_.size(); }
  // The slabs' bounds along x: rank r owns cuts()[r] <= x < cuts()[r + 1] (the first -inf, the
  // last +inf) [m].
  [[nodiscard]] const std::vector<double>& cuts() const { return cuts_; }
  [[nodiscard]] double halo() const { return halo_; }  // [m]
  // Rebuilds with migration so far (the first distribution not counted).
  [[nodiscard]] std::uint64_t redistributions() const { return redistributions_; }
  // Every bond failure so far, with global bond indices, in one process's order (the same on
  // every rank).
  [[nodiscard]] const std::vector<BondBreak>& breaks() const { return breaks_; }
  [[nodiscard]] const Traffic& traffic() const { return traffic_; }

  // Brings `whole` (the model this was cut from) to this step's time, step count, structure
  // loads and positions (with their mounts) and break record: what a run's records read every
  // step. Not collective.
  void update_whole(Simulation& whole) const;
  // Gathers the whole state into `whole` on rank 0 (particles, bonds, contact history, structure
  // slots, plate shares, and update_whole's): a Simulation one process could have stepped to
  // here, for a snapshot or a checkpoint (which are then those of one process and resume on any
  // rank count). Elsewhere `whole` gets update_whole's only. Collective.
  void gather_into(Simulation& whole);
  // A stop all ranks agree on: the largest positive value (a signal) of any rank, else the most
  // negative (a caller's own reason), else 0. Collective.
  int agree_stop(int value);

  // Collective: Simulation::state_hash of the whole state; intact bonds and contact-list pairs
  // of the whole sheet.
  [[nodiscard]] std::uint64_t state_hash();
  [[nodiscard]] std::size_t intact_bonds();
  [[nodiscard]] std::size_t contact_pairs();

 private:
  struct Extent {  // of a model along x, and its halo [m]
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, halo = 0.0;
  };
  static Extent extent_of(const Simulation& whole);
  struct ParticleRecord;
  struct BondRecord;
  struct PairRecord;
  struct Incoming;

  static ParticleRecord record_of(const Simulation& sim, std::size_t k);
  static BondRecord bond_record(const Simulation& sim, std::size_t b, std::uint32_t gid);
  static bool pair_less(const PairRecord& a, const PairRecord& b);
  std::uint64_t sum(std::uint64_t mine);  // over the ranks; collective
  [[nodiscard]] std::vector<int> destinations(double x) const;
  [[nodiscard]] int owner_of(double x) const;
  // New cuts from the owned particles' counts, and the halo; collective.
  void balance();
  // Migration at a neighbour rebuild; collective.
  void redistribute();
  // Takes a rank's new particles (by id), bonds and pair history as its local state.
  void adopt(Incoming in);
  void exchange_breaks_and_hits();
  void exchange_ghost_loads();
  void update_plate_shares();
  std::vector<Bytes> exchange(const std::vector<Bytes>& to);
  std::vector<Bytes> all_gather(const Bytes& mine);
  double max(double value);

  Communicator& comm_;
  Simulation local_;
  std::size_t n_global_ = 0;
  bool applied_ = false;                 // the model has constant applied loads per particle
  std::size_t slot_width_ = 0;           // structure contact slots per particle, all structures
  std::vector<std::uint8_t> owned_;      // per local particle
  std::vector<std::uint32_t> bond_gid_;  // per local bond: its global index
  std::vector<std::vector<std::uint32_t>> send_, recv_;  // ghost lists by rank (local indices)
  std::vector<double> cuts_;
  double halo_ = 0.0;
  std::uint64_t redistributions_ = 0;
  std::vector<BondBreak> breaks_;
  Traffic traffic_;
  // the whole sheet's bond graph and cells, for the plate shares
  bool shares_ = false;
  std::vector<std::uint32_t> g_bond_i_, g_bond_j_;
  std::vector<std::uint8_t> g_intact_;
  // and every bond's static data: a broken bond is not sent when particles migrate (its ends may
  // lie further apart than the halo) but made again, with its contact offset, on every rank that
  // holds both its ends
  std::vector<double> g_bond_radius_, g_bond_offset_, g_bond_strength_;
  std::vector<double> g_cell_area_;
  std::vector<double> g_share_;  // each particle's share (by id)
  UnionFind pieces_{0};
  std::vector<double> piece_cells_;
};

}  // namespace icedem
