// forces.csv keeps the impulse: every row carries the mean of the ice load over its output
// interval and the interval's maximum (run/ice_run.hpp LoadInterval), and the analysis reads the
// interval mean.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "icedem/analysis/load_analysis.hpp"
#include "icedem/io/records.hpp"
#include "icedem/run/ice_run.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "temp_dir.hpp"

namespace icedem {
namespace {

const std::string tiny_cone = std::string(ICEDEM_SOURCE_DIR) + "/tests/data/tiny-cone.toml";

TEST(LoadInterval, AnAlternatingLoadIsAveragedExactly) {
  // a load switching between 10 N and 30 N every step, far faster than the interval: every
  // instant the row could sample says 10 or 30, the interval's mean is 20 exactly
  LoadInterval l;
  for (int k = 0; k < 10; ++k) l.add(k % 2 == 0 ? 10.0 : 30.0);
  EXPECT_EQ(l.steps, 10u);
  EXPECT_EQ(l.mean(30.0), 20.0);
  EXPECT_EQ(l.max(30.0), 30.0);
}

TEST(LoadInterval, ASineOfWholePeriodsInsideTheIntervalAveragesToItsOffset) {
  // 5 N + 100 N sin(2 pi t / T), T = a quarter of the interval, 16 steps per period
  LoadInterval l;
  const int steps = 64;
  for (int k = 1; k <= steps; ++k) {
    l.add(5.0 + 100.0 * std::sin(2.0 * std::numbers::pi * k / 16.0));
  }
  EXPECT_NEAR(l.mean(0.0), 5.0, 1e-12);
  EXPECT_NEAR(l.max(0.0), 105.0, 1e-12);
}

TEST(LoadInterval, AnIntervalWithoutStepsIsItsInstant) {
  const LoadInterval l;
  EXPECT_EQ(l.mean(7.5), 7.5);
  EXPECT_EQ(l.max(7.5), 7.5);
}

TEST(LoadRecord, TheRunsImpulseIsTheSumOfTheRows) {
  testing::TempDir tmp;
  // the force interval is not a whole number of steps of the last, shorter interval
  const std::vector<Override> ov{{"run.duration", "0.0805"},
                                 {"output.force_interval", "0.002"},
                                 {"output.snapshot_interval", "0"},
                                 {"output.checkpoint_interval", "0"}};
  // the impulse of every step, stepped here without the run
  double impulse = 0.0, scale = 0.0, largest = 0.0;
  {
    const Scenario s = load_scenario(tiny_cone, ov);
    Model m = build_model(s);
    const double dt = m.sim->dt();
    const auto steps = static_cast<std::uint64_t>(std::ceil(s.run.duration / dt - 1e-9));
    while (m.sim->step_count() < steps) {
      m.sim->step();
      const double f = ice_load(*m.sim, m, 0);
      impulse += f * dt;
      scale += std::fabs(f) * dt;
      largest = std::max(largest, f);
    }
  }
  ASSERT_GT(scale, 0.0) << "the cone never touched the ice: the test proves nothing";
  IceRun run = IceRun::start(load_scenario(tiny_cone, ov), tmp.path() / "run", false);
  ASSERT_EQ(run.run().status, RunStatus::completed);
  const LoadRecord r = read_load_record((tmp.path() / "run" / "forces.csv").string(), "");
  ASSERT_TRUE(r.has_interval());
  ASSERT_GT(r.time.size(), 10u);
  // the times hold 6 decimals (each off by up to 5e-7 s) and the means 7 significant digits:
  // the sum of the rows can miss the impulse by this much at most
  double rows = 0.0, row_max = 0.0, bound = 0.0;
  for (std::size_t k = 1; k < r.time.size(); ++k) {
    rows += r.interval_mean[k] * (r.time[k] - r.time[k - 1]);
    bound += std::fabs(r.interval_mean[k]) * (1e-6 + 5e-7 * (r.time[k] - r.time[k - 1]));
    row_max = std::max(row_max, r.interval_max[k]);
    EXPECT_LE(r.interval_mean[k], r.interval_max[k] * (1 + 1e-6) + 1e-9);
  }
  EXPECT_NEAR(rows, impulse, bound);
  EXPECT_LT(bound, 1e-3 * scale);  // and that is a tight test
  EXPECT_NEAR(row_max, largest, 1e-6 * largest);
  EXPECT_NEAR(row_max, run.max_load()[0], 1e-6 * largest);
}

TEST(LoadAnalysis, ReadsTheIntervalMeanAndSaysSo) {
  // the instants oscillate between 0 and 200 N, the interval means are a slow sine around 50 N
  LoadRecord r;
  r.structure = "cone";
  for (int k = 0; k < 400; ++k) {
    r.time.push_back(0.01 * k);
    r.load.push_back(k % 2 == 0 ? 0.0 : 200.0);
    r.interval_mean.push_back(50.0 + 10.0 * std::sin(2.0 * std::numbers::pi * 0.01 * k));
    r.interval_max.push_back(250.0);
  }
  Scenario s = load_scenario(tiny_cone, {{"analysis.lowpass_frequency", "0"}});
  const LoadAnalysis a = analyze_load(r, s);
  EXPECT_EQ(a.record, "interval_mean");
  EXPECT_NEAR(a.max_force, 60.0, 1e-3);
  EXPECT_EQ(a.max_step_force, 250.0);
  EXPECT_EQ(a.load, r.interval_mean);
  // a record without interval means is analysed as it is, and says so
  r.interval_mean.clear();
  r.interval_max.clear();
  const LoadAnalysis b = analyze_load(r, s);
  EXPECT_EQ(b.record, "instantaneous");
  EXPECT_EQ(b.max_force, 200.0);
}

}  // namespace
}  // namespace icedem
