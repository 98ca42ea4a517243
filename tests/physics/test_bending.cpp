// The virtual three-point bending test against beam theory, and the properties the calibration
// rests on: sigma_f linear in the bond strength, independent of the loading rate (quasi-static)
// and of the specimen size at a fixed D / h.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <variant>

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

TEST(PlateRigidity, OneRandomLayerIsTheMeasuredShareOfTheSquareLattice) {
  const ParallelBondLaw bond{kKn, kKs, 0.6e6, 0.6e6, 0.0};
  const double d = 0.03203;
  const double square = *lattice_plate_rigidity(Packing::square, 1, 0.0, d, bond, kKn, 1.0);
  EXPECT_NEAR(square, 0.25 * kKn * 0.25 * d * d, 1e-9 * square);  // k_b = Kn Rb^2 / 4
  const double s0 = *random_over_square_rigidity(0.0), s2 = *random_over_square_rigidity(0.2);
  // the measured ratios are those of docs/models.md, and random sheets bend more easily
  EXPECT_GT(s0, 0.5);
  EXPECT_LT(s0, 1.0);
  EXPECT_GT(s2, 0.5);
  EXPECT_LT(s2, 1.0);
  EXPECT_NEAR(*random_over_square_rigidity(0.1), 0.5 * (s0 + s2), 1e-12);  // linear between
  EXPECT_NEAR(*lattice_plate_rigidity(Packing::random, 1, 0.2, d, bond, kKn, 1.0), s2 * square,
              1e-9 * square);
  // the ratio is of the stiffnesses' scale alone: doubled bonds, doubled rigidity
  const ParallelBondLaw stiff{2 * kKn, 2 * kKs, 0.6e6, 0.6e6, 0.0};
  EXPECT_NEAR(*lattice_plate_rigidity(Packing::random, 1, 0.2, d, stiff, 2 * kKn, 1.0),
              2.0 * s2 * square, 1e-9 * square);
  // not measured: other stiffness ratios or bond discs
  const ParallelBondLaw stiff_shear{kKn, 2 * kKs, 0.6e6, 0.6e6, 0.0};
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 1, 0.2, d, stiff_shear, kKn, 1.0));
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 1, 0.2, d, bond, 2 * kKn, 1.0));
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 1, 0.2, d, bond, kKn, 0.8));
}

TEST(PlateRigidity, TwoRandomLayersAreTheMeasuredShareOfTheTwoLayerSquareLattice) {
  const ParallelBondLaw bond{kKn, kKs, 0.6e6, 0.6e6, 0.0};
  const double d = 0.5 * 0.03203;
  const double square = *lattice_plate_rigidity(Packing::square, 2, 0.0, d, bond, kKn, 1.0);
  const double s2 = *random_over_square_rigidity(0.2, 2);
  // measured (docs/models.md): softer than the square lattice, and a smaller share than one
  // random layer's, whose bending the bonds' own moments carry alone
  EXPECT_GT(s2, 0.5);
  EXPECT_LT(s2, *random_over_square_rigidity(0.2, 1));
  EXPECT_NEAR(*lattice_plate_rigidity(Packing::random, 2, 0.2, d, bond, kKn, 1.0), s2 * square,
              1e-9 * square);
  // the ratio is of the stiffnesses' scale alone
  const ParallelBondLaw soft{0.5 * kKn, 0.5 * kKs, 0.6e6, 0.6e6, 0.0};
  EXPECT_NEAR(*lattice_plate_rigidity(Packing::random, 2, 0.2, d, soft, 0.5 * kKn, 1.0),
              0.5 * s2 * square, 1e-9 * square);
  // measured at s = 0.2 only, and for no other layer count
  EXPECT_FALSE(random_over_square_rigidity(0.1, 2));
  EXPECT_FALSE(random_over_square_rigidity(0.2, 3));
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 2, 0.0, d, bond, kKn, 1.0));
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 3, 0.2, d / 1.5, bond, kKn, 1.0));
  // not measured: several random layers, a dispersion beyond 0.2
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 2, 0.0, d / 2, bond, kKn, 1.0));
  EXPECT_FALSE(lattice_plate_rigidity(Packing::random, 1, 0.3, d, bond, kKn, 1.0));
  EXPECT_FALSE(random_over_square_rigidity(-0.1));
  EXPECT_FALSE(lattice_plate_rigidity(Packing::hexagonal, 2, 0.0, d / 2, bond, kKn, 1.0));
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
  spec = beam(0.1, 2);
  spec.orientation_deg = 30.0;  // only a cut beam has an orientation
  EXPECT_THROW(BendingTest{spec}, std::invalid_argument);
}

}  // namespace
}  // namespace icedem

namespace icedem {
namespace {

// --- cut beams and loading through the particles ----------------------------------------------

TEST(BendingCut, ASquareBeamCutAlongItsRowsIsTheGeneratedOne) {
  // three rows (an odd number: the rows sit at 0 and +-D, inside the cut's +-b/2), one layer
  BendingSpec made = beam(0.1, 1);
  made.beam.width = 0.3;
  BendingSpec cut = made;
  cut.cut = true;
  const BendingResult a = run(made), b = run(cut);
  EXPECT_EQ(b.particles, a.particles);
  EXPECT_EQ(b.bonds, a.bonds);
  EXPECT_NEAR(b.width, a.width, 1e-12);
  EXPECT_NEAR(b.peak_force, a.peak_force, 1e-6 * a.peak_force);
  EXPECT_NEAR(b.slope, a.slope, 1e-6 * a.slope);
}

TEST(BendingCut, KeepsTheParticlesInTheRectangleAtAnyAngle) {
  // a square lattice cut at 45 degrees: its sites lie on a grid turned by 45 degrees, so the cut
  // holds about (L b / D^2) of them, and only bonds between kept particles
  BendingSpec s = beam(0.032, 1, 20.0);
  s.beam.width = 12 * 0.032;
  s.cut = true;
  s.orientation_deg = 45.0;
  const BendingTest t(s);
  const ParticleStore& ps = t.sim().particles;
  const double half_l = 0.5 * 21 * 0.032, half_b = 0.5 * 12 * 0.032;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    EXPECT_LE(std::fabs(ps.x[p].x), half_l + 1e-9);
    EXPECT_LE(std::fabs(ps.x[p].y), half_b + 1e-9);
  }
  EXPECT_NEAR(static_cast<double>(ps.size()), 21.0 * 12.0, 0.1 * 21.0 * 12.0);
  const BondStore& b = t.sim().bonds;
  for (std::size_t k = 0; k < b.size(); ++k) {
    ASSERT_LT(b.i[k], b.j[k]);
    ASSERT_LT(b.j[k], ps.size());
    // the lattice's bonds join nearest neighbours, D apart, now along the +-45 degree lines
    const Vec3 e = ps.x[b.j[k]] - ps.x[b.i[k]];
    EXPECT_NEAR(std::fabs(e.x), 0.032 / std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(std::fabs(e.y), 0.032 / std::sqrt(2.0), 1e-9);
  }
}

TEST(BendingKinematic, LoadingThroughTheParticlesMatchesTheRodsWhereTheyAgree) {
  // one layer: the chain of bonds is statically determinate, sigma_f = 6 pi / 32 S / (S - D)
  // sigma_b either way; four layers within 2 % (the rods press on the outer layers only)
  BendingSpec rods = beam(0.1, 1);
  BendingSpec kin = rods;
  kin.kinematic = true;
  const BendingResult a = run(rods), b = run(kin);
  EXPECT_NEAR(b.flexural_strength, a.flexural_strength, 1e-3 * a.flexural_strength);
  EXPECT_NEAR(b.flexural_strength / 0.6e6, 6.0 * std::numbers::pi / 32.0 * 0.6 / 0.5, 0.01);
  EXPECT_NEAR(b.slope, a.slope, 0.01 * a.slope);
  BendingSpec rods4 = beam(0.1, 4);
  BendingSpec kin4 = rods4;
  kin4.kinematic = true;
  const BendingResult c = run(rods4), e = run(kin4);
  EXPECT_NEAR(e.flexural_strength, c.flexural_strength, 0.02 * c.flexural_strength);
  EXPECT_NEAR(e.slope, c.slope, 0.02 * c.slope);
}

TEST(BendingFourPoint, OneLayerFailsAtThePureBendingLoad) {
  // between the loading lines the moment is constant, M = F (S - S_i) / 4, and every bond of the
  // chain carries it: sigma_f = 3 F (S - S_i) / (2 b h^2) = 6 pi / 32 sigma_b (beam theory of the
  // bond's disc, physics notes section 6), without the three-point test's S / (S - D)
  BendingSpec spec = beam(0.1, 1);
  spec.kinematic = true;
  spec.inner_span = 0.2;  // S / 3
  const BendingResult r = run(spec);
  ASSERT_TRUE(r.failed) << r.stop_reason;
  EXPECT_NEAR(r.flexural_strength / 0.6e6, 6.0 * std::numbers::pi / 32.0, 0.01);
  EXPECT_LT(std::fabs(r.reaction_balance), 0.01);
}

TEST(BendingFourPoint, RejectsAnInnerSpanItCannotLoad) {
  BendingSpec spec = beam(0.1, 1);
  spec.inner_span = 0.2;  // rods: no four-point loading
  EXPECT_THROW(BendingTest{spec}, std::invalid_argument);
  spec.kinematic = true;
  spec.inner_span = 0.55;  // beyond S - 2 D
  EXPECT_THROW(BendingTest{spec}, std::invalid_argument);
}

TEST(BendingKinematic, RodsClearTheLargestSpheresOfADispersedBeam) {
  // with a size dispersion the rods start at the lowest and highest particle surface: no
  // particle starts in contact with them deeper than round-off
  BendingSpec s = beam(0.032, 1, 20.0);
  s.beam.width = 12 * 0.032;
  s.beam.packing = Packing::random;
  s.beam.size_dispersion = 0.2;
  const BendingTest t(s);
  const ParticleStore& ps = t.sim().particles;
  double touching = 0.0;  // the largest overlap of a particle with a rod at the start
  for (const Structure& st : t.sim().structures) {
    for (std::size_t p = 0; p < ps.size(); ++p) {
      std::visit(
          [&](const auto& shape) {
            WallHit hits[std::decay_t<decltype(shape)>::max_hits];
            const int n = shape.contacts(ps.x[p] - st.position, ps.r[p], hits);
            for (int h = 0; h < n; ++h) touching = std::max(touching, hits[h].overlap);
          },
          st.shape);
    }
  }
  EXPECT_LT(touching, 1e-12);
  // and the rods do touch the beam: the largest spheres reach them to round-off
  double lowest = 1.0;
  for (std::size_t p = 0; p < ps.size(); ++p) lowest = std::min(lowest, ps.x[p].z - ps.r[p]);
  EXPECT_LT(lowest, 0.0);  // below the layer's nominal bottom: a sphere larger than D
  EXPECT_NEAR(t.sim().structures[0].position.z + 0.5 * s.support_diameter, lowest, 1e-12);
}

}  // namespace
}  // namespace icedem
