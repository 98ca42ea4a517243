// Breaking events and the breaking length (analysis/breaking.hpp) on small bond graphs whose
// answers are known.
#include <gtest/gtest.h>

#include "icedem/analysis/breaking.hpp"
#include "icedem/io/input_error.hpp"

namespace icedem {
namespace {

// A break of bond b at time t, at (x, y).
void add_break(BreakRecord& r, std::uint32_t b, double t, double x, double y) {
  r.time.push_back(t);
  r.bond.push_back(b);
  r.x.push_back(x);
  r.y.push_back(y);
  r.tension.push_back(true);
  r.sigma.push_back(0.0);
}

// Ten particles in a row along the drive (+x), at x = 0.1 + 0.1 k; bond k joins k and k + 1 and
// breaks at its middle. The structure's axis is at the origin, its waterline radius 0.05 m.
struct Chain {
  std::vector<std::uint32_t> i, j;
  WaterlineGeometry g;
  Chain() {
    for (std::uint32_t k = 0; k + 1 < 10; ++k) {
      i.push_back(k);
      j.push_back(k + 1);
    }
    g.drive = {1, 0, 0};
    g.radius = 0.05;
  }
  static double middle(std::uint32_t b) { return 0.15 + 0.1 * b; }
};

TEST(BreakingLength, APieceFreedFromTheSheetIsAnEventAndItsRubbleIsNot) {
  Chain c;
  BreakRecord r;
  add_break(r, 1, 1.0, Chain::middle(1), 0.0);  // frees {0, 1} from {2..9}: 2 particles
  add_break(r, 0, 2.0, Chain::middle(0), 0.0);  // splits the free piece: not off the sheet
  add_break(r, 2, 3.0, Chain::middle(2), 0.0);  // frees {2} alone: a smaller piece
  add_break(r, 4, 4.0, Chain::middle(4), 0.0);  // frees {3, 4} from {5..9}: 5 is not > 10 / 2
  const BreakingLengths b = breaking_lengths(10, c.i, c.j, r, c.g, "breaks.csv");
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_EQ(b.events[0].time, 1.0);
  EXPECT_EQ(b.events[0].piece, 2u);
  EXPECT_EQ(b.events[0].crack, 1u);
  // from the waterline surface at x = 0.05 to the crack at x = 0.25
  EXPECT_NEAR(b.events[0].length, 0.20, 1e-15);
  EXPECT_EQ(b.small_pieces, 1u);
  EXPECT_NEAR(b.median, 0.20, 1e-15);
}

TEST(BreakingLength, MeasuredFromTheStructureWhereItIsAtTheEvent) {
  Chain c;
  c.g.velocity = {0.02, 0, 0};  // the axis at x = 0.06 at t = 3 s
  BreakRecord r;
  add_break(r, 3, 3.0, Chain::middle(3), 0.0);  // frees {0..3}
  const BreakingLengths b = breaking_lengths(10, c.i, c.j, r, c.g, "breaks.csv");
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_NEAR(b.events[0].length, Chain::middle(3) - 0.06 - 0.05, 1e-15);
}

TEST(BreakingLength, TheCrackIsEveryBondBetweenPieceAndSheetInFrontOfTheStructure) {
  // a ladder of two rows (y = 0 and y = 0.3) of 6 particles at x = 0.1 + 0.1 k: row bonds
  // (bottom 0..4, top 5..9) and rungs (10..15); waterline radius 0.1, so the top row is beside
  // the structure, not in front of it
  std::vector<std::uint32_t> bi, bj;
  for (std::uint32_t row = 0; row < 2; ++row) {
    for (std::uint32_t k = 0; k + 1 < 6; ++k) {
      bi.push_back(6 * row + k);
      bj.push_back(6 * row + k + 1);
    }
  }
  for (std::uint32_t k = 0; k < 6; ++k) {
    bi.push_back(k);
    bj.push_back(6 + k);
  }
  WaterlineGeometry g;
  g.drive = {1, 0, 0};
  g.radius = 0.1;
  BreakRecord r;
  add_break(r, 6, 1.0, 0.25, 0.3);  // top row between columns 1 and 2: nothing freed yet
  add_break(r, 1, 1.5, 0.25, 0.0);  // bottom row: frees columns 0 and 1 (4 particles)
  const BreakingLengths b = breaking_lengths(12, bi, bj, r, g, "breaks.csv");
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_EQ(b.events[0].time, 1.5);
  EXPECT_EQ(b.events[0].piece, 4u);
  EXPECT_EQ(b.events[0].crack, 2u);
  EXPECT_EQ(b.events[0].in_front, 1u);
  EXPECT_NEAR(b.events[0].length, 0.25 - 0.1, 1e-15);
  // a break off the axis: the waterline surface is nearer the axis there, sqrt(R^2 - b^2)
  g.radius = 0.5;
  const BreakingLengths wide = breaking_lengths(12, bi, bj, r, g, "breaks.csv");
  ASSERT_EQ(wide.events.size(), 1u);
  EXPECT_EQ(wide.events[0].in_front, 2u);
  EXPECT_NEAR(wide.events[0].length, std::max(0.25 - 0.5, 0.25 - std::sqrt(0.25 - 0.09)), 1e-15);
}

TEST(BreakingLength, AnEventWithNoBreakInFrontHasNoLength) {
  Chain c;
  c.g.drive = {0, 1, 0};  // the chain lies across the drive, beside the structure
  BreakRecord r;
  add_break(r, 1, 1.0, Chain::middle(1), 0.0);
  const BreakingLengths b = breaking_lengths(10, c.i, c.j, r, c.g, "breaks.csv");
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_TRUE(std::isnan(b.events[0].length));
  EXPECT_TRUE(b.lengths.empty());
  EXPECT_TRUE(std::isnan(b.median));
}

TEST(BreakingLength, ARecordOfAnotherSheetIsRefused) {
  Chain c;
  BreakRecord r;
  add_break(r, 42, 1.0, 0.0, 0.0);
  EXPECT_THROW((void)breaking_lengths(10, c.i, c.j, r, c.g, "breaks.csv"), InputError);
  BreakRecord twice;
  add_break(twice, 1, 1.0, 0.0, 0.0);
  add_break(twice, 1, 2.0, 0.0, 0.0);
  EXPECT_THROW((void)breaking_lengths(10, c.i, c.j, twice, c.g, "breaks.csv"), InputError);
}

}  // namespace
}  // namespace icedem
