#include <gtest/gtest.h>

#include <random>
#include <set>

#include "icedem/neighbor/neighbor_list.hpp"

using namespace icedem;

namespace {
ParticleStore random_cloud(std::size_t n, double box, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0.0, box), ur(0.005, 0.02);
  ParticleStore ps;
  for (std::size_t k = 0; k < n; ++k) ps.add({u(gen), u(gen), 0.3 * u(gen)}, ur(gen), 920.0);
  return ps;
}
std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force(const ParticleStore& ps,
                                                              double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::uint32_t i = 0; i < ps.size(); ++i) {
    for (std::uint32_t j = i + 1; j < ps.size(); ++j) {
      const double reach = ps.r[i] + ps.r[j] + skin;
      if (norm2(ps.x[j] - ps.x[i]) < reach * reach) s.insert({i, j});
    }
  }
  return s;
}
}  // namespace

TEST(NeighborList, MatchesBruteForceAndIsSorted) {
  const ParticleStore ps = random_cloud(2000, 0.6, 7);
  NeighborList nl;
  nl.set_skin(0.004);
  nl.build(ps);
  const auto expected = brute_force(ps, 0.004);
  ASSERT_EQ(nl.size(), expected.size());
  std::set<std::pair<std::uint32_t, std::uint32_t>> got;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    got.insert({nl.pair_i[k], nl.pair_j[k]});
    if (k > 0) {
      EXPECT_TRUE(nl.pair_i[k - 1] < nl.pair_i[k] || nl.pair_j[k - 1] < nl.pair_j[k]);
    }
  }
  EXPECT_EQ(got, expected);
  // CSR by i and transpose by j are consistent
  for (std::size_t p = 0; p < ps.size(); ++p) {
    for (auto k = nl.start[p]; k < nl.start[p + 1]; ++k) EXPECT_EQ(nl.pair_i[k], p);
    for (auto e = nl.by_j_start[p]; e < nl.by_j_start[p + 1]; ++e)
      EXPECT_EQ(nl.pair_j[nl.by_j[e]], p);
  }
}

TEST(NeighborList, RebuildOnlyAfterHalfSkinAndHistorySurvives) {
  ParticleStore ps = random_cloud(500, 0.3, 11);
  NeighborList nl;
  nl.set_skin(0.004);
  nl.build(ps);
  for (std::size_t k = 0; k < nl.size(); ++k)
    nl.xi[k] = {double(nl.pair_i[k]), double(nl.pair_j[k]), 1.0};
  const auto old_pairs = brute_force(ps, 0.004);
  ps.x[3].x += 0.0019;  // less than half the skin
  EXPECT_FALSE(nl.needs_rebuild(ps));
  ps.x[3].x += 0.0002;  // now more
  EXPECT_TRUE(nl.needs_rebuild(ps));
  nl.build(ps);
  EXPECT_EQ(nl.builds(), 2u);
  const auto now = brute_force(ps, 0.004);
  EXPECT_EQ(nl.size(), now.size());
  int kept = 0;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    // every pair kept its own history; pairs new to the list start from zero
    if (old_pairs.count({nl.pair_i[k], nl.pair_j[k]})) {
      ++kept;
      EXPECT_EQ(nl.xi[k], (Vec3{double(nl.pair_i[k]), double(nl.pair_j[k]), 1.0}));
    } else {
      EXPECT_EQ(nl.xi[k], Vec3{});
    }
  }
  EXPECT_GT(kept, 100);
}
