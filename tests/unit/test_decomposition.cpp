// One simulation over several ranks (engine/decomposition.hpp) against one process: the same
// bits for any rank count, with threads of this process as the ranks (ThreadWorld). The failure
// modes of bonded DEM over MPI each have a check here: a bond across a rank boundary that breaks,
// a particle that changes rank with live contact history, cuts that move in mid-run, and the
// whole state gathered onto rank 0 (what snapshots and checkpoints write) against one process's.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "icedem/engine/communicator.hpp"
#include "icedem/engine/decomposition.hpp"
#include "icedem/generate/bench_sheet.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"

namespace icedem {
namespace {

const std::string tiny_cone = std::string(ICEDEM_SOURCE_DIR) + "/tests/data/tiny-cone.toml";

std::uint64_t bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

// What a run records to compare: the state hash at the end, each step's structure load (bits),
// and the break record.
struct Record {
  std::uint64_t hash = 0;
  std::vector<std::uint64_t> loads;
  std::vector<BondBreak> breaks;
  // from the ranks: migrations, particles that left a rank with live contact history, breaks of
  // bonds whose particles had different owners, and whether the cuts moved
  std::uint64_t redistributions = 0;
  std::size_t moved_with_history = 0;
  std::size_t cross_breaks = 0;
  bool cuts_moved = false;
};

void record_loads(const std::vector<Structure>& structures, Record& r) {
  for (const Structure& s : structures) {
    for (int k = 0; k < 3; ++k) r.loads.push_back(bits(s.force[k]));
    r.loads.push_back(s.contacts);
    for (int k = 0; k < 3; ++k) r.loads.push_back(bits(s.mount.u[k]));
  }
}

Record serial(Simulation& sim, int steps) {
  Record r;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    record_loads(sim.structures, r);
  }
  r.hash = sim.state_hash();
  r.breaks = sim.breaks;
  return r;
}

// The ids of a rank's owned particles that have a touching pair with tangential history.
std::set<std::uint32_t> with_history(const DistributedSimulation& d) {
  const Simulation& s = d.local();
  const NeighborList& nl = s.neighbors;
  std::set<std::uint32_t> ids;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    if (!nl.touching[k] || nl.xi[k] == Vec3{}) continue;
    for (const std::uint32_t p : {nl.pair_i[k], nl.pair_j[k]}) {
      if (d.owns(p)) ids.insert(s.particles.id[p]);
    }
  }
  return ids;
}

// Every bit of the state one process steps: particles, bonds, contact history, structure slots,
// plate shares, breaks (`got` gathered from the ranks, `want` one process's).
void expect_same_state(const Simulation& got, const Simulation& want) {
  const auto same = [](const auto& a, const auto& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
  };
  const ParticleStore &g = got.particles, &w = want.particles;
  EXPECT_TRUE(same(g.x, w.x));
  EXPECT_TRUE(same(g.v, w.v));
  EXPECT_TRUE(same(g.w, w.w));
  EXPECT_TRUE(same(g.q, w.q));
  EXPECT_TRUE(same(g.f, w.f));
  EXPECT_TRUE(same(g.torque, w.torque));
  const BondStore &gb = got.bonds, &wb = want.bonds;
  EXPECT_TRUE(same(gb.state, wb.state));
  EXPECT_TRUE(same(gb.fn, wb.fn) && same(gb.fs, wb.fs) && same(gb.mn, wb.mn) && same(gb.ms, wb.ms));
  EXPECT_EQ(got.breaks.size(), want.breaks.size());
  EXPECT_TRUE(same(got.plate_shares(), want.plate_shares()));
  for (std::size_t s = 0; s < want.structures.size(); ++s) {
    const auto &a = got.structures[s].slots, &b = want.structures[s].slots;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].feature, b[k].feature) << "slot " << k;
      EXPECT_EQ(bits(a[k].xi.x), bits(b[k].xi.x)) << "slot " << k;
    }
  }
  std::size_t live = 0;
  const NeighborList &gn = got.neighbors, &wn = want.neighbors;
  for (std::size_t k = 0; k < wn.size(); ++k) {
    if (wn.xi[k] == Vec3{}) continue;
    ++live;
    const std::uint32_t at = gn.find(wn.pair_i[k], wn.pair_j[k]);
    ASSERT_NE(at, NeighborList::no_pair) << "pair " << wn.pair_i[k] << "-" << wn.pair_j[k];
    EXPECT_TRUE(same(std::vector<Vec3>{gn.xi[at]}, std::vector<Vec3>{wn.xi[k]}));
  }
  EXPECT_GT(live, 0u);  // some contact history was compared
}

// `steps` steps of `whole` cut over `ranks` threads; rank 0's record, with the counts summed.
// `at_end` (may be empty) is called on every rank's thread after the steps.
using AtEnd = std::function<void(DistributedSimulation&, int rank)>;
Record decomposed(const Simulation& whole, int ranks, int steps, const AtEnd& at_end = {}) {
  ThreadWorld world(ranks);
  std::vector<Record> records(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      Record& rec = records[static_cast<std::size_t>(r)];
      DistributedSimulation d(whole, world.rank(r));
      const std::vector<double> first_cuts = d.cuts();
      for (int k = 0; k < steps; ++k) {
        const std::set<std::uint32_t> before = with_history(d);
        const std::uint64_t migrations = d.redistributions();
        const std::size_t broken = d.breaks().size();
        d.step();
        record_loads(d.local().structures, rec);
        // breaks of this step whose particles lay on two ranks, counted by the owner of the
        // first (it holds both)
        const std::vector<std::uint32_t>& ids = d.local().particles.id;
        const auto at = [&ids](std::uint32_t id) {
          return static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), id) -
                                          ids.begin());
        };
        for (std::size_t b = broken; b < d.breaks().size(); ++b) {
          const BondBreak& br = d.breaks()[b];
          const std::size_t i = at(br.particle_i), j = at(br.particle_j);
          if (i < ids.size() && ids[i] == br.particle_i && d.owns(i) && j < ids.size() &&
              ids[j] == br.particle_j && !d.owns(j))
            ++rec.cross_breaks;
        }
        if (d.redistributions() != migrations) {
          // every particle with history that this rank owned and no longer owns has moved
          std::set<std::uint32_t> now;
          for (std::size_t p = 0; p < d.local().particles.size(); ++p) {
            if (d.owns(p)) now.insert(d.local().particles.id[p]);
          }
          for (const std::uint32_t id : before) rec.moved_with_history += now.count(id) == 0;
        }
      }
      rec.hash = d.state_hash();
      rec.breaks = d.breaks();
      if (at_end) at_end(d, r);
      rec.redistributions = d.redistributions();
      rec.cuts_moved = d.cuts() != first_cuts;
    });
  }
  for (auto& t : threads) t.join();
  Record out = records[0];
  for (int r = 1; r < ranks; ++r) {
    const Record& o = records[static_cast<std::size_t>(r)];
    EXPECT_EQ(o.hash, out.hash) << "rank " << r;
    EXPECT_EQ(o.loads, out.loads) << "rank " << r;
    EXPECT_EQ(o.breaks.size(), out.breaks.size()) << "rank " << r;
    out.moved_with_history += o.moved_with_history;
    out.cross_breaks += o.cross_breaks;
  }
  return out;
}

void expect_same_breaks(const std::vector<BondBreak>& a, const std::vector<BondBreak>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].step, b[k].step) << "break " << k;
    EXPECT_EQ(a[k].bond, b[k].bond) << "break " << k;
    EXPECT_EQ(a[k].particle_i, b[k].particle_i) << "break " << k;
    EXPECT_EQ(a[k].particle_j, b[k].particle_j) << "break " << k;
    EXPECT_EQ(bits(a[k].sigma), bits(b[k].sigma)) << "break " << k;
    EXPECT_EQ(bits(a[k].location.x), bits(b[k].location.x)) << "break " << k;
  }
}

TEST(ThreadWorld, ExchangesGathersAndTakesTheMaximum) {
  ThreadWorld world(3);
  std::vector<std::vector<Bytes>> got(3);
  std::vector<double> maxima(3);
  std::vector<std::thread> threads;
  for (int r = 0; r < 3; ++r) {
    threads.emplace_back([&, r] {
      Communicator& c = world.rank(r);
      std::vector<Bytes> to(3);
      for (int s = 0; s < 3; ++s) ByteWriter(to[static_cast<std::size_t>(s)]).put(10 * r + s);
      got[static_cast<std::size_t>(r)] = c.exchange(to);
      maxima[static_cast<std::size_t>(r)] = c.max(static_cast<double>(r) - 0.5);
    });
  }
  for (auto& t : threads) t.join();
  for (int r = 0; r < 3; ++r) {
    for (int s = 0; s < 3; ++s) {
      // rank r holds what rank s sent to it: 10 s + r
      EXPECT_EQ(
          ByteReader(got[static_cast<std::size_t>(r)][static_cast<std::size_t>(s)]).get<int>(),
          10 * s + r);
    }
    EXPECT_EQ(maxima[static_cast<std::size_t>(r)], 1.5);
  }
}

TEST(Decomposition, TheBenchSheetGivesOneProcessBitsOnOneToFourRanks) {
  // the peers' workload, its velocities a hundred times the benchmark's, and the whole sheet
  // (its held edges too) drifting at 0.3 m/s, so that the particles cross the cuts and the list
  // is rebuilt within the steps
  const auto fast = [] {
    auto sim = make_bench_sheet({.nx = 24, .ny = 20, .seed = 7, .threads = 1});
    for (Vec3& v : sim->particles.v) v = v * 100.0 + Vec3{0.3, 0.1, 0.0};
    return sim;
  };
  auto one = fast();
  const Record want = serial(*one, 2000);
  EXPECT_GT(one->neighbors.builds(), 2u);
  auto whole = fast();
  for (int ranks = 1; ranks <= 4; ++ranks) {
    const Record got = decomposed(*whole, ranks, 2000);
    EXPECT_EQ(got.hash, want.hash) << ranks << " ranks";
    EXPECT_GT(got.redistributions, 0u) << ranks << " ranks";
  }
}

TEST(Decomposition, TheTinyConeBreaksAlikeOnOneToFourAndEightRanks) {
  // the cone through a small floating sheet with the plate added mass shared by pieces: bonds
  // break (some across rank boundaries), pieces move over the cuts with their contact history,
  // the cuts move; state, every step's cone load and the break record are one process's
  const std::vector<Override> ov = {{"ice.mass_model", "\"solid\""},
                                    {"water.plate_added_mass", "true"},
                                    {"water.plate_added_mass_per_piece", "true"}};
  Model m1 = build_model(load_scenario(tiny_cone, ov), 1);
  const int steps = 8000;  // 0.125 s
  const Record want = serial(*m1.sim, steps);
  ASSERT_GT(want.breaks.size(), 20u);
  Model m2 = build_model(load_scenario(tiny_cone, ov), 1);
  for (const int ranks : {1, 2, 3, 4, 8}) {
    // the whole state gathered onto rank 0, as a snapshot or a checkpoint takes it (each rank
    // gathers into a model of its own)
    const AtEnd gather = [&](DistributedSimulation& d, int r) {
      Model mine = build_model(load_scenario(tiny_cone, ov), 1);
      d.gather_into(*mine.sim);
      if (r == 0) expect_same_state(*mine.sim, *m1.sim);
    };
    const Record got = decomposed(*m2.sim, ranks, steps, gather);
    EXPECT_EQ(got.hash, want.hash) << ranks << " ranks";
    EXPECT_EQ(got.loads, want.loads) << ranks << " ranks";
    expect_same_breaks(got.breaks, want.breaks);
    if (ranks == 8) {  // slabs of 75 mm: pieces cross them
      EXPECT_GT(got.cross_breaks, 0u) << ranks << " ranks";
      EXPECT_GT(got.moved_with_history, 0u) << ranks << " ranks";
      EXPECT_TRUE(got.cuts_moved) << ranks << " ranks";
    }
    std::cerr << ranks << " ranks: " << got.redistributions << " migrations, " << got.cross_breaks
              << " breaks across ranks, " << got.moved_with_history
              << " particles changed rank with contact history\n";
  }
}

TEST(Decomposition, AConeOnSpringsMovesAlikeOnThreeRanks) {
  // the structure's springs take the load summed from every rank's hits: the same motion
  const std::vector<Override> ov = {{"structure.mount_mass", "20"},
                                    {"structure.mount_frequency", "[8, 0, 0]"},
                                    {"structure.mount_damping", "[0.02, 0, 0]"}};
  Model m1 = build_model(load_scenario(tiny_cone, ov), 1);
  const int steps = 6000;  // 0.093 s: the cone meets the ice after 0.06 s
  const Record want = serial(*m1.sim, steps);
  ASSERT_TRUE(m1.sim->structures[0].mount.active());
  ASSERT_NE(m1.sim->structures[0].mount.u.x, 0.0);
  Model m2 = build_model(load_scenario(tiny_cone, ov), 1);
  const Record got = decomposed(*m2.sim, 3, steps);
  EXPECT_EQ(got.hash, want.hash);
  EXPECT_EQ(got.loads, want.loads);
  expect_same_breaks(got.breaks, want.breaks);
}

TEST(Decomposition, RefusesAModelThatIsNotPrepared) {
  Simulation sim(SimulationParams{});
  sim.particles.add({0, 0, 0}, 0.01, 900.0);
  ThreadWorld world(1);
  EXPECT_THROW(DistributedSimulation(sim, world.rank(0)), std::invalid_argument);
}

}  // namespace
}  // namespace icedem
