#include "icedem/engine/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "icedem/math/fnv.hpp"

namespace icedem {

// A particle as it migrates: its state, its constant applied loads, and (after the record in a
// message) every structure's contact slots.
struct DistributedSimulation::ParticleRecord {
  Vec3 x, v, w, f, torque, x0, fa, ta;
  Quat q;
  double r, inv_m, inv_i, m, cell_area;
  std::uint32_t id;
  std::uint8_t held;
};

// A bond (intact or broken) with its elastic state; i and j are particle ids.
struct DistributedSimulation::BondRecord {
  std::uint32_t gid, i, j;
  BondState state;
  double radius, offset, strength, fn, mn;
  Vec3 fs, ms;
};

// The tangential history of a contact-list pair (particle ids, i < j).
struct DistributedSimulation::PairRecord {
  std::uint32_t i, j;
  Vec3 xi;
};

struct DistributedSimulation::Incoming {
  std::vector<ParticleRecord> particles;
  std::vector<WallSlot> slots;  // slot_width_ per particle, in the particles' order
  std::vector<BondRecord> bonds;
  std::vector<PairRecord> pairs;
};

namespace {

constexpr std::size_t kBins = 1024;  // of the histogram the cuts are placed on

bool all_bits_zero(const Vec3& v) {
  static constexpr unsigned char zero[sizeof(Vec3)]{};
  return std::memcmp(&v, zero, sizeof(Vec3)) == 0;
}

std::size_t bin_of(double x, double lo, double hi) {
  if (!(hi > lo)) return 0;
  const double s = (x - lo) / (hi - lo) * static_cast<double>(kBins);
  if (!(s > 0.0)) return 0;
  return std::min(kBins - 1, static_cast<std::size_t>(s));
}

// Cuts between `ranks` slabs, at the bin edges where the running count of particles passes each
// rank's share (integers: the same on every rank).
std::vector<double> balanced_cuts(const std::vector<std::uint64_t>& hist, double lo, double hi,
                                  int ranks) {
  const auto n = static_cast<std::size_t>(ranks);
  std::vector<double> cuts(n + 1, lo);
  cuts.front() = -std::numeric_limits<double>::infinity();
  cuts.back() = std::numeric_limits<double>::infinity();
  const std::uint64_t total = std::accumulate(hist.begin(), hist.end(), std::uint64_t{0});
  std::uint64_t below = 0;
  std::size_t edge = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const std::uint64_t target = (k * total + n - 1) / n;
    while (edge < hist.size() && below < target) below += hist[edge++];
    cuts[k] = lo + (hi - lo) * static_cast<double>(edge) / static_cast<double>(kBins);
  }
  return cuts;
}

// Appends particle k's contact slots of every structure to `out`.
void append_slots(const std::vector<Structure>& structures, std::size_t k,
                  std::vector<WallSlot>& out) {
  for (const Structure& s : structures) {
    const auto kh = static_cast<std::size_t>(s.max_hits());
    out.insert(out.end(), s.slots.begin() + static_cast<std::ptrdiff_t>(k * kh),
               s.slots.begin() + static_cast<std::ptrdiff_t>((k + 1) * kh));
  }
}

std::vector<int> intersection(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> both;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  return both;
}

}  // namespace

DistributedSimulation::ParticleRecord DistributedSimulation::record_of(const Simulation& sim,
                                                                       std::size_t k) {
  const ParticleStore& ps = sim.particles;
  const bool fa = sim.applied_force.size() == ps.size(),
             ta = sim.applied_torque.size() == ps.size();
  return {ps.x[k],
          ps.v[k],
          ps.w[k],
          ps.f[k],
          ps.torque[k],
          ps.x0[k],
          fa ? sim.applied_force[k] : Vec3{},
          ta ? sim.applied_torque[k] : Vec3{},
          ps.q[k],
          ps.r[k],
          ps.inv_m[k],
          ps.inv_i[k],
          ps.m[k],
          ps.cell_area[k],
          ps.id[k],
          ps.held[k]};
}

DistributedSimulation::BondRecord DistributedSimulation::bond_record(const Simulation& sim,
                                                                     std::size_t b,
                                                                     std::uint32_t gid) {
  const BondStore& bs = sim.bonds;
  const ParticleStore& ps = sim.particles;
  return {gid,
          ps.id[bs.i[b]],
          ps.id[bs.j[b]],
          bs.state[b],
          bs.radius[b],
          bs.contact_offset[b],
          bs.strength[b],
          bs.fn[b],
          bs.mn[b],
          bs.fs[b],
          bs.ms[b]};
}

bool DistributedSimulation::pair_less(const PairRecord& a, const PairRecord& b) {
  return a.i != b.i ? a.i < b.i : a.j < b.j;
}

DistributedSimulation::DistributedSimulation(const Simulation& whole, Communicator& comm)
    : comm_(comm), local_(whole.params()) {
  if (!whole.prepared_) {
    throw std::invalid_argument("DistributedSimulation: prepare() the model before it is cut");
  }
  const ParticleStore& ps = whole.particles;
  n_global_ = ps.size();
  for (std::size_t p = 0; p < n_global_; ++p) {
    if (ps.id[p] != p) {
      throw std::invalid_argument("DistributedSimulation: particle ids must be 0..n-1 in order");
    }
  }
  local_.params_.skin = whole.params_.skin;
  local_.neighbors.set_skin(whole.params_.skin);
  local_.dt_ = whole.dt_;
  local_.time_ = whole.time_;
  local_.step_ = whole.step_;
  local_.contact_offsets_ = whole.contact_offsets_;
  local_.structures = whole.structures;
  local_.shares_from_outside_ = true;
  local_.log_hits_ = true;
  local_.prepared_ = true;
  applied_ = whole.applied_force.size() == n_global_ || whole.applied_torque.size() == n_global_;
  slot_width_ = 0;
  for (const Structure& s : whole.structures) slot_width_ += static_cast<std::size_t>(s.max_hits());

  const BondStore& bs = whole.bonds;
  g_bond_i_ = bs.i;
  g_bond_j_ = bs.j;
  g_bond_radius_ = bs.radius;
  g_bond_offset_ = bs.contact_offset;
  g_bond_strength_ = bs.strength;
  g_intact_.resize(bs.size());
  for (std::size_t b = 0; b < bs.size(); ++b) g_intact_[b] = bs.state[b] == BondState::intact;
  g_cell_area_ = ps.cell_area;
  breaks_ = whole.breaks;  // a model restored from a checkpoint has broken some already
  shares_ = !whole.plate_share_.empty();
  g_share_ = whole.plate_share_;

  // the first cuts and halo, from the whole model (every rank holds it)
  const Extent e = extent_of(whole);
  check_ranks(whole, comm_.size());
  halo_ = e.halo;
  std::vector<std::uint64_t> hist(kBins, 0);
  for (std::size_t p = 0; p < n_global_; ++p) ++hist[bin_of(ps.x[p].x, e.lo, e.hi)];
  cuts_ = balanced_cuts(hist, e.lo, e.hi, comm_.size());

  // this rank's particles, the bonds and pair history among them
  Incoming in;
  const int me = comm_.rank();
  std::vector<std::uint8_t> here(n_global_, 0);
  for (std::size_t p = 0; p < n_global_; ++p) {
    const std::vector<int> d = destinations(ps.x[p].x);
    if (!std::binary_search(d.begin(), d.end(), me)) continue;
    here[p] = 1;
    in.particles.push_back(record_of(whole, p));
    append_slots(whole.structures, p, in.slots);
  }
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (!here[bs.i[b]] || !here[bs.j[b]]) continue;
    in.bonds.push_back(bond_record(whole, b, static_cast<std::uint32_t>(b)));
  }
  const NeighborList& nl = whole.neighbors;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    if (here[nl.pair_i[k]] && here[nl.pair_j[k]] && !all_bits_zero(nl.xi[k]))
      in.pairs.push_back({nl.pair_i[k], nl.pair_j[k], nl.xi[k]});
  }
  adopt(std::move(in));
}

DistributedSimulation::Extent DistributedSimulation::extent_of(const Simulation& whole) {
  const ParticleStore& ps = whole.particles;
  const BondStore& bs = whole.bonds;
  Extent e;
  double rmax = 0.0, lmax = 0.0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    e.lo = std::min(e.lo, ps.x[p].x);
    e.hi = std::max(e.hi, ps.x[p].x);
    rmax = std::max(rmax, ps.r[p]);
  }
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (bs.state[b] == BondState::intact)
      lmax = std::max(lmax, norm(ps.x[bs.j[b]] - ps.x[bs.i[b]]));
  }
  const double skin = whole.params_.skin;
  e.halo = std::max(2.0 * rmax + skin, lmax) + skin;
  return e;
}

void DistributedSimulation::check_ranks(const Simulation& whole, int ranks) {
  const Extent e = extent_of(whole);
  const double length = whole.particles.size() > 0 ? e.hi - e.lo : 0.0;
  if (ranks > 1 && length / ranks < e.halo) {
    const int most = std::max(1, static_cast<int>(std::floor(length / e.halo)));
    throw TooManyRanks(fmt::format(
        "{} ranks would cut the model's {:.4g} m along x into slabs of {:.3g} m, narrower than "
        "the halo of {:.3g} m that each rank copies from its neighbours (the largest bond or "
        "contact reach plus the skin): run on at most {} rank{}",
        ranks, length, length / ranks, e.halo, most, most == 1 ? "" : "s"));
  }
}

int DistributedSimulation::owner_of(double x) const {
  int r = 0;
  while (r + 1 < comm_.size() && x >= cuts_[static_cast<std::size_t>(r) + 1]) ++r;
  return r;
}

std::vector<int> DistributedSimulation::destinations(double x) const {
  std::vector<int> d;
  for (int r = 0; r < comm_.size(); ++r) {
    const auto k = static_cast<std::size_t>(r);
    if (x >= cuts_[k] - halo_ && x < cuts_[k + 1] + halo_) d.push_back(r);
  }
  return d;
}

std::size_t DistributedSimulation::owned_count() const {
  return static_cast<std::size_t>(std::count(owned_.begin(), owned_.end(), std::uint8_t{1}));
}

void DistributedSimulation::adopt(Incoming in) {
  const std::size_t n = in.particles.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&in](std::size_t a, std::size_t b) {
    return in.particles[a].id < in.particles[b].id;
  });
  ParticleStore ps;
  local_.applied_force.clear();
  local_.applied_torque.clear();
  for (Structure& s : local_.structures) s.slots.clear();
  owned_.assign(n, 0);
  std::vector<int> owner(n, 0);
  const int me = comm_.rank();
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleRecord& p = in.particles[order[k]];
    const auto i = ps.add(p.x, p.r, 1.0);
    ps.v[i] = p.v;
    ps.w[i] = p.w;
    ps.f[i] = p.f;
    ps.torque[i] = p.torque;
    ps.q[i] = p.q;
    ps.inv_m[i] = p.inv_m;
    ps.inv_i[i] = p.inv_i;
    ps.m[i] = p.m;
    ps.held[i] = p.held;
    ps.x0[i] = p.x0;
    ps.id[i] = p.id;
    ps.cell_area[i] = p.cell_area;
    if (applied_) {
      local_.applied_force.push_back(p.fa);
      local_.applied_torque.push_back(p.ta);
    }
    std::size_t at = order[k] * slot_width_;
    for (Structure& s : local_.structures) {
      const auto kh = static_cast<std::size_t>(s.max_hits());
      s.slots.insert(s.slots.end(), in.slots.begin() + static_cast<std::ptrdiff_t>(at),
                     in.slots.begin() + static_cast<std::ptrdiff_t>(at + kh));
      at += kh;
    }
    owner[k] = owner_of(p.x.x);
    owned_[k] = owner[k] == me ? 1 : 0;
  }
  ps.release_spare_capacity();  // the stores grew by doubling
  local_.particles = std::move(ps);
  const std::vector<std::uint32_t>& ids = local_.particles.id;
  const auto local_of = [&ids](std::uint32_t id) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    if (it == ids.end() || *it != id) {
      throw std::logic_error(fmt::format("decomposition: particle {} missing on its rank", id));
    }
    return static_cast<std::uint32_t>(it - ids.begin());
  };

  // the broken bonds between this rank's particles, from the whole sheet's table (a migration
  // sends intact bonds only)
  std::vector<std::uint8_t> here(n_global_, 0);
  for (const std::uint32_t id : ids) here[id] = 1;
  std::vector<std::uint8_t> received(g_intact_.size(), 0);
  for (const BondRecord& r : in.bonds) received[r.gid] = 1;
  for (std::size_t b = 0; b < g_intact_.size(); ++b) {
    if (g_intact_[b] || received[b] || !here[g_bond_i_[b]] || !here[g_bond_j_[b]]) continue;
    in.bonds.push_back({static_cast<std::uint32_t>(b), g_bond_i_[b], g_bond_j_[b],
                        BondState::broken, g_bond_radius_[b], g_bond_offset_[b],
                        g_bond_strength_[b], 0.0, 0.0, Vec3{}, Vec3{}});
  }
  std::sort(in.bonds.begin(), in.bonds.end(),
            [](const BondRecord& a, const BondRecord& b) { return a.gid < b.gid; });
  BondStore bs;
  bond_gid_.clear();
  for (const BondRecord& r : in.bonds) {
    if (!bond_gid_.empty() && bond_gid_.back() == r.gid) continue;  // sent twice
    bs.add(local_of(r.i), local_of(r.j), r.radius, r.offset);
    const std::size_t b = bs.size() - 1;
    bs.state[b] = r.state;
    bs.strength[b] = r.strength;
    bs.fn[b] = r.fn;
    bs.fs[b] = r.fs;
    bs.mn[b] = r.mn;
    bs.ms[b] = r.ms;
    bond_gid_.push_back(r.gid);
  }
  bs.build_adjacency(n);
  bs.release_spare_capacity();
  local_.bonds = std::move(bs);

  // the list is built afresh (its own carry works on local indices, which have changed) and the
  // history taken from the pairs' records
  NeighborList& nl = local_.neighbors;
  nl.start.clear();
  local_.rebuild_neighbors();
  std::sort(in.pairs.begin(), in.pairs.end(), pair_less);
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = ids[nl.pair_i[k]], j = ids[nl.pair_j[k]];
    const auto it =
        std::lower_bound(in.pairs.begin(), in.pairs.end(), PairRecord{i, j, {}}, pair_less);
    nl.xi[k] = it != in.pairs.end() && it->i == i && it->j == j ? it->xi : Vec3{};
  }

  local_.block_sums_.assign(2 * ((n + reduction_block - 1) / reduction_block + 1), Vec3{});
  local_.in_contact_as_i_.assign(n, 0);
  local_.in_contact_as_j_.assign(n, 0);
  local_.hit_logs_.resize(local_.structures.size());
  for (std::size_t s = 0; s < local_.structures.size(); ++s) {
    const auto kh = static_cast<std::size_t>(local_.structures[s].max_hits());
    local_.hit_logs_[s].count.assign(n, 0);
    local_.hit_logs_[s].force.assign(n * kh, Vec3{});
    local_.hit_logs_[s].moment.assign(n * kh, Vec3{});
  }
  local_.plate_share_.clear();
  if (shares_) {
    for (std::size_t k = 0; k < n; ++k) local_.plate_share_.push_back(g_share_[ids[k]]);
  }
  local_.use_threads();

  const auto ranks = static_cast<std::size_t>(comm_.size());
  send_.assign(ranks, {});
  recv_.assign(ranks, {});
  for (std::size_t k = 0; k < n; ++k) {
    if (owned_[k]) {
      for (const int r : destinations(local_.particles.x[k].x)) {
        if (r != me) send_[static_cast<std::size_t>(r)].push_back(static_cast<std::uint32_t>(k));
      }
    } else {
      recv_[static_cast<std::size_t>(owner[k])].push_back(static_cast<std::uint32_t>(k));
    }
  }
}

std::vector<Bytes> DistributedSimulation::exchange(const std::vector<Bytes>& to) {
  for (std::size_t r = 0; r < to.size(); ++r) {
    if (static_cast<int>(r) == comm_.rank() || to[r].empty()) continue;
    traffic_.bytes += to[r].size();
    ++traffic_.messages;
  }
  ++traffic_.collectives;
  return comm_.exchange(to);
}

std::vector<Bytes> DistributedSimulation::all_gather(const Bytes& mine) {
  if (!mine.empty()) {
    const auto others = static_cast<std::uint64_t>(comm_.size() - 1);
    traffic_.bytes += mine.size() * others;
    traffic_.messages += others;
  }
  ++traffic_.collectives;
  return comm_.all_gather(mine);
}

double DistributedSimulation::max(double value) {
  traffic_.bytes += sizeof(double) * static_cast<std::uint64_t>(comm_.size() - 1);
  traffic_.messages += static_cast<std::uint64_t>(comm_.size() - 1);
  ++traffic_.collectives;
  return comm_.max(value);
}

void DistributedSimulation::balance() {
  const ParticleStore& ps = local_.particles;
  const std::size_t n = ps.size();
  double hi = -std::numeric_limits<double>::infinity(), neg_lo = hi, rmax = 0.0, lmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    rmax = std::max(rmax, ps.r[k]);
    if (!owned_[k]) continue;
    hi = std::max(hi, ps.x[k].x);
    neg_lo = std::max(neg_lo, -ps.x[k].x);
  }
  const BondStore& bs = local_.bonds;
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (bs.state[b] == BondState::intact && owned_[bs.i[b]])
      lmax = std::max(lmax, norm(ps.x[bs.j[b]] - ps.x[bs.i[b]]));
  }
  Bytes mine;
  ByteWriter w(mine);
  for (const double v : {hi, neg_lo, rmax, lmax}) w.put(v);
  double all[4] = {hi, neg_lo, rmax, lmax};
  for (const Bytes& b : all_gather(mine)) {
    ByteReader rd(b);
    for (double& a : all) a = std::max(a, rd.get<double>());
  }
  const double lo = -all[1];
  hi = all[0];
  std::vector<std::uint64_t> hist(kBins, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (owned_[k]) ++hist[bin_of(ps.x[k].x, lo, hi)];
  }
  Bytes counts;
  ByteWriter wc(counts);
  for (const std::uint64_t c : hist) wc.put(c);
  std::fill(hist.begin(), hist.end(), 0);
  for (const Bytes& b : all_gather(counts)) {
    ByteReader rd(b);
    for (std::uint64_t& c : hist) c += rd.get<std::uint64_t>();
  }
  if (hi >= lo) cuts_ = balanced_cuts(hist, lo, hi, comm_.size());
  const double skin = local_.params_.skin;
  halo_ = std::max(2.0 * all[2] + skin, all[3]) + skin;
}

void DistributedSimulation::redistribute() {
  // a position that is not finite has no slab: every rank stops, as one process's rebuild does
  std::optional<std::uint32_t> bad;
  for (std::size_t k = 0; k < local_.particles.size() && !bad; ++k) {
    if (owned_[k] && !is_finite(local_.particles.x[k])) bad = local_.particles.id[k];
  }
  if (max(bad ? 1.0 : 0.0) > 0.0) {
    throw NonFiniteState(
        bad ? fmt::format("non-finite position of particle {} at step {} (t = {:.6g} s): the "
                          "time step is probably too large",
                          *bad, local_.step_, local_.time_)
            : fmt::format("non-finite state at step {} (t = {:.6g} s) on another rank",
                          local_.step_, local_.time_),
        local_.step_, bad.value_or(0));
  }
  balance();
  const ParticleStore& ps = local_.particles;
  const std::size_t n = ps.size();
  const auto ranks = static_cast<std::size_t>(comm_.size());
  std::vector<std::vector<int>> dest(n);
  for (std::size_t k = 0; k < n; ++k) dest[k] = destinations(ps.x[k].x);

  std::vector<Incoming> out(ranks);
  for (std::size_t k = 0; k < n; ++k) {
    if (!owned_[k]) continue;
    const ParticleRecord rec = record_of(local_, k);
    for (const int r : dest[k]) {
      Incoming& o = out[static_cast<std::size_t>(r)];
      o.particles.push_back(rec);
      append_slots(local_.structures, k, o.slots);
    }
  }
  const BondStore& bs = local_.bonds;
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (!owned_[bs.i[b]] || bs.state[b] != BondState::intact) continue;
    const BondRecord rec = bond_record(local_, b, bond_gid_[b]);
    for (const int r : intersection(dest[bs.i[b]], dest[bs.j[b]]))
      out[static_cast<std::size_t>(r)].bonds.push_back(rec);
  }
  const NeighborList& nl = local_.neighbors;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = nl.pair_i[k], j = nl.pair_j[k];
    if (!owned_[i] || all_bits_zero(nl.xi[k])) continue;
    for (const int r : intersection(dest[i], dest[j]))
      out[static_cast<std::size_t>(r)].pairs.push_back({ps.id[i], ps.id[j], nl.xi[k]});
  }

  std::vector<Bytes> messages(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    ByteWriter w(messages[r]);
    const Incoming& o = out[r];
    w.put(static_cast<std::uint64_t>(o.particles.size()));
    for (const ParticleRecord& p : o.particles) w.put(p);
    for (const WallSlot& s : o.slots) w.put(s);
    w.put(static_cast<std::uint64_t>(o.bonds.size()));
    for (const BondRecord& b : o.bonds) w.put(b);
    w.put(static_cast<std::uint64_t>(o.pairs.size()));
    for (const PairRecord& p : o.pairs) w.put(p);
  }
  out.clear();
  Incoming in;
  for (const Bytes& m : exchange(messages)) {
    ByteReader rd(m);
    const auto np = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < np; ++k) in.particles.push_back(rd.get<ParticleRecord>());
    for (std::uint64_t k = 0; k < np * slot_width_; ++k) in.slots.push_back(rd.get<WallSlot>());
    const auto nb = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < nb; ++k) in.bonds.push_back(rd.get<BondRecord>());
    const auto nq = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < nq; ++k) in.pairs.push_back(rd.get<PairRecord>());
  }
  adopt(std::move(in));
  ++redistributions_;
}

void DistributedSimulation::exchange_breaks_and_hits() {
  Simulation& s = local_;
  Bytes mine;
  ByteWriter w(mine);
  // each break once: the owner of the bond's first particle tells it
  std::vector<BondBreak> told;
  for (BondBreak b : s.breaks) {
    if (!owned_[s.bonds.i[b.bond]]) continue;
    b.bond = bond_gid_[b.bond];
    told.push_back(b);
  }
  s.breaks.clear();
  w.put(static_cast<std::uint64_t>(told.size()));
  for (const BondBreak& b : told) w.put(b);
  const std::size_t n = s.particles.size();
  for (std::size_t si = 0; si < s.structures.size(); ++si) {
    const Simulation::HitLog& log = s.hit_logs_[si];
    const auto kh = static_cast<std::size_t>(s.structures[si].max_hits());
    std::uint64_t touching = 0;
    for (std::size_t k = 0; k < n; ++k) touching += owned_[k] && log.count[k] > 0 ? 1 : 0;
    w.put(touching);
    for (std::size_t k = 0; k < n; ++k) {
      if (!owned_[k] || log.count[k] == 0) continue;
      w.put(s.particles.id[k]);
      w.put(log.count[k]);
      for (std::size_t h = 0; h < log.count[k]; ++h) {
        w.put(log.force[k * kh + h]);
        w.put(log.moment[k * kh + h]);
      }
    }
  }
  const std::vector<Bytes> all = all_gather(mine);

  struct Hit {
    std::uint32_t id;
    std::uint8_t count;
    std::size_t at;  // its first term in terms
  };
  std::vector<std::vector<Hit>> hits(s.structures.size());
  std::vector<Vec3> terms;
  std::vector<BondBreak> broke;
  for (const Bytes& m : all) {
    ByteReader rd(m);
    const auto nb = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < nb; ++k) broke.push_back(rd.get<BondBreak>());
    for (std::size_t si = 0; si < s.structures.size(); ++si) {
      const auto nh = rd.get<std::uint64_t>();
      for (std::uint64_t k = 0; k < nh; ++k) {
        Hit hit{rd.get<std::uint32_t>(), rd.get<std::uint8_t>(), terms.size()};
        for (std::size_t h = 0; h < hit.count; ++h) {
          terms.push_back(rd.get<Vec3>());
          terms.push_back(rd.get<Vec3>());
        }
        hits[si].push_back(hit);
      }
    }
  }
  if (!broke.empty()) {
    std::stable_sort(broke.begin(), broke.end(),
                     [](const BondBreak& a, const BondBreak& b) { return a.bond < b.bond; });
    for (const BondBreak& b : broke) g_intact_[b.bond] = 0;
    breaks_.insert(breaks_.end(), broke.begin(), broke.end());
    if (shares_) update_plate_shares();
  }
  // the structures' sums in one process's order: per block of particle ids, then the blocks
  const std::size_t blocks = (n_global_ + reduction_block - 1) / reduction_block;
  for (std::size_t si = 0; si < s.structures.size(); ++si) {
    std::vector<Hit>& list = hits[si];
    std::sort(list.begin(), list.end(), [](const Hit& a, const Hit& b) { return a.id < b.id; });
    Structure& st = s.structures[si];
    st.force = st.moment = Vec3{};
    st.contacts = 0;
    std::size_t e = 0;
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      Vec3 bf, bm;
      while (e < list.size() && list[e].id < (blk + 1) * reduction_block) {
        for (std::size_t h = 0; h < list[e].count; ++h) {
          bf -= terms[list[e].at + 2 * h];
          bm -= terms[list[e].at + 2 * h + 1];
        }
        st.contacts += list[e].count;
        ++e;
      }
      st.force += bf;
      st.moment += bm;
    }
  }
}

void DistributedSimulation::update_plate_shares() {
  // Simulation::update_plate_shares on the whole sheet's graph: the same passes in the same order
  const WaterLaw& water = local_.params_.water;
  pieces_.reset(n_global_);
  for (std::size_t b = 0; b < g_intact_.size(); ++b) {
    if (g_intact_[b]) pieces_.unite(g_bond_i_[b], g_bond_j_[b]);
  }
  piece_cells_.assign(n_global_, 0.0);
  for (std::size_t p = 0; p < n_global_; ++p)
    piece_cells_[pieces_.find(static_cast<std::uint32_t>(p))] += g_cell_area_[p];
  for (std::size_t p = 0; p < n_global_; ++p)
    g_share_[p] = water.plate_share(piece_cells_[pieces_.find(static_cast<std::uint32_t>(p))]);
  const std::vector<std::uint32_t>& ids = local_.particles.id;
  for (std::size_t k = 0; k < ids.size(); ++k) local_.plate_share_[k] = g_share_[ids[k]];
}

void DistributedSimulation::exchange_ghost_loads() {
  ParticleStore& ps = local_.particles;
  const auto ranks = static_cast<std::size_t>(comm_.size());
  std::vector<Bytes> out(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    ByteWriter w(out[r]);
    for (const std::uint32_t k : send_[r]) {
      w.put(ps.f[k]);
      w.put(ps.torque[k]);
    }
  }
  const std::vector<Bytes> in = exchange(out);
  for (std::size_t r = 0; r < ranks; ++r) {
    ByteReader rd(in[r]);
    for (const std::uint32_t k : recv_[r]) {
      ps.f[k] = rd.get<Vec3>();
      ps.torque[k] = rd.get<Vec3>();
    }
  }
}

void DistributedSimulation::step() {
  Simulation& s = local_;
  s.use_threads();
  // the stages of Simulation::step, with the messages between them
  s.moved2_ = s.kick_drift();
  s.move_structures();
  s.time_ += s.dt_;
  ++s.step_;
  // ghosts are bitwise copies: the largest over every rank's particles is one process's
  if (s.neighbors.needs_rebuild(max(s.moved2_))) redistribute();
  const double dt = s.dt_;
  s.compute_bond_loads(dt);
  s.compute_contact_loads(dt);
  s.gather_pair_loads();
  for (Simulation::HitLog& log : s.hit_logs_) std::fill(log.count.begin(), log.count.end(), 0);
  s.compute_structure_loads(dt);
  exchange_breaks_and_hits();
  if (s.params_.water_enabled) s.apply_water_loads();
  exchange_ghost_loads();
  std::optional<NonFiniteState> error;
  try {
    s.kick();
  } catch (const NonFiniteState& e) {
    error = e;
  }
  if (max(error ? 1.0 : 0.0) > 0.0) {
    if (error) throw *error;
    throw NonFiniteState(
        fmt::format("non-finite state at step {} (t = {:.6g} s) on another rank", s.step_, s.time_),
        s.step_, 0);
  }
  s.kick_mounts();
}

void DistributedSimulation::update_whole(Simulation& whole) const {
  whole.time_ = local_.time_;
  whole.step_ = local_.step_;
  for (std::size_t k = 0; k < whole.structures.size(); ++k) {
    Structure& w = whole.structures[k];
    const Structure& l = local_.structures[k];
    w.position = l.position;
    w.velocity = l.velocity;
    w.force = l.force;
    w.moment = l.moment;
    w.contacts = l.contacts;
    w.mount = l.mount;
    w.base = l.base;
  }
  if (whole.breaks.size() < breaks_.size()) {
    whole.breaks.insert(whole.breaks.end(),
                        breaks_.begin() + static_cast<std::ptrdiff_t>(whole.breaks.size()),
                        breaks_.end());
  }
}

void DistributedSimulation::gather_into(Simulation& whole) {
  update_whole(whole);
  const ParticleStore& ps = local_.particles;
  const std::size_t n = ps.size();
  std::vector<Bytes> to(static_cast<std::size_t>(comm_.size()));
  ByteWriter w(to[0]);
  std::uint64_t owned = 0;
  for (std::size_t k = 0; k < n; ++k) owned += owned_[k];
  w.put(owned);
  for (std::size_t k = 0; k < n; ++k) {
    if (!owned_[k]) continue;
    w.put(ps.id[k]);
    for (const Vec3* v : {&ps.x[k], &ps.v[k], &ps.w[k], &ps.f[k], &ps.torque[k]}) w.put(*v);
    w.put(ps.q[k]);
    for (const Structure& st : local_.structures) {
      const auto kh = static_cast<std::size_t>(st.max_hits());
      for (std::size_t h = 0; h < kh; ++h) w.put(st.slots[k * kh + h]);
    }
  }
  const BondStore& bs = local_.bonds;
  std::uint64_t bonds = 0;
  for (std::size_t b = 0; b < bs.size(); ++b)
    bonds += owned_[bs.i[b]] && bs.state[b] == BondState::intact ? 1 : 0;
  w.put(bonds);
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (!owned_[bs.i[b]] || bs.state[b] != BondState::intact) continue;
    w.put(bond_record(local_, b, bond_gid_[b]));
  }
  const NeighborList& nl = local_.neighbors;
  std::vector<PairRecord> pairs;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    if (owned_[nl.pair_i[k]] && !all_bits_zero(nl.xi[k]))
      pairs.push_back({ps.id[nl.pair_i[k]], ps.id[nl.pair_j[k]], nl.xi[k]});
  }
  w.put(static_cast<std::uint64_t>(pairs.size()));
  for (const PairRecord& p : pairs) w.put(p);
  const std::vector<Bytes> in = exchange(to);
  if (comm_.rank() != 0) return;

  ParticleStore& wp = whole.particles;
  BondStore& wb = whole.bonds;
  pairs.clear();
  for (const Bytes& m : in) {
    if (m.empty()) continue;
    ByteReader rd(m);
    const auto np = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < np; ++k) {
      const auto id = rd.get<std::uint32_t>();
      for (std::vector<Vec3>* v : {&wp.x, &wp.v, &wp.w, &wp.f, &wp.torque})
        (*v)[id] = rd.get<Vec3>();
      wp.q[id] = rd.get<Quat>();
      for (Structure& st : whole.structures) {
        const auto kh = static_cast<std::size_t>(st.max_hits());
        for (std::size_t h = 0; h < kh; ++h) st.slots[id * kh + h] = rd.get<WallSlot>();
      }
    }
    const auto nb = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < nb; ++k) {
      const auto r = rd.get<BondRecord>();
      wb.state[r.gid] = r.state;
      wb.fn[r.gid] = r.fn;
      wb.fs[r.gid] = r.fs;
      wb.mn[r.gid] = r.mn;
      wb.ms[r.gid] = r.ms;
    }
    const auto nq = rd.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < nq; ++k) pairs.push_back(rd.get<PairRecord>());
  }
  // every bond broken so far, as one process leaves it: no elastic state, output slots of zeros
  // (the particles' gather adds them unread)
  for (std::size_t b = 0; b < g_intact_.size(); ++b) {
    if (g_intact_[b]) continue;
    wb.state[b] = BondState::broken;
    wb.fn[b] = wb.mn[b] = 0.0;
    wb.fs[b] = wb.ms[b] = Vec3{};
    wb.force_i[b] = wb.moment_i[b] = wb.moment_j[b] = Vec3{};
  }
  // the contact list afresh at these positions, with the gathered history
  whole.neighbors.start.clear();
  whole.rebuild_neighbors();
  std::sort(pairs.begin(), pairs.end(), pair_less);
  NeighborList& wn = whole.neighbors;
  for (const PairRecord& p : pairs) {
    const std::uint32_t k = wn.find(p.i, p.j);
    if (k != NeighborList::no_pair) wn.xi[k] = p.xi;
  }
  if (shares_) whole.plate_share_ = g_share_;
}

int DistributedSimulation::agree_stop(int value) {
  // one maximum: a signal counts above any negative reason, which counts above none
  constexpr double reasons = 1 << 20;
  const double code = value > 0 ? reasons + value : value < 0 ? -value : 0.0;
  const double agreed = max(code);
  if (agreed >= reasons) return static_cast<int>(agreed - reasons);
  return -static_cast<int>(agreed);
}

std::uint64_t DistributedSimulation::state_hash() {
  const ParticleStore& ps = local_.particles;
  Bytes mine;
  ByteWriter w(mine);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    if (!owned_[k]) continue;
    w.put(ps.id[k]);
    w.put(ps.x[k]);
    w.put(ps.v[k]);
  }
  std::vector<Vec3> x(n_global_), v(n_global_);
  for (const Bytes& m : all_gather(mine)) {
    ByteReader rd(m);
    while (!rd.done()) {
      const auto id = rd.get<std::uint32_t>();
      x.at(id) = rd.get<Vec3>();
      v.at(id) = rd.get<Vec3>();
    }
  }
  Fnv1a h;
  for (std::size_t p = 0; p < n_global_; ++p) {
    for (int k = 0; k < 3; ++k) hash_double_le(h, x[p][k]);
    for (int k = 0; k < 3; ++k) hash_double_le(h, v[p][k]);
  }
  return h.h;
}

std::uint64_t DistributedSimulation::sum(std::uint64_t mine) {
  Bytes m;
  ByteWriter(m).put(mine);
  std::uint64_t total = 0;
  for (const Bytes& b : all_gather(m)) total += ByteReader(b).get<std::uint64_t>();
  return total;
}

std::size_t DistributedSimulation::intact_bonds() {
  std::uint64_t mine = 0;
  const BondStore& bs = local_.bonds;
  for (std::size_t b = 0; b < bs.size(); ++b)
    mine += bs.state[b] == BondState::intact && owned_[bs.i[b]] ? 1 : 0;
  return sum(mine);
}

std::size_t DistributedSimulation::contact_pairs() {
  std::uint64_t mine = 0;
  const NeighborList& nl = local_.neighbors;
  for (std::size_t k = 0; k < nl.size(); ++k) mine += owned_[nl.pair_i[k]] ? 1 : 0;
  return sum(mine);
}

}  // namespace icedem
