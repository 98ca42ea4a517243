// Bond strength scatter: the draws against their analytic CDF (Kolmogorov-Smirnov), their mean,
// determinism, "constant" as exactly 1, a bond breaking at its own drawn strength, and the
// scenario keys (ranges, the shape key of the wrong distribution, the resolved file).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "icedem/io/input_error.hpp"
#include "icedem/models/parallel_bond.hpp"
#include "icedem/models/strength_scatter.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "support.hpp"

namespace icedem {
namespace {

constexpr std::size_t kDraws = 100000;
// Kolmogorov-Smirnov critical value for alpha = 0.05 (asymptotic, n large): 1.36 / sqrt(n)
const double kCritical = 1.36 / std::sqrt(static_cast<double>(kDraws));

std::vector<double> draws(const StrengthScatter& d) {
  std::vector<double> f(kDraws);
  for (std::size_t k = 0; k < kDraws; ++k) {
    const auto a = static_cast<std::uint32_t>(2 * k), b = static_cast<std::uint32_t>(2 * k + 1);
    f[k] = strength_factor(d, strength_uniform(d.seed, a, b));
  }
  return f;
}

double ks_statistic(std::vector<double> f, const StrengthScatter& d) {
  std::sort(f.begin(), f.end());
  const double n = static_cast<double>(f.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double c = strength_factor_cdf(d, f[k]);
    worst = std::max({worst, static_cast<double>(k + 1) / n - c, c - static_cast<double>(k) / n});
  }
  return worst;
}

// KS at alpha = 0.05, and the sample mean within 4 standard errors of 1 (the mean factor).
void check_distribution(const StrengthScatter& d, const char* name) {
  const std::vector<double> f = draws(d);
  const double ks = ks_statistic(f, d);
  double sum = 0.0, sum2 = 0.0;
  for (double x : f) {
    sum += x;
    sum2 += x * x;
    ASSERT_GT(x, 0.0);
  }
  const double n = static_cast<double>(f.size());
  const double mean = sum / n, sd = std::sqrt((sum2 / n - mean * mean) * n / (n - 1.0));
  std::printf("%s: KS D = %.5f (critical %.5f at alpha = 0.05), mean %.5f, sd %.5f\n", name, ks,
              kCritical, mean, sd);
  EXPECT_LT(ks, kCritical) << name;
  EXPECT_NEAR(mean, 1.0, 4.0 * sd / std::sqrt(n)) << name;
}

StrengthScatter weibull(double m, std::uint64_t seed = 1) {
  return {StrengthDistribution::weibull, m, 0.0, seed};
}
StrengthScatter normal(double cv, std::uint64_t seed = 1) {
  return {StrengthDistribution::normal, 0.0, cv, seed};
}

TEST(StrengthScatter, WeibullDrawsFollowTheirCdfWithMeanOne) {
  check_distribution(weibull(5.0), "weibull m = 5");
  check_distribution(weibull(12.0, 7), "weibull m = 12");
  check_distribution(weibull(1.5, 3), "weibull m = 1.5");
  // the accepted range's ends (bond.weibull_modulus)
  check_distribution(weibull(min_weibull_modulus, 11), "weibull m = 1 (the smallest accepted)");
  check_distribution(weibull(max_weibull_modulus, 13), "weibull m = 1000 (the largest accepted)");
}

TEST(StrengthScatter, NormalDrawsFollowTheirCdfWithMeanOne) {
  check_distribution(normal(0.2), "normal cv = 0.2");
  check_distribution(normal(max_strength_cv, 5), "normal cv = 0.5 (truncated)");
}

TEST(StrengthScatter, ClosedFormsOfTheScaleAndTheTruncatedMean) {
  EXPECT_NEAR(weibull_scale(1.0), 1.0, 1e-15);  // exponential: mean = scale
  EXPECT_NEAR(weibull_scale(2.0), 2.0 / std::sqrt(std::numbers::pi), 1e-15);
  EXPECT_NEAR(normal_truncated_mean(0.1), 1.0, 1e-20);  // 10 sigma: nothing cut off
  // cv = 0.5: 1 + 0.5 phi(2) / Phi(2)
  EXPECT_NEAR(normal_truncated_mean(0.5), 1.0 + 0.5 * 0.05399096651318806 / 0.9772498680518208,
              1e-12);
  for (double p : {1e-12, 1e-5, 0.01, 0.3, 0.5, 0.77, 0.99, 1.0 - 1e-9}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-14 * std::max(1.0, p / (1.0 - p))) << p;
  }
}

BondStore chain(std::uint32_t n, bool reversed) {
  BondStore bs;
  for (std::uint32_t k = 0; k + 1 < n; ++k) {
    const std::uint32_t a = reversed ? n - 2 - k : k;
    bs.add(a + 1, a, 0.01);
  }
  return bs;
}

std::vector<std::uint32_t> ids(std::uint32_t n) {
  std::vector<std::uint32_t> v(n);
  for (std::uint32_t k = 0; k < n; ++k) v[k] = 1000 + 3 * k;
  return v;
}

TEST(StrengthScatter, DeterministicPerSeedAndIndependentOfBondOrder) {
  const std::uint32_t n = 500;
  BondStore a = chain(n, false), b = chain(n, false), r = chain(n, true), o = chain(n, false);
  draw_bond_strengths(weibull(5.0, 42), ids(n), a);
  draw_bond_strengths(weibull(5.0, 42), ids(n), b);
  draw_bond_strengths(weibull(5.0, 42), ids(n), r);
  draw_bond_strengths(weibull(5.0, 43), ids(n), o);
  EXPECT_EQ(a.strength, b.strength);  // same seed: the same strengths, bit for bit
  std::size_t same = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    EXPECT_EQ(a.strength[k], r.strength[n - 2 - k]);  // the same pair, created in another order
    same += a.strength[k] == o.strength[k] ? 1 : 0;
  }
  EXPECT_EQ(same, 0u);  // another seed: other strengths
}

TEST(StrengthScatter, ConstantIsExactlyOne) {
  BondStore a = chain(100, false);
  draw_bond_strengths(StrengthScatter{}, ids(100), a);
  for (double f : a.strength) EXPECT_EQ(f, 1.0);
  EXPECT_EQ(strength_factor(StrengthScatter{}, 0.3), 1.0);
  // a bond as added has the factor 1: the law's strengths exactly
  EXPECT_EQ(chain(3, false).strength, std::vector<double>(2, 1.0));
}

TEST(StrengthScatter, LawFailsAtTheScaledStrengths) {
  const ParallelBondLaw law{2.5e6, 2.5e5, 160e3, 100e3, 0.0};
  const double rb = 0.016, area = std::numbers::pi * rb * rb, f = 0.73;
  BondStress st{};
  BreakMode mode{};
  BondElasticState s{0.999 * f * 160e3 * area, {}, 0.0, {}};
  EXPECT_FALSE(law.fails(s, rb, st, mode, f));
  s.fn = 1.001 * f * 160e3 * area;
  EXPECT_TRUE(law.fails(s, rb, st, mode, f));
  EXPECT_EQ(mode, BreakMode::tension);
  s = {0.0, {0.999 * f * 100e3 * area, 0.0, 0.0}, 0.0, {}};
  EXPECT_FALSE(law.fails(s, rb, st, mode, f));
  s.fs.x = 1.001 * f * 100e3 * area;
  EXPECT_TRUE(law.fails(s, rb, st, mode, f));
  EXPECT_EQ(mode, BreakMode::shear);
}

// Two bonded spheres pulled apart: the bond breaks at its own drawn strength, sigma_c x factor.
TEST(StrengthScatter, PulledBondBreaksAtItsDrawnStrength) {
  using namespace icedem::testing;
  constexpr double sigma = 0.16e6;
  SimulationParams p = no_gravity();
  p.contact = {2.5e6, 2.5e5, 0.2, 0.0};
  p.bond = {2.5e6, 2.5e5, sigma, sigma, 0.0};
  auto sim = two_spheres(p, kD, true);
  sim->particles.held[0] = sim->particles.held[1] = dof::all;
  sim->set_dt(1e-6);
  draw_bond_strengths(weibull(5.0, 9), sim->particles.id, sim->bonds);
  const double f = sim->bonds.strength[0];
  ASSERT_NE(f, 1.0);
  sim->particles.v[1] = {1e-3, 0.0, 0.0};
  sim->prepare();
  double last_fn = 0.0;
  for (int s = 0; s < 400000 && sim->breaks.empty(); ++s) {
    sim->step();
    if (sim->breaks.empty()) last_fn = sim->bonds.fn[0];
  }
  ASSERT_EQ(sim->breaks.size(), 1u);
  const double rb = 0.5 * kD, area = std::numbers::pi * rb * rb;
  EXPECT_NEAR(last_fn, f * sigma * area, 0.005 * f * sigma * area);  // tolerance 0.5 %
  EXPECT_NEAR(sim->breaks[0].sigma, f * sigma, 0.005 * f * sigma);
  EXPECT_EQ(sim->breaks[0].mode, BreakMode::tension);
}

const std::string base = testing::kSmallConeToml;

Scenario with_bond(const std::string& lines) {
  std::string text = base;
  text.insert(text.find("[structure]"), lines + "\n");
  return parse_scenario(text, "case.toml");
}

void expect_error(const std::string& lines, const std::string& key, const std::string& what) {
  try {
    (void)with_bond(lines);
    ADD_FAILURE() << "accepted: " << lines;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(StrengthScatter, ScenarioKeysAreCheckedAndReadBack) {
  const Scenario w = with_bond("strength_distribution = \"weibull\"\nweibull_modulus = 5");
  EXPECT_EQ(w.bond.strength_distribution, StrengthDistribution::weibull);
  EXPECT_EQ(w.bond.weibull_modulus, 5.0);
  EXPECT_FALSE(w.bond.strength_cv);
  const std::string text = resolved_toml(w, "0");
  const Scenario back = parse_scenario(text, "resolved.toml");
  EXPECT_EQ(back.bond.strength_distribution, StrengthDistribution::weibull);
  EXPECT_EQ(back.bond.weibull_modulus, 5.0);
  EXPECT_EQ(resolved_toml(back, "0"), text);
  const Scenario n = with_bond("strength_distribution = \"normal\"\nstrength_cv = 0.25");
  EXPECT_EQ(parse_scenario(resolved_toml(n, "0"), "r").bond.strength_cv, 0.25);
  // the default writes nothing new into the resolved file
  const Scenario c = parse_scenario(base, "case.toml");
  EXPECT_EQ(c.bond.strength_distribution, StrengthDistribution::constant);
  EXPECT_EQ(resolved_toml(c, "0").find("strength_distribution"), std::string::npos);

  expect_error("strength_distribution = \"weibull\"\nweibull_modulus = 0", "bond.weibull_modulus",
               "0 is outside [1, 1000]");
  expect_error("strength_distribution = \"weibull\"\nweibull_modulus = -2", "bond.weibull_modulus",
               "-2 is outside [1, 1000]");
  // a modulus below 1 would give factors whose mean is not 1 (0.001: every factor 0)
  expect_error("strength_distribution = \"weibull\"\nweibull_modulus = 0.001",
               "bond.weibull_modulus", "0.001 is outside [1, 1000]");
  expect_error("strength_distribution = \"weibull\"\nweibull_modulus = 5e-324",
               "bond.weibull_modulus", "is outside [1, 1000]");
  expect_error("strength_distribution = \"weibull\"", "bond.weibull_modulus",
               "missing required value");
  expect_error("strength_distribution = \"normal\"\nstrength_cv = 0.6", "bond.strength_cv",
               "outside");
  expect_error("strength_distribution = \"normal\"\nstrength_cv = 0", "bond.strength_cv",
               "outside");
  expect_error("strength_distribution = \"normal\"\nweibull_modulus = 5\nstrength_cv = 0.1",
               "bond.weibull_modulus", "applies only to bond.strength_distribution = \"weibull\"");
  expect_error("weibull_modulus = 5", "bond.weibull_modulus", "not \"constant\"");
  expect_error("strength_distribution = \"weibull\"\nweibull_modulus = 5\nstrength_cv = 0.1",
               "bond.strength_cv", "applies only to bond.strength_distribution = \"normal\"");
  expect_error("strength_distribution = \"lognormal\"", "bond.strength_distribution", "");
}

TEST(StrengthScatter, ModelDrawsFromTheRunSeed) {
  const Scenario c = parse_scenario(base, "case.toml");
  const Model mc = build_model(c, 1);
  for (double f : mc.sim->bonds.strength) ASSERT_EQ(f, 1.0);
  const Scenario w = with_bond("strength_distribution = \"weibull\"\nweibull_modulus = 5");
  const Model a = build_model(w, 1), b = build_model(w, 2);
  EXPECT_EQ(a.sim->bonds.strength, b.sim->bonds.strength);  // whatever the thread count
  const StrengthSummary s = summarize_strengths(a.sim->bonds);
  EXPECT_GT(s.count, 100u);
  EXPECT_NEAR(s.mean, 1.0, 4.0 * 0.23 / std::sqrt(static_cast<double>(s.count)));
  EXPECT_LT(s.min, s.max);
  Scenario w2 = w;
  w2.run.seed = 2;
  EXPECT_NE(build_model(w2, 1).sim->bonds.strength, a.sim->bonds.strength);
  // the bending test draws them too
  EXPECT_NE(strength_note(w, a.sim->bonds).find("weibull (m = 5)"), std::string::npos);
}

}  // namespace
}  // namespace icedem
