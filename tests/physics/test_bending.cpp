// The virtual three-point bending test against beam theory, and the properties the calibration
// rests on: sigma_f linear in the bond strength, independent of the loading rate (quasi-static)
// and of the specimen size at a fixed D / h.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "icedem/calibration/bending.hpp"
#include "icedem/models/damping.hpp"

namespace icedem {
namespace {

constexpr double kKn = 2.5e6, kKs = 2.5e5;  // the paper's stiffnesses [N/m]

// A beam L = b = h of `layers` layers on span ratio x h, the paper's parameters, one thread.
BendingSpec beam(double size, int layers, double span_ratio = 6.0, double strength = 0.6e6) {
  BendingSpec s;
  const double d = size / layers;
  s.beam.length = (span_ratio + 1.0) * size;
  s.beam.width = size;
  s.beam.thickness = size;
  s.beam.diameter = d;
  s.span = span_ratio * size;
  s.support_diameter = s.platen_diameter = size;
  s.quasi_static_periods = 20.0;
  s.sim.gravity = {};
  s.sim.threads = 1;
  s.sim.contact = {kKn, kKs, 0.2, damping_ratio_from_restitution(0.3)};
  s.sim.bond = {kKn, kKs, strength, strength, 0.2};
  s.support_contact = {kKn, kKs, 0.0, damping_ratio_from_restitution(0.3)};
  s.gap_tolerance = 1e-6 * d;
  return s;
}

BendingResult run(const BendingSpec& spec) {
  BendingTest t(spec);
  while (!t.done()) t.advance();
  return t.result();
}

// --- the lattice's beam theory --------------------------------------------------------------

TEST(LatticeBeamTheory, OneLayerIsAChainOfBondsInBendingAndShear) {
  const double d = 0.1, span = 0.6;
  const ParallelBondLaw bond{kKn, kKs, 0.6e6, 0.6e6, 0.0};
  const LatticeBeamTheory t = lattice_beam_theory(1, 3, d, span, bond, kKn, 1.0);
  const double k_bend = kKn * 0.25 * d * d / 4.0;  // Kn Rb^2 / 4
  EXPECT_NEAR(t.flexural_rigidity, 3 * k_bend * d, 1e-12 * t.flexural_rigidity);
  EXPECT_NEAR(t.shear_rigidity, 3 * kKs * d, 1e-9 * t.shear_rigidity);
  EXPECT_NEAR(t.neutral_axis, 0.0, 1e-15);
  // pure bending of one bond: sigma_f / sigma_b = 6 pi / 32, at the bond beside the loaded
  // particle, where the moment is F (S - d) / 4
  EXPECT_NEAR(t.first_break_strength / 0.6e6, 6.0 * std::numbers::pi / 32.0 * span / (span - d),
              1e-9);
  EXPECT_TRUE(t.first_break_in_tension);
}

TEST(LatticeBeamTheory, ManyLayersApproachTheContinuumBeam) {
  // no contact spring in parallel: E = Kn / d in tension and compression, G = Ks / (2 d)
  const int n = 60;
  const double d = 0.01, span = 6.0 * n * d;
  const ParallelBondLaw bond{kKn, kKs, 0.6e6, 0.6e6, 0.0};
  const LatticeBeamTheory t = lattice_beam_theory(n, 1, d, span, bond, 0.0, 1.0);
  const double h = n * d, e = kKn / d, g = kKs / (2.0 * d);
  EXPECT_NEAR(t.flexural_rigidity / (e * d * h * h * h / 12.0), 1.0, 2e-3);
  EXPECT_NEAR(t.shear_rigidity / (5.0 / 6.0 * g * d * h), 1.0, 0.02);
  EXPECT_NEAR(t.neutral_axis, 0.5 * (n - 1) * d, 1e-9);
}

TEST(LatticeBeamTheory, CompressionStifferThanTensionMovesTheNeutralAxisUp) {
  // two layers, Kn in tension, 2 Kn in compression: Kn z0 = 2 Kn (d - z0), z0 = 2 d / 3
  const ParallelBondLaw bond{kKn, kKs, 0.6e6, 0.6e6, 0.0};
  const LatticeBeamTheory t = lattice_beam_theory(2, 1, 0.05, 0.6, bond, kKn, 1.0);
  EXPECT_NEAR(t.neutral_axis, 2.0 / 3.0 * 0.05, 1e-12);
}

TEST(LatticeBeamTheory, AWiderBeamCarriesProportionallyMore) {
  // rows side by side share the load: the failure load grows with them, the strength does not,
  // whether tension or (with weak shear bonds) shear governs
  for (const double tau_c : {0.6e6, 0.01e6}) {
    const ParallelBondLaw bond{kKn, kKs, 0.6e6, tau_c, 0.0};
    const LatticeBeamTheory one = lattice_beam_theory(4, 1, 0.025, 0.6, bond, kKn, 1.0);
    const LatticeBeamTheory four = lattice_beam_theory(4, 4, 0.025, 0.6, bond, kKn, 1.0);
    EXPECT_NEAR(four.first_break_force, 4.0 * one.first_break_force, 1e-9 * four.first_break_force);
    EXPECT_NEAR(four.first_break_strength, one.first_break_strength,
                1e-9 * one.first_break_strength);
    EXPECT_EQ(four.first_break_in_tension, tau_c > 0.1e6) << tau_c;
  }
}

TEST(LatticeBeamTheory, RejectsAnImpossibleBeam) {
  const ParallelBondLaw bond{kKn, kKs, 0.6e6, 0.6e6, 0.0};
  EXPECT_THROW(lattice_beam_theory(0, 1, 0.1, 0.6, bond, kKn, 1.0), std::invalid_argument);
  EXPECT_THROW(lattice_beam_theory(1, 1, 0.1, 0.05, bond, kKn, 1.0), std::invalid_argument);
}

// --- the simulated test ----------------------------------------------------------------------

// One layer: the chain is statically determinate, so the first bond to fail is the one beside
// the loaded particle and fails at the beam-theory load; the chain then breaks.
TEST(Bending, OneLayerFailsAtTheBeamTheoryLoad) {
  const BendingSpec spec = beam(0.1, 1);
  const BendingResult r = run(spec);
  ASSERT_TRUE(r.failed) << r.stop_reason;
  EXPECT_EQ(r.layers, 1);
  const double ratio = r.flexural_strength / 0.6e6;
  // 6 pi / 32 = 0.589 for M = F S / 4; the bond sits d/2 from mid-span: x S / (S - d) = 0.707
  EXPECT_NEAR(ratio / (6.0 * std::numbers::pi / 32.0 * 6.0 / 5.0), 1.0, 0.01);
  EXPECT_NEAR(r.slope / r.theory.slope, 1.0, 0.05);
  EXPECT_GT(r.broken, 0u);
  // quasi-static: the supports carry the platen load
  EXPECT_LT(std::fabs(r.reaction_balance), 0.01);
}

TEST(Bending, FlexuralStrengthScalesLinearlyWithBondStrength) {
  const BendingResult a = run(beam(0.1, 2, 6.0, 0.3e6));
  const BendingResult b = run(beam(0.1, 2, 6.0, 0.6e6));
  const BendingResult c = run(beam(0.1, 2, 6.0, 1.2e6));
  ASSERT_TRUE(a.failed && b.failed && c.failed);
  EXPECT_NEAR(a.flexural_strength / 0.3e6, b.flexural_strength / 0.6e6,
              0.01 * b.flexural_strength / 0.6e6);
  EXPECT_NEAR(c.flexural_strength / 1.2e6, b.flexural_strength / 0.6e6,
              0.01 * b.flexural_strength / 0.6e6);
}

TEST(Bending, HalvingTheLoadingRateChangesTheStrengthByLessThanTwoPercent) {
  BendingSpec spec = beam(0.1, 3);
  const BendingResult fast = run(spec);
  spec.platen_speed = 0.5 * fast.speed;
  const BendingResult slow = run(spec);
  ASSERT_TRUE(fast.failed && slow.failed);
  EXPECT_NEAR(slow.speed, 0.5 * fast.speed, 1e-12);
  EXPECT_LT(std::fabs(slow.flexural_strength / fast.flexural_strength - 1.0), 0.02);
}

TEST(Bending, StrengthDoesNotDependOnTheSpecimenSizeAtAFixedDiameterRatio) {
  // every length scales with the size and the stiffnesses are fixed: a linear-elastic, brittle
  // lattice has the same stresses at the same D / h
  const BendingResult small = run(beam(0.1, 2));
  const BendingResult large = run(beam(0.3, 2));
  ASSERT_TRUE(small.failed && large.failed);
  EXPECT_NEAR(large.flexural_strength / small.flexural_strength, 1.0, 0.01);
  EXPECT_NEAR(large.peak_force / small.peak_force, 9.0, 0.09);  // F ~ sigma_f b h^2 / S
}

// A slender beam (S = 12 h) of three layers, loaded to 40 % of its expected failure: the elastic
// slope against Timoshenko's beam with the lattice's EI and kappa G A. The shear term is a third
// of the deflection here: without it the theory is far off.
TEST(Bending, ElasticSlopeMatchesBeamTheoryWithTheShearTerm) {
  BendingSpec spec = beam(0.1, 3, 12.0);
  spec.quasi_static_periods = 10.0;
  const LatticeBeamTheory t =
      lattice_beam_theory(3, 3, 0.1 / 3, spec.span, spec.sim.bond, kKn, 1.0);
  spec.max_deflection = 0.4 * t.first_break_force / t.slope;
  const BendingResult r = run(spec);
  EXPECT_EQ(r.stop_reason, "deflection limit");
  EXPECT_EQ(r.broken, 0u);
  EXPECT_NEAR(r.slope / r.theory.slope, 1.0, 0.05);
  EXPECT_LT(r.slope / r.theory.slope_bending, 0.9);  // Euler-Bernoulli's is too stiff
  // a laboratory's apparent modulus is that slope on the gross section
  const double inertia = r.width * std::pow(r.thickness, 3) / 12.0;
  EXPECT_NEAR(r.apparent_modulus, r.slope * std::pow(spec.span, 3) / (48.0 * inertia),
              1e-9 * r.apparent_modulus);
}

TEST(Bending, RecordsForceAgainstDisplacementUntilFailure) {
  BendingTest t(beam(0.1, 2));
  const std::size_t particles = t.sim().particles.size();
  EXPECT_EQ(particles, 2u * 2u * 15u);  // 15 columns (odd, centred), 2 rows, 2 layers
  while (!t.done()) t.advance();
  const auto& s = t.samples();
  ASSERT_GT(s.size(), 100u);
  for (std::size_t k = 1; k < s.size(); ++k) {
    EXPECT_GT(s[k].time, s[k - 1].time);
    EXPECT_GE(s[k].platen, s[k - 1].platen);  // the platen only moves down
  }
  const BendingResult r = t.result();
  // the force drops below stop_fraction of its peak after the peak
  EXPECT_LT(s.back().force, 0.3 * r.peak_force);
  EXPECT_DOUBLE_EQ(r.flexural_strength, 1.5 * r.peak_force * 0.6 / (0.1 * 0.1 * 0.1));
}

TEST(Bending, LengthensABeamThatWouldNotReachItsSupports) {
  BendingSpec spec = beam(0.1, 2);
  spec.beam.length = 0.3;  // the span is 0.6 m
  const BendingTest t(spec);
  EXPECT_EQ(t.result().columns, 13);  // centres from -0.3 to 0.3 m: over both supports
}

TEST(Bending, RejectsWhatCannotBeTested) {
  BendingSpec spec = beam(0.1, 2);
  spec.stop_fraction = 1.5;
  EXPECT_THROW(BendingTest{spec}, std::invalid_argument);
  spec = beam(0.1, 2);
  spec.sim.bond.ks = 0.0;  // no shear stiffness: no bending stiffness, no loading rate
  EXPECT_THROW(BendingTest{spec}, std::invalid_argument);
  spec = beam(0.1, 2);
  spec.time_step = 1e-3;  // far above the stability limit
  EXPECT_THROW(BendingTest{spec}, std::invalid_argument);
  spec.allow_unstable_time_step = true;
  EXPECT_NO_THROW(BendingTest{spec});
}

}  // namespace
}  // namespace icedem
