// The stage profile (Simulation::profile, stage_profile_json): every step is timed, the results
// do not change, and the JSON's per-particle-step figures follow from the times.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace icedem
