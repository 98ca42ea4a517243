// Ice-sheet generator: packings, layers, dispersion, jitter, edge conditions, floating.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "icedem/generate/bonding.hpp"
#include "icedem/generate/sheet.hpp"
#include "support.hpp"

using namespace icedem;
using namespace icedem::testing;

namespace {
SheetSpec spec(double length, double width, Packing packing = Packing::square) {
  SheetSpec s;
  s.length = length;
  s.width = width;
  s.thickness = kD;
  s.diameter = kD;
  s.packing = packing;
  return s;
}
}  // namespace

TEST(Sheet, SquarePackingCountsAndBonds) {
  ParticleStore ps;
  const SheetInfo info = make_sheet(spec(10 * kD, 6 * kD), ps);
  EXPECT_EQ(info.columns, 10);
  EXPECT_EQ(info.rows, 6);
  EXPECT_EQ(info.layers, 1);
  EXPECT_EQ(info.count, 60u);
  EXPECT_NEAR(info.hi.x - info.lo.x, 9 * kD, 1e-15);
  BondStore bonds;
  EXPECT_EQ(bond_touching_pairs(ps, bonds, 1e-9), 9u * 6u + 10u * 5u);  // nearest neighbours only
}

TEST(Sheet, HexagonalPackingAndLayers) {
  ParticleStore ps;
  SheetSpec s = spec(10 * kD, 5 * kD, Packing::hexagonal);
  s.thickness = 2 * kD;
  const SheetInfo info = make_sheet(s, ps);
  const int rows = 1 + static_cast<int>(std::floor(4.0 / (std::sqrt(3.0) / 2.0)));  // 5
  EXPECT_EQ(info.rows, rows);
  EXPECT_EQ(info.layers, 2);
  // shifted rows hold one particle fewer
  EXPECT_EQ(info.count, 2u * (3u * 10u + 2u * 9u));
  BondStore bonds;
  // each particle touches up to 6 in its layer and 1 above/below
  const std::size_t in_layer = 3 * 9 + 2 * 8 + 4 * 2 * 9;  // along the rows + between rows
  EXPECT_EQ(bond_touching_pairs(ps, bonds, 1e-9), 2 * in_layer + info.count / 2);
}

TEST(Sheet, LayerCountIsTheNearestWholeRatioAndAtLeastOne) {
  EXPECT_EQ(sheet_layers(0.032, 0.032), 1);
  EXPECT_EQ(sheet_layers(0.032, 0.016), 2);
  EXPECT_EQ(sheet_layers(0.032, 0.0125), 3);  // h / D = 2.56
  EXPECT_EQ(sheet_layers(0.032, 0.015), 2);   // h / D = 2.13
  EXPECT_EQ(sheet_layers(0.032, 0.048), 1);   // h / D = 2/3, rounds to 1
  EXPECT_EQ(sheet_layers(0.010, 0.048), 1);   // rounds to 0: at least one
  // a ratio beyond int's range saturates (the scenario's particle count refuses it)
  EXPECT_EQ(sheet_layers(1.0, 1e-300), std::numeric_limits<int>::max());
  // the generator uses the same rule
  ParticleStore ps;
  SheetSpec s = spec(6 * kD, 4 * kD);
  s.thickness = 2.6 * kD;
  EXPECT_EQ(make_sheet(s, ps).layers, sheet_layers(s.thickness, kD));
  EXPECT_EQ(sheet_layers(s.thickness, kD), 3);
}

TEST(Sheet, DispersionAndJitterAreBoundedAndReproducible) {
  SheetSpec s = spec(8 * kD, 8 * kD);
  s.size_dispersion = 0.1;
  s.position_jitter = 0.05;
  s.seed = 7;
  ParticleStore a, b, c;
  make_sheet(s, a);
  make_sheet(s, b);
  s.seed = 8;
  make_sheet(s, c);
  double rmin = 1.0, rmax = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    rmin = std::min(rmin, a.r[p]);
    rmax = std::max(rmax, a.r[p]);
    const double col = std::round(a.x[p].x / kD), row = std::round(a.x[p].y / kD);
    EXPECT_LE(std::fabs(a.x[p].x - col * kD), 0.05 * kD + 1e-15);
    EXPECT_LE(std::fabs(a.x[p].y - row * kD), 0.05 * kD + 1e-15);
    // mass follows the radius
    EXPECT_NEAR(a.m[p], 920.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(a.r[p], 3), 1e-15);
  }
  EXPECT_GE(rmin, 0.9 * 0.5 * kD);
  EXPECT_LE(rmax, 1.1 * 0.5 * kD);
  EXPECT_GT(rmax - rmin, 0.1 * 0.5 * kD);  // really dispersed
  EXPECT_EQ(a.x, b.x);                     // same seed, same sheet
  EXPECT_EQ(a.r, b.r);
  EXPECT_NE(a.r, c.r);
}

TEST(Sheet, RejectsBadSpecifications) {
  ParticleStore ps;
  SheetSpec s = spec(1.0, 1.0);
  s.diameter = -0.01;
  EXPECT_THROW(make_sheet(s, ps), std::invalid_argument);
  s = spec(1.0, 1.0);
  s.size_dispersion = 0.6;
  EXPECT_THROW(make_sheet(s, ps), std::invalid_argument);
  s = spec(1.0, 1.0);
  s.position_jitter = std::nan("");
  EXPECT_THROW(make_sheet(s, ps), std::invalid_argument);
  EXPECT_EQ(ps.size(), 0u);
}

TEST(Sheet, EdgeConditions) {
  ParticleStore ps;
  const SheetInfo info = make_sheet(spec(10 * kD, 6 * kD), ps);
  EXPECT_EQ(apply_edge(ps, info, kD, Edge::x_max, EdgeCondition::roller), 6u);
  EXPECT_EQ(apply_edge(ps, info, kD, Edge::y_min, EdgeCondition::roller), 10u);
  EXPECT_EQ(apply_edge(ps, info, kD, Edge::y_max, EdgeCondition::held), 10u);
  EXPECT_EQ(apply_edge(ps, info, kD, Edge::x_min, EdgeCondition::free), 0u);
  EXPECT_EQ(ps.held[9], dof::tx | dof::ty);  // corner: far edge and near side
  EXPECT_EQ(ps.held[19], dof::tx);           // far edge: held in x only
  EXPECT_EQ(ps.held[1], dof::ty);            // near side: held in y only
  EXPECT_EQ(ps.held[55], dof::translation);  // far side held
  EXPECT_EQ(ps.held[10], dof::none);         // x_min edge left free
}

TEST(Sheet, FloatsAtHydrostaticEquilibrium) {
  WaterLaw water;
  water.density = 1000.0;
  water.level = 0.25;
  // one layer: every particle at its own floating draft
  ParticleStore one;
  const SheetInfo a = make_sheet(spec(4 * kD, 4 * kD), one);
  float_sheet(one, a.first, a.count, water);
  const double draft = floating_draft(0.5 * kD, 920.0, 1000.0);
  for (std::size_t p = 0; p < one.size(); ++p) {
    EXPECT_NEAR(water.level - (one.x[p].z - 0.5 * kD), draft, 1e-12);
    EXPECT_EQ(one.x0[p].z, one.x[p].z);
  }
  // three layers: the displaced water weighs what the sheet weighs (relative 1e-12)
  ParticleStore three;
  SheetSpec s = spec(4 * kD, 4 * kD);
  s.thickness = 3 * kD;
  const SheetInfo b = make_sheet(s, three);
  float_sheet(three, b.first, b.count, water);
  double mass = 0.0, displaced = 0.0;
  for (std::size_t p = 0; p < three.size(); ++p) {
    mass += three.m[p];
    displaced +=
        1000.0 * WaterLaw::cap_volume(three.r[p], water.level - (three.x[p].z - three.r[p]));
  }
  EXPECT_NEAR(displaced, mass, 1e-12 * mass);
  // denser than water: refused
  ParticleStore stone;
  SheetSpec heavy = spec(2 * kD, 2 * kD);
  heavy.density = 2600.0;
  const SheetInfo c = make_sheet(heavy, stone);
  EXPECT_THROW(float_sheet(stone, c.first, c.count, water), std::invalid_argument);
}

TEST(Sheet, FreeFloatingSheetStaysLevelWithoutDrift) {
  SimulationParams prm;
  prm.water_enabled = true;
  prm.contact = {2.5e6, 2.5e5, 0.2, 0.3};
  prm.bond = {2.5e6, 2.5e5, 0.16e6, 0.16e6, 0.2};
  Simulation sim(prm);
  SheetSpec s = spec(12 * kD, 12 * kD, Packing::hexagonal);
  const SheetInfo info = make_sheet(s, sim.particles);
  bond_touching_pairs(sim.particles, sim.bonds, 1e-9);
  float_sheet(sim.particles, info.first, info.count, prm.water);
  const std::vector<Vec3> start = sim.particles.x;
  sim.prepare();
  for (int k = 0; k < 20000; ++k) sim.step();  // about 0.2 s
  double dz = 0.0, dxy = 0.0;
  for (std::size_t p = 0; p < start.size(); ++p) {
    dz = std::max(dz, std::fabs(sim.particles.x[p].z - start[p].z));
    dxy = std::max(
        dxy, std::hypot(sim.particles.x[p].x - start[p].x, sim.particles.x[p].y - start[p].y));
  }
  // at rest in equilibrium: no force but rounding (tolerances 1e-9 m, far below 1 um)
  EXPECT_LT(dz, 1e-9);
  EXPECT_LT(dxy, 1e-9);
  EXPECT_TRUE(sim.breaks.empty());
}
