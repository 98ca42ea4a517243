// The stage profile (Simulation::profile, stage_profile_json): every step is timed, the results
// do not change, and the JSON's per-particle-step figures follow from the times. The memory
// accounting (memory_use, memory_json): bytes per particle and per bond, the peak resident memory.
// The step's thread team: a simulation's own count, with no process-wide OpenMP setting changed.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <memory>

#include "icedem/core/memory.hpp"
#include "icedem/core/parallel.hpp"
#include "icedem/generate/bench_sheet.hpp"
#include "icedem/run/ice_run.hpp"

namespace icedem {
namespace {

TEST(StageProfile, TimesEveryStepWithoutChangingTheResult) {
  auto plain = make_bench_sheet({20, 20, 3, 1});
  auto timed = make_bench_sheet({20, 20, 3, 1});
  timed->profile = true;
  for (int s = 0; s < 100; ++s) {
    plain->step();
    timed->step();
  }
  EXPECT_EQ(plain->state_hash(), timed->state_hash());
  EXPECT_EQ(timed->stage_times.steps, 100U);
  EXPECT_EQ(plain->stage_times.steps, 0U);
  EXPECT_EQ(plain->stage_times.total(), 0.0);
  for (const double s : timed->stage_times.seconds) EXPECT_GE(s, 0.0);
  EXPECT_GT(timed->stage_times.seconds[StageTimes::bonds], 0.0);
  EXPECT_GT(timed->stage_times.total(), 0.0);
}

TEST(StageProfile, JsonGivesNanosecondsPerParticleStep) {
  StageTimes t;
  t.steps = 10;
  t.seconds[StageTimes::bonds] = 3e-3;
  t.seconds[StageTimes::integration] = 1e-3;
  const auto j = stage_profile_json(t, 100, 1e-3);  // 1000 particle-steps
  EXPECT_EQ(j["steps"], 10U);
  EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 5e-3);
  EXPECT_NEAR(j["ns_per_particle_step"].get<double>(), 5000.0, 1e-9);
  EXPECT_NEAR(j["stages"]["bonds"]["ns_per_particle_step"].get<double>(), 3000.0, 1e-9);
  EXPECT_NEAR(j["stages"]["bonds"]["fraction"].get<double>(), 0.6, 1e-12);
  EXPECT_NEAR(j["stages"]["output"]["ns_per_particle_step"].get<double>(), 1000.0, 1e-9);
  EXPECT_EQ(j["stages"].size(), static_cast<std::size_t>(StageTimes::count) + 1);
  EXPECT_EQ(stage_profile_json(t, 100)["stages"].size(),
            static_cast<std::size_t>(StageTimes::count));  // no output stage without a run
  const std::string table = stage_profile_table(j);
  EXPECT_NE(table.find("bonds"), std::string::npos);
  EXPECT_NE(table.find("output"), std::string::npos);
  EXPECT_NE(table.find("(10 steps of 100 particles)"), std::string::npos);
}

TEST(Memory, ThePerParticleAndPerBondBytesAreTheArraysElements) {
  // 1024 = 2^10 elements: the vectors grew by doubling to exactly their size
  ParticleStore ps;
  BondStore bs;
  for (std::uint32_t k = 0; k < 1024; ++k) ps.add({0.01 * k, 0.0, 0.0}, 0.005, 900.0);
  for (std::uint32_t k = 0; k < 1024; ++k) bs.add(k, (k + 1) % 1024, 0.004);
  EXPECT_EQ(ps.memory_bytes(), 221U * 1024U);  // the figure the README quotes
  bs.build_adjacency(ps.size());
  EXPECT_EQ(bs.memory_bytes(),
            173U * 1024U + held_bytes(bs.adj_start) + held_bytes(bs.adj));  // adj: 8 per bond
  EXPECT_GE(held_bytes(bs.adj), 8U * 1024U);
}

TEST(Memory, JsonSplitsTheStoresAndNamesThePeak) {
  auto sim = make_bench_sheet({20, 20, 3, 1});
  sim->step();
  const MemoryUse m = sim->memory_use();
  EXPECT_EQ(m.particles, sim->particles.memory_bytes());
  EXPECT_EQ(m.bonds, sim->bonds.memory_bytes());
  EXPECT_EQ(m.neighbors, sim->neighbors.memory_bytes());
  EXPECT_GE(m.particles, 221U * sim->particles.size());
  EXPECT_GE(m.bonds, 181U * sim->bonds.size());
  EXPECT_GT(m.neighbors, 0U);
  const auto j = memory_json(*sim);
  EXPECT_EQ(j["total_bytes"].get<std::size_t>(), m.total());
  EXPECT_DOUBLE_EQ(j["bytes_per_bond"].get<double>(),
                   static_cast<double>(m.bonds) / static_cast<double>(sim->bonds.size()));
  EXPECT_DOUBLE_EQ(
      j["bytes_per_particle"].get<double>(),
      static_cast<double>(m.total() - m.bonds) / static_cast<double>(sim->particles.size()));
  EXPECT_GE(j["peak_resident_bytes"].get<std::size_t>(), m.total());
}

TEST(Memory, APreparedSimulationHoldsNoSpareCapacityInItsStores) {
  // 30 x 30 = 900 particles and 2 x 30 x 29 = 1740 bonds: grown by doubling to 1024 and 2048
  auto sim = make_bench_sheet({30, 30, 3, 1});
  ASSERT_EQ(sim->particles.size(), 900U);
  EXPECT_EQ(sim->particles.memory_bytes(), 221U * 900U);
  EXPECT_EQ(sim->bonds.memory_bytes(), 181U * sim->bonds.size() + 4U * (900U + 1U));
  const std::uint64_t before = sim->state_hash();
  sim->step();  // the step allocates nothing in them
  EXPECT_EQ(sim->particles.memory_bytes(), 221U * 900U);
  EXPECT_NE(sim->state_hash(), before);
}

TEST(Memory, PeakResidentMemoryFollowsWhatIsTouched) {
  const std::size_t before = peak_resident_bytes();
  EXPECT_GT(before, 0U);
  const std::size_t size = 64U << 20;  // 64 MiB, written so that it is resident
  auto block = std::make_unique<unsigned char[]>(size);
  std::memset(block.get(), 1, size);
  volatile unsigned char sink = block[size / 2];
  (void)sink;
  EXPECT_GE(peak_resident_bytes(), size);
  EXPECT_GE(peak_resident_bytes(), before);
}

TEST(Threads, AStepLeavesTheProcessOpenMpSettingAlone) {
  const int before = omp_get_max_threads();
  const std::size_t min_items = parallel_min_items();
  omp_set_num_threads(3);
  set_parallel_min_items(1);  // so that the small sheet's loops run in parallel
  auto one = make_bench_sheet({20, 20, 3, 1});
  auto two = make_bench_sheet({20, 20, 3, 2});
  for (int s = 0; s < 20; ++s) {  // interleaved, each with its own team
    one->step();
    two->step();
  }
  EXPECT_EQ(omp_get_max_threads(), 3);
  EXPECT_EQ(one->state_hash(), two->state_hash());
  set_parallel_min_items(min_items);
  omp_set_num_threads(before);
}

}  // namespace
}  // namespace icedem
