// Random packing: determinism, density, coordination, no overlaps, bonds within the tolerance,
// isotropy, power-cell areas, connectedness, and the input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <set>

#include "icedem/generate/bonding.hpp"
#include "icedem/generate/sheet.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {

constexpr double kTol = 1e-6 * kD;  // the default bond.gap_tolerance

SheetSpec random_spec(double length, double width, double dispersion, std::uint64_t seed = 1) {
  SheetSpec s;
  s.length = length;
  s.width = width;
  s.thickness = kD;
  s.diameter = kD;
  s.packing = Packing::random;
  s.size_dispersion = dispersion;
  s.seed = seed;
  s.origin = {0.5 * kD, 0.5 * kD, 0.5 * kD};
  return s;
}

struct Sheet {
  ParticleStore ps;
  SheetInfo info;
  BondStore bonds;
};

Sheet bonded(const SheetSpec& s) {
  Sheet out;
  out.info = make_sheet(s, out.ps);
  bond_sheet(out.ps, out.info, out.bonds, kTol);
  return out;
}

double gap(const ParticleStore& ps, std::uint32_t i, std::uint32_t j) {
  return norm(ps.x[j] - ps.x[i]) - ps.r[i] - ps.r[j];
}

// |<exp(i k theta)>| over the bonds whose particles both lie at least 4 D inside the sheet's
// rectangle (straight edges order any packing next to them)
double bond_harmonic(const Sheet& s, int k) {
  std::complex<double> sum = 0.0;
  std::size_t n = 0;
  const auto inside = [&](std::uint32_t p) {
    const Vec3& x = s.ps.x[p];
    return x.x > s.info.lo.x + 3.5 * kD && x.x < s.info.hi.x - 3.5 * kD &&
           x.y > s.info.lo.y + 3.5 * kD && x.y < s.info.hi.y - 3.5 * kD;
  };
  for (std::size_t b = 0; b < s.bonds.size(); ++b) {
    const std::uint32_t i = s.bonds.i[b], j = s.bonds.j[b];
    if (!inside(i) || !inside(j)) continue;
    const Vec3 d = s.ps.x[j] - s.ps.x[i];
    sum += std::polar(1.0, k * std::atan2(d.y, d.x));
    ++n;
  }
  return std::abs(sum) / static_cast<double>(n);
}

std::size_t clusters(const Sheet& s) {
  std::vector<std::uint32_t> parent(s.ps.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t b = 0; b < s.bonds.size(); ++b) parent[find(s.bonds.i[b])] = find(s.bonds.j[b]);
  std::size_t n = 0;
  for (std::uint32_t p = 0; p < parent.size(); ++p) n += find(p) == p ? 1 : 0;
  return n;
}

}  // namespace

TEST(RandomSheet, SameSeedSameSheetOtherSeedOtherSheet) {
  ParticleStore a, b, c;
  (void)make_sheet(random_spec(20 * kD, 15 * kD, 0.1, 7), a);
  (void)make_sheet(random_spec(20 * kD, 15 * kD, 0.1, 7), b);
  (void)make_sheet(random_spec(20 * kD, 15 * kD, 0.1, 8), c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a.x[p].x, b.x[p].x);
    EXPECT_EQ(a.x[p].y, b.x[p].y);
    EXPECT_EQ(a.r[p], b.r[p]);
  }
  bool differs = a.size() != c.size();
  for (std::size_t p = 0; !differs && p < a.size(); ++p) differs = a.x[p].x != c.x[p].x;
  EXPECT_TRUE(differs);
}

// density, contacts, overlaps, bonds and connectedness, monodisperse and dispersed
TEST(RandomSheet, DenseTouchingConnectedWithoutOverlaps) {
  for (const double dispersion : {0.0, 0.2}) {
    const Sheet s = bonded(random_spec(40 * kD, 30 * kD, dispersion));
    SCOPED_TRACE(dispersion);
    const SheetStats st = sheet_stats(s.info, s.bonds);
    EXPECT_GE(st.area_fraction, 0.79);
    EXPECT_LE(st.area_fraction, 0.83);
    EXPECT_GE(st.coordination, 3.1);
    EXPECT_LE(st.coordination, 4.5);
    EXPECT_EQ(st.bonds, s.bonds.size());
    // no two particles overlap by more than 1e-9 D (the triangulation holds every touching pair)
    for (std::size_t e = 0; e < s.info.plane_i.size(); ++e) {
      EXPECT_GT(gap(s.ps, s.info.plane_i[e], s.info.plane_j[e]), -1e-9 * kD);
    }
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
      EXPECT_LE(gap(s.ps, s.bonds.i[b], s.bonds.j[b]), kTol);
    }
    // every disc lies in the rectangle
    for (std::uint32_t p = 0; p < s.ps.size(); ++p) {
      EXPECT_GE(s.ps.x[p].x - s.ps.r[p], s.info.lo.x - 0.5 * kD - 1e-12);
      EXPECT_LE(s.ps.x[p].y + s.ps.r[p], s.info.hi.y + 0.5 * kD + 1e-12);
    }
    EXPECT_EQ(clusters(s), 1u);
  }
}

// The bond directions' fourth and sixth harmonics (|<exp(4 i theta)>| is 1 for the square
// lattice, |<exp(6 i theta)>| 1 for the hexagonal one, 0 for an isotropic sheet)
TEST(RandomSheet, BondDirectionsAreIsotropicWhereTheLatticesAreNot) {
  const Sheet r = bonded(random_spec(50 * kD, 50 * kD, 0.2));
  EXPECT_LT(bond_harmonic(r, 2), 0.05);
  EXPECT_LT(bond_harmonic(r, 4), 0.1);
  EXPECT_LT(bond_harmonic(r, 6), 0.1);
  SheetSpec sq = random_spec(20 * kD, 20 * kD, 0.0);
  sq.packing = Packing::square;
  const Sheet q = bonded(sq);
  EXPECT_LT(bond_harmonic(q, 2), 0.05);  // the second-order fabric cannot tell
  EXPECT_GT(bond_harmonic(q, 4), 0.99);
  sq.packing = Packing::hexagonal;
  EXPECT_GT(bond_harmonic(bonded(sq), 6), 0.99);
}

TEST(RandomSheet, CellAreasSumToTheSheetArea) {
  for (const Packing packing : {Packing::random, Packing::square, Packing::hexagonal}) {
    SheetSpec s = random_spec(23 * kD, 17 * kD, 0.3);
    s.packing = packing;
    s.thickness = 2 * kD;
    ParticleStore ps;
    const SheetInfo info = make_sheet(s, ps);
    ASSERT_EQ(info.cell_area.size(), info.count);
    const double area = (info.hi.x - info.lo.x + kD) * (info.hi.y - info.lo.y + kD);
    for (int l = 0; l < info.layers; ++l) {
      const auto first = info.cell_area.begin() + l * info.per_layer;
      EXPECT_NEAR(std::accumulate(first, first + info.per_layer, 0.0), area, 1e-12 * area);
    }
    if (packing == Packing::random) {
      EXPECT_NEAR(area, 23 * kD * 17 * kD, 1e-12);
    }
  }
}

TEST(RandomSheet, LayersRepeatThePatternAndBondVertically) {
  SheetSpec s = random_spec(12 * kD, 10 * kD, 0.0);
  s.thickness = 3 * kD;
  const Sheet sh = bonded(s);
  EXPECT_EQ(sh.info.layers, 3);
  EXPECT_EQ(sh.info.count, 3 * sh.info.per_layer);
  const SheetStats st = sheet_stats(sh.info, sh.bonds);
  EXPECT_EQ(st.bonds - st.layer_bonds, 2u * sh.info.per_layer);  // one bond up from each disc
  EXPECT_EQ(clusters(sh), 1u);
}

TEST(RandomSheet, EveryColumnIsBondedWithASizeDispersion) {
  // spheres smaller than D leave a gap D - 2 r to the copy above them: bonded all the same
  SheetSpec s = random_spec(12 * kD, 10 * kD, 0.2);
  s.thickness = 3 * kD;
  const Sheet sh = bonded(s);
  ASSERT_EQ(sh.info.layers, 3);
  std::size_t gapped = 0;
  for (std::uint32_t k = 0; k < sh.info.per_layer; ++k) gapped += sh.ps.r[k] < 0.499 * kD ? 1 : 0;
  EXPECT_GT(gapped, sh.info.per_layer / 4);  // the case this test is about
  std::set<std::pair<std::uint32_t, std::uint32_t>> bonds;
  for (std::size_t b = 0; b < sh.bonds.size(); ++b) bonds.emplace(sh.bonds.i[b], sh.bonds.j[b]);
  EXPECT_EQ(bonds.size(), sh.bonds.size());  // no pair twice
  for (std::uint32_t k = 0; k + sh.info.per_layer < sh.info.count; ++k) {
    EXPECT_TRUE(bonds.count({k, k + sh.info.per_layer})) << k;
  }
  const SheetStats st = sheet_stats(sh.info, sh.bonds);
  EXPECT_EQ(st.bonds - st.layer_bonds, 2u * sh.info.per_layer);
  EXPECT_EQ(clusters(sh), 1u);
}

TEST(RandomSheet, OverlappingColumnsBondWithTheirOverlapAsContactOffset) {
  // a column of spheres of radius r > D/2 overlaps by 2 r - D: its bond carries that as its
  // contact offset; the layers' own bonds join touching discs and carry none
  SheetSpec s = random_spec(12 * kD, 10 * kD, 0.2);
  s.thickness = 2 * kD;
  const Sheet sh = bonded(s);
  ASSERT_EQ(sh.info.layers, 2);
  std::size_t overlapping = 0;
  for (std::size_t b = 0; b < sh.bonds.size(); ++b) {
    const std::uint32_t i = sh.bonds.i[b], j = sh.bonds.j[b];
    if (j == i + sh.info.per_layer) {
      const double expected = std::max(0.0, 2.0 * sh.ps.r[i] - kD);
      EXPECT_NEAR(sh.bonds.contact_offset[b], expected > kTol ? expected : 0.0, 1e-15) << b;
      overlapping += expected > kTol ? 1 : 0;
    } else {
      EXPECT_EQ(sh.bonds.contact_offset[b], 0.0) << b;
    }
  }
  EXPECT_GT(overlapping, sh.info.per_layer / 4);  // the case this test is about
}

TEST(RandomSheet, TwoLayersWithASizeDispersionStartFreeOfStress) {
  // the layers repeat one pattern at a pitch of D: without the bonds' contact offsets the larger
  // spheres' contact springs push the layers apart from the first step
  SheetSpec s = random_spec(12 * kD, 10 * kD, 0.2);
  s.thickness = 2 * kD;
  SimulationParams prm = no_gravity();
  prm.contact = {2.5e6, 2.5e5, 0.2, 0.0};
  prm.bond = {2.5e6, 2.5e5, 0.16e6, 0.16e6, 0.0};
  const auto run = [&](bool offsets, double& bound) {
    Simulation sim(prm);
    const SheetInfo info = make_sheet(s, sim.particles);
    bond_sheet(sim.particles, info, sim.bonds, kTol);
    if (!offsets) std::fill(sim.bonds.contact_offset.begin(), sim.bonds.contact_offset.end(), 0.0);
    sim.prepare();
    for (int k = 0; k < 500; ++k) sim.step();
    double vmax = 0.0, m_min = sim.particles.m.front();
    for (const Vec3& v : sim.particles.v) vmax = std::max(vmax, norm(v));
    for (double m : sim.particles.m) m_min = std::min(m_min, m);
    // what the generator leaves: discs touching to within an overlap of 1e-10 D, six at most
    // pushing one way for the whole time
    bound = 6.0 * prm.contact.kn * 1e-10 * kD * sim.time() / m_min;
    return vmax;
  };
  double bound = 0.0;
  EXPECT_LT(run(true, bound), bound);
  EXPECT_GT(bound, 0.0);
  // the case this test is about: without the offsets the overlaps push the layers apart
  EXPECT_GT(run(false, bound), 1e3 * bound);
}

TEST(RandomSheet, EdgesHoldTheOutermostParticles) {
  Sheet s = bonded(random_spec(20 * kD, 10 * kD, 0.1));
  const std::size_t n = apply_edge(s.ps, s.info, kD, Edge::x_min, EdgeCondition::held);
  EXPECT_GT(n, 5u);
  for (std::uint32_t p = 0; p < s.ps.size(); ++p) {
    EXPECT_EQ(s.ps.held[p] != 0, s.ps.x[p].x < s.info.lo.x + 0.5 * kD) << p;
  }
}

TEST(RandomSheet, TooSmallToTriangulate) {
  ParticleStore ps;
  EXPECT_THROW((void)make_sheet(random_spec(1.5 * kD, 10 * kD, 0.0), ps), std::invalid_argument);
  EXPECT_THROW((void)make_sheet(random_spec(10 * kD, 1.9 * kD, 0.0), ps), std::invalid_argument);
  const std::string text = R"(title = "test"
[ice]
length = 0.6
width = 0.05
thickness = "32 mm"
particle_diameter = 0.032
packing = "random"
[bond]
strength = "160 kPa"
[structure]
kind = "cone"
waterline_diameter = 0.2
top_diameter = 0.08
velocity = 0.2
[run]
duration = 0.01
)";
  try {
    (void)build_model(parse_scenario(text, "case.toml"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("case.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("ice.packing"), std::string::npos) << what;
    EXPECT_NE(what.find("2 D"), std::string::npos) << what;
  }
}
